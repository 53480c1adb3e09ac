#pragma once
// The process graph a launcher starts: processes, their dependencies, readiness and restart
// policies, read from configs/graphs/*.yaml with quadsag::config.
//
//   name: demo
//   lcm_url: "udpm://239.255.76.67:7667?ttl=0"   # optional
//   shutdown_grace_s: 5                           # optional: SIGINT -> SIGKILL delay
//   processes:
//     - name: sim
//       command: [quadsag_heartbeat_node, --name, sim, --rate, "10"]
//       env: {QUADSAG_LOG_LEVEL: info}            # optional
//       host: robot-pc                            # optional: see Graph::IsLocal
//       depends_on: [other]                       # optional
//       required: true                            # optional: failing for good fails the launch
//       restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 10, max_restarts: 5}
//       ready: heartbeat                          # heartbeat | started (default started)
//       ready_timeout_s: 10                       # optional
//       heartbeat_timeout_s: 1.5                  # optional: SIGKILL when heartbeats stop
#include <map>
#include <string>
#include <vector>

#include "quadsag/config/yaml_reader.hpp"

namespace quadsag::launcher {

struct RestartPolicy {
  std::string policy = "never";  // never | on-failure | always
  double backoff_s = 1.0;        // delay before the first restart, doubled per quick failure
  double max_backoff_s = 30.0;   // cap of the doubling
  int max_restarts = 10;         // restarts allowed over the whole run; then failed for good
  double reset_after_s = 10.0;   // a run this long resets the doubling to backoff_s

  template <class A>
  void Serialize(A* a) {
    a->VisitEnum("policy", &policy, {"never", "on-failure", "always"}, /*required=*/false);
    a->VisitOptional("backoff_s", &backoff_s, config::Bounds{0.0, 3600.0});
    a->VisitOptional("max_backoff_s", &max_backoff_s, config::Bounds{0.0, 3600.0});
    a->VisitOptional("max_restarts", &max_restarts, config::Bounds{0.0, 1e6});
    a->VisitOptional("reset_after_s", &reset_after_s, config::Bounds{0.0, 1e6});
  }
  bool IsValid(std::string* error) const;
};

struct ProcessSpec {
  std::string name;
  std::vector<std::string> command;
  std::map<std::string, std::string> env;
  std::string host;  // empty: not assigned to a host
  std::vector<std::string> depends_on;
  bool required = true;
  RestartPolicy restart;
  std::string ready = "started";  // heartbeat | started
  double ready_timeout_s = 10.0;
  // Heartbeat watchdog: once ready, a process whose last HEARTBEAT is older than this (wall
  // clock) is stalled (stopped, hung): its group gets SIGKILL and the restart policy decides.
  // 0: off.
  double heartbeat_timeout_s = 0.0;

  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->Visit("command", &command);
    a->VisitOptional("env", &env);
    a->VisitOptional("host", &host);
    a->VisitOptional("depends_on", &depends_on);
    a->VisitOptional("required", &required);
    a->VisitOptional("restart", &restart);
    a->VisitEnum("ready", &ready, {"heartbeat", "started"}, /*required=*/false);
    a->VisitOptional("ready_timeout_s", &ready_timeout_s, config::Bounds{0.1, 3600.0});
    a->VisitOptional("heartbeat_timeout_s", &heartbeat_timeout_s, config::Bounds{0.0, 3600.0});
  }
  bool IsValid(std::string* error) const;
};

struct Graph {
  std::string name;
  std::string lcm_url;  // empty: not given
  // The key of an authenticated bus (quadsag/bus/auth.hpp): a file outside the repository,
  // `~/` allowed; empty: an open bus. `--key` and $QUADSAG_BUS_KEY_FILE take precedence.
  std::string bus_key_file;
  double shutdown_grace_s = 5.0;
  std::vector<ProcessSpec> processes;

  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->VisitOptional("lcm_url", &lcm_url);
    a->VisitOptional("bus_key_file", &bus_key_file);
    a->VisitOptional("shutdown_grace_s", &shutdown_grace_s, config::Bounds{0.0, 600.0});
    a->Visit("processes", &processes);
  }

  // A process runs on this machine when no host filter is given, or when its host is the
  // filter; every other process is assumed to run elsewhere.
  static bool IsLocal(const ProcessSpec& p, const std::string& host_filter) {
    return host_filter.empty() || p.host == host_filter;
  }
};

// Loads and validates a graph file. On failure returns false with a message naming the file.
bool LoadGraph(const std::string& file, Graph* graph, std::string* error);
// Same from text; `name` stands for the file in messages.
bool LoadGraphString(const std::string& text, const std::string& name, Graph* graph,
                     std::string* error);

// Checks what a per-field reader cannot: duplicate names, unknown dependencies, cycles.
// Returns false with one specific message prefixed by `file`.
bool ValidateGraph(const Graph& graph, const std::string& file, std::string* error);

// Process indices in dependency order (dependencies first, file order among equals).
// Requires a valid graph.
std::vector<int> StartOrder(const Graph& graph);

// Index of each process by name.
std::map<std::string, int> IndexByName(const Graph& graph);

}  // namespace quadsag::launcher
