#include "quadsag/launcher/graph.hpp"

#include <functional>

namespace quadsag::launcher {
namespace {

bool IsSafeName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return name != "." && name != "..";
}

std::string Where(int index) {
  return "processes[" + std::to_string(index) + "]";
}

}  // namespace

bool RestartPolicy::IsValid(std::string* error) const {
  if (max_backoff_s < backoff_s) {
    *error = "max_backoff_s must not be less than backoff_s";
    return false;
  }
  return true;
}

bool ProcessSpec::IsValid(std::string* error) const {
  // The name becomes a log file name and a heartbeat key: keep it plain.
  if (!IsSafeName(name)) {
    *error = "name '" + name + "' must be letters, digits, '_', '-' or '.'";
    return false;
  }
  if (command.empty() || command[0].empty()) {
    *error = "command of '" + name + "' must name a program";
    return false;
  }
  if (heartbeat_timeout_s > 0 && ready != "heartbeat") {
    *error = "heartbeat_timeout_s of '" + name +
             "' needs 'ready: heartbeat' (the watchdog reads the heartbeats readiness waits for)";
    return false;
  }
  if (heartbeat_timeout_s > 0 && heartbeat_timeout_s < 0.5) {
    *error = "heartbeat_timeout_s of '" + name +
             "' must be 0 (off) or at least 0.5 s (heartbeats come at 2 Hz)";
    return false;
  }
  return true;
}

bool LoadGraph(const std::string& file, Graph* graph, std::string* error) {
  if (!config::LoadYamlFile(file, graph, error)) return false;
  return ValidateGraph(*graph, file, error);
}

bool LoadGraphString(const std::string& text, const std::string& name, Graph* graph,
                     std::string* error) {
  if (!config::LoadYamlString(text, name, graph, error)) return false;
  return ValidateGraph(*graph, name, error);
}

std::map<std::string, int> IndexByName(const Graph& graph) {
  std::map<std::string, int> index;
  for (int i = 0; i < static_cast<int>(graph.processes.size()); ++i)
    index.emplace(graph.processes[i].name, i);
  return index;
}

bool ValidateGraph(const Graph& graph, const std::string& file, std::string* error) {
  const auto fail = [&](const std::string& what) {
    *error = file + ": " + what;
    return false;
  };
  const int n = static_cast<int>(graph.processes.size());
  if (n == 0) return fail("processes: the graph has no processes");

  std::map<std::string, int> index;
  for (int i = 0; i < n; ++i) {
    const auto [it, inserted] = index.emplace(graph.processes[i].name, i);
    if (!inserted)
      return fail(Where(i) + ".name: duplicate process name '" + graph.processes[i].name +
                  "' (first used by " + Where(it->second) + ")");
  }

  for (int i = 0; i < n; ++i) {
    const ProcessSpec& p = graph.processes[i];
    std::map<std::string, int> seen;
    for (int d = 0; d < static_cast<int>(p.depends_on.size()); ++d) {
      const std::string& dep = p.depends_on[d];
      const std::string at = Where(i) + ".depends_on[" + std::to_string(d) + "]";
      if (!index.count(dep)) {
        std::string known;
        for (const auto& q : graph.processes) known += (known.empty() ? "" : ", ") + q.name;
        return fail(at + ": '" + p.name + "' depends on unknown process '" + dep +
                    "' (known: " + known + ")");
      }
      if (!seen.emplace(dep, d).second)
        return fail(at + ": '" + p.name + "' lists '" + dep + "' twice");
    }
  }

  // Depth-first search; a back edge closes a cycle, reported along the path that found it.
  enum class Mark { kNew, kOnPath, kDone };
  std::vector<Mark> mark(n, Mark::kNew);
  std::vector<int> path;
  std::string cycle;
  std::function<bool(int)> visit = [&](int i) {
    mark[i] = Mark::kOnPath;
    path.push_back(i);
    for (const auto& dep : graph.processes[i].depends_on) {
      const int j = index.at(dep);
      if (mark[j] == Mark::kOnPath) {
        auto start = path.begin();
        while (*start != j) ++start;
        for (auto it = start; it != path.end(); ++it) cycle += graph.processes[*it].name + " -> ";
        cycle += graph.processes[j].name;
        return false;
      }
      if (mark[j] == Mark::kNew && !visit(j)) return false;
    }
    path.pop_back();
    mark[i] = Mark::kDone;
    return true;
  };
  for (int i = 0; i < n; ++i) {
    if (mark[i] == Mark::kNew && !visit(i))
      return fail("dependency cycle: " + cycle + " (each arrow reads 'depends on')");
  }
  return true;
}

std::vector<int> StartOrder(const Graph& graph) {
  const int n = static_cast<int>(graph.processes.size());
  const auto index = IndexByName(graph);
  std::vector<bool> placed(n, false);
  std::vector<int> order;
  while (static_cast<int>(order.size()) < n) {
    bool progressed = false;
    for (int i = 0; i < n; ++i) {
      if (placed[i]) continue;
      bool ready = true;
      for (const auto& dep : graph.processes[i].depends_on) ready = ready && placed[index.at(dep)];
      if (!ready) continue;
      placed[i] = true;
      order.push_back(i);
      progressed = true;
      break;  // restart the scan so file order wins among processes that became ready
    }
    if (!progressed) break;  // a cycle: ValidateGraph rejects these
  }
  return order;
}

}  // namespace quadsag::launcher
