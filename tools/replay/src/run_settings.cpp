#include "run_settings.hpp"

#include <filesystem>

#include "quadsag/launcher/graph.hpp"

namespace quadsag::replay {
namespace {

namespace fs = std::filesystem;

// The graph's paths are relative to where the run started (the repository root for
// tools/sag); from elsewhere they are looked up in the source tree.
std::string Resolve(const std::string& path) {
  std::error_code ec;
  if (path.empty() || fs::path(path).is_absolute() || fs::exists(path, ec)) return path;
  const fs::path in_source = fs::path(QUADSAG_SOURCE_DIR) / path;
  return fs::exists(in_source, ec) ? in_source.string() : path;
}

}  // namespace

bool FillSettingsFromRun(const std::string& log_path, const std::string& node,
                         NodeSettings* settings, std::vector<std::string>* notes,
                         std::string* error) {
  const fs::path graph_path = fs::path(log_path).parent_path() / "graph.yaml";
  std::error_code ec;
  if (!fs::exists(graph_path, ec)) return true;
  launcher::Graph graph;
  if (!launcher::LoadGraph(graph_path.string(), &graph, error)) return false;
  const launcher::ProcessSpec* process = nullptr;
  for (const launcher::ProcessSpec& p : graph.processes)
    if (p.name == node) process = &p;
  if (process == nullptr) return true;

  struct Flag {
    const char* name;
    std::string* field;
    bool is_path;
  };
  const Flag flags[] = {{"--config", &settings->config_path, true},
                        {"--robot", &settings->robot_path, true},
                        {"--tree", &settings->tree_path, true},
                        {"--target", &settings->target_class, false},
                        {"--grasp-class", &settings->grasp_class, false}};
  const std::vector<std::string>& cmd = process->command;
  const std::string where = graph_path.string() + ", process " + node;
  for (std::size_t i = 1; i < cmd.size(); ++i) {
    const std::string& arg = cmd[i];
    if (arg.rfind("--", 0) != 0) continue;  // a value of an option left, below
    const bool has_value = i + 1 < cmd.size() && cmd[i + 1].rfind("--", 0) != 0;
    const Flag* flag = nullptr;
    for (const Flag& f : flags)
      if (arg == f.name) flag = &f;
    if (flag == nullptr) {
      notes->push_back(where + ": " + arg + (has_value ? " " + cmd[i + 1] : "") +
                       " left out (not an option of a replay)");
      if (has_value) ++i;
      continue;
    }
    if (!has_value) {
      *error = where + ": " + arg + " has no value";
      return false;
    }
    const std::string value = flag->is_path ? Resolve(cmd[++i]) : cmd[++i];
    if (!flag->field->empty()) {
      notes->push_back(where + ": " + arg + " " + value +
                       " not taken (given to the replay: " + *flag->field + ")");
      continue;
    }
    *flag->field = value;
    notes->push_back(where + ": " + arg + " " + value + " taken from the run");
  }
  return true;
}

}  // namespace quadsag::replay
