#pragma once
// Runs a process graph: starts processes in dependency order, waits for readiness (first
// HEARTBEAT on the bus, or simply started), restarts per policy, prefixes and saves output,
// optionally records the bus, and shuts everything down on SIGINT/SIGTERM with no orphans.
#include <optional>
#include <string>

#include "quadsag/bus/auth.hpp"
#include "quadsag/launcher/graph.hpp"

namespace quadsag::launcher {

struct LaunchOptions {
  std::string graph_file;
  std::string run_dir;  // created if missing
  std::string lcm_url;  // resolved: flag, else environment, else graph, else default
  std::string host;     // empty: every process is local
  // Resolved (ResolveBusKeyFile): the key every process signs and checks with; empty: open bus.
  std::string bus_key_file;
  bool record = false;  // lcm-logger into <run_dir>/bus.lcmlog
  std::optional<double> duration_s;
  std::string self_dir;  // prepended to the children's PATH so sibling tools are found
  bool color = false;    // colour the name prefixes
};

// Exit codes of quadsag_launch.
inline constexpr int kExitOk = 0;
inline constexpr int kExitProcessFailed = 1;  // a required process failed for good
inline constexpr int kExitUsage = 2;          // bad flags, graph or environment

// Runs the graph until a signal, --duration, every local process ending, or a required
// process failing for good. Installs the signal handling it needs; call once per process.
int RunGraph(const Graph& graph, const LaunchOptions& options);

// The URL everything should use: flag, else LCM_DEFAULT_URL, else the graph's, else the
// project default (udpm, ttl=0).
std::string ResolveLcmUrl(const std::string& flag, const char* env, const std::string& graph);

// The key file of the graph's bus: --key, else $QUADSAG_BUS_KEY_FILE, else the graph's
// bus_key_file; `~/` expanded, made absolute, and loaded once so that a bad key fails here with
// its reason (false, *error) rather than in every process; the key in *key (if not null). A
// key inside a git checkout is refused: it must never be committed. Empty everywhere: an open
// bus (*resolved empty, *key empty).
bool ResolveBusKeyFile(const std::string& flag, const char* env, const std::string& graph,
                       std::string* resolved, std::string* error,
                       std::optional<bus::BusKey>* key = nullptr);

// Forces ttl=0 on a udpm:// URL (other providers are returned unchanged).
std::string WithTtlZero(const std::string& url);

// Moves this process into a private network namespace with loopback multicast (with a user
// namespace when not root). Must be called before any thread or LCM instance is created.
enum class Isolation {
  kIsolated,     // in a new namespace, loopback multicast set up
  kUnavailable,  // no namespace could be made; still in the original one, nothing changed
  kBroken,       // in a new namespace, but its loopback could not be set up: no bus
};
Isolation EnterPrivateNetwork(std::string* error);

}  // namespace quadsag::launcher
