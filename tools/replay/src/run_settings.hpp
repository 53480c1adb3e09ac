// A replay takes the node's options from the run it replays: the graph.yaml that quadsag_run
// writes beside bus.lcmlog names each process' command line (`--target bottle` for the
// supervisor, a config file for a controller).
#pragma once

#include <string>
#include <vector>

#include "nodes.hpp"

namespace quadsag::replay {

// Reads the command line of process `node` from graph.yaml in the folder of `log_path` and
// fills the fields of *settings that are still empty (options given to the replay win). With no
// graph.yaml, or no such process in it, changes nothing and returns true. A note per option
// taken or left (options a replay has no use for, like --lcm-url) goes to *notes. False with
// *error for a graph that cannot be read or an option without its value.
bool FillSettingsFromRun(const std::string& log_path, const std::string& node,
                         NodeSettings* settings, std::vector<std::string>* notes,
                         std::string* error);

}  // namespace quadsag::replay
