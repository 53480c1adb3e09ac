// Log replay through a node: reads a log with LCM's log API, feeds the node's logged inputs in
// log order to the process' node class on a memq:// bus (deterministic, in-process), captures
// what it publishes and compares it field by field with the outputs in the log.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "compare.hpp"
#include "log_io.hpp"
#include "nodes.hpp"
#include "quadsag/lcmreflect/type_registry.hpp"

namespace quadsag::replay {

struct ReplayOptions {
  NodeSettings settings;
  // Comparison window, robot time in seconds. The node always runs from the first state it saw
  // in the log (its state at --from depends on everything before); it stops after `to_s`.
  double from_s = -std::numeric_limits<double>::infinity();
  double to_s = std::numeric_limits<double>::infinity();
  Tolerances tolerances;
  bool IsValid(std::string* error) const;
};

struct ReplayResult {
  OutputsByChannel expected;                                  // the node's outputs as logged
  OutputsByChannel actual;                                    // what the replay produced
  std::vector<std::pair<std::string, std::size_t>> produced;  // (channel, index) in order
  ComparisonReport report;
  int64_t events = 0;      // log events read
  int64_t inputs_fed = 0;  // events fed to the node
  int64_t states_fed = 0;
  int64_t first_state_utime = -1, last_state_utime = -1;
  double read_wall_s = 0;          // reading the log into memory
  double replay_wall_s = 0;        // feeding the node and comparing
  std::vector<std::string> notes;  // absent optional inputs etc.
  double LogSeconds() const {
    return first_state_utime < 0 ? 0.0
                                 : 1e-6 * static_cast<double>(last_state_utime - first_state_utime);
  }
};

// Where the node's run starts in a log: at the first state it answered. A driver may publish
// that state more than once (the lockstep simulator repeats its first state until every
// participant is up); the node saw only the last `answers` of those `copies`.
struct NodeStart {
  int64_t utime = std::numeric_limits<int64_t>::min();  // min: no answer logged
  int64_t copies = 0;                                   // ROBOT_STATE events with that utime
  int64_t answers = 0;                                  // tick outputs with that utime
  int64_t skip() const { return copies > answers ? copies - answers : 0; }
};
bool FindNodeStart(const std::string& log_path, const NodeSpec& node, NodeStart* start,
                   std::string* error);
NodeStart FindNodeStart(const std::vector<LogMessage>& events, const NodeSpec& node);

// The events of the node's input and output channels, in log order (event_number = the
// event's index in the whole log). False with *error for a bad log.
bool ReadNodeEvents(const std::string& log_path, const NodeSpec& node,
                    std::vector<LogMessage>* events, int64_t* total_events, std::string* error);

// Replays `log_path` through `node`. False with *error for a bad log (missing, not a log, cut
// off), a log without ROBOT_STATE, or a bad node config. A log without the node's outputs is an
// error unless `allow_no_outputs` (--update writes them).
bool Replay(const std::string& log_path, const NodeSpec& node, const ReplayOptions& options,
            const lcmreflect::TypeRegistry& types, bool allow_no_outputs, ReplayResult* result,
            std::string* error);

// Rewrites the log with the replayed outputs in place of the logged ones: each produced message
// goes right after the input event it answered, with that event's timestamp. Other channels are
// kept as they are.
bool UpdateLog(const std::string& log_path, const NodeSpec& node, const ReplayResult& result,
               std::string* error);

// Reads the node's outputs from a log (a live replay's recording) as ReplayResult::actual.
bool ReadOutputs(const std::string& log_path, const NodeSpec& node, OutputsByChannel* outputs,
                 std::string* error);

}  // namespace quadsag::replay
