// quadsag_launch: starts a QuadSAG process graph. See --help.
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "quadsag/bus/bus.hpp"
#include "quadsag/launcher/graph.hpp"
#include "quadsag/launcher/launcher.hpp"

namespace {

using quadsag::launcher::kExitUsage;

constexpr const char* kUsage = R"(usage: quadsag_launch GRAPH.yaml [options]

Starts the processes of a graph (configs/graphs/*.yaml) in dependency order and supervises them.

options:
  --run-dir DIR     where <name>.log, events.log and bus.lcmlog go
                    (default: $QUADSAG_RUN_ROOT or ./runs, then <graph>-<date>-<time>)
  --record          record the bus with lcm-logger into <run-dir>/bus.lcmlog
  --duration S      stop cleanly after S seconds
  --host NAME       start only the processes whose host is NAME; wait for the others'
                    heartbeats
  --lcm-url URL     bus URL (default: $LCM_DEFAULT_URL, else the graph's lcm_url, else
                    udpm://239.255.76.67:7667?ttl=0); exported to children as LCM_DEFAULT_URL
  --key FILE        authenticated bus: every process signs and checks with this key
                    (default: $QUADSAG_BUS_KEY_FILE, else the graph's bus_key_file; a file
                    outside the repository, made by `tools/sag keygen FILE`)
  --isolated        run in a private network namespace with loopback multicast; falls back
                    to the current namespace with ttl=0 when none can be made
  --isolated=strict same, but fail when no namespace can be made
  --no-color        never colour the output prefixes
  -h, --help        this text

exit status: 0 clean shutdown, 1 a required process failed for good, 2 bad usage or graph.
)";

int UsageError(const std::string& what) {
  std::fprintf(stderr, "quadsag_launch: %s\n(run quadsag_launch --help for usage)\n", what.c_str());
  return kExitUsage;
}

std::string SelfDir() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  std::string path(buf, static_cast<std::size_t>(n));
  return path.substr(0, path.rfind('/'));
}

std::string DefaultRunDir(const std::string& graph_name) {
  const char* root_env = std::getenv("QUADSAG_RUN_ROOT");
  const std::string root = root_env && *root_env ? root_env : "runs";
  mkdir(root.c_str(), 0755);
  char stamp[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", std::localtime(&t));
  std::string dir = root + "/" + graph_name + "-" + stamp;
  // Two launches in the same second get distinct directories.
  for (int k = 2; access(dir.c_str(), F_OK) == 0; ++k)
    dir = root + "/" + graph_name + "-" + stamp + "-" + std::to_string(k);
  return dir;
}

}  // namespace

int main(int argc, char** argv) {
  namespace ql = quadsag::launcher;
  ql::LaunchOptions options;
  std::string url_flag;
  std::string key_flag;
  std::string isolated;  // "", "fallback", "strict"
  bool no_color = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&](const char* flag) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)flag;
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "--record") {
      options.record = true;
    } else if (arg == "--isolated") {
      isolated = "fallback";
    } else if (arg == "--isolated=strict") {
      isolated = "strict";
    } else if (arg == "--no-color") {
      no_color = true;
    } else if (arg == "--run-dir" || arg == "--host" || arg == "--lcm-url" || arg == "--duration" ||
               arg == "--key") {
      const char* v = value(arg.c_str());
      if (!v || !*v) return UsageError(arg + ": missing value");
      if (arg == "--run-dir") options.run_dir = v;
      if (arg == "--host") options.host = v;
      if (arg == "--lcm-url") url_flag = v;
      if (arg == "--key") key_flag = v;
      if (arg == "--duration") {
        char* end = nullptr;
        errno = 0;
        const double s = std::strtod(v, &end);
        if (errno != 0 || end == v || *end != '\0' || !(s > 0) || s > 1e7)
          return UsageError("--duration: expected a positive number of seconds, got '" +
                            std::string(v) + "'");
        options.duration_s = s;
      }
    } else if (!arg.empty() && arg[0] == '-') {
      return UsageError("unknown option '" + arg + "'");
    } else if (options.graph_file.empty()) {
      options.graph_file = arg;
    } else {
      return UsageError("more than one graph given ('" + options.graph_file + "', '" + arg + "')");
    }
  }
  if (options.graph_file.empty()) return UsageError("no graph file given");

  ql::Graph graph;
  std::string error;
  if (!ql::LoadGraph(options.graph_file, &graph, &error)) {
    std::fprintf(stderr, "quadsag_launch: %s\n", error.c_str());
    return kExitUsage;
  }
  if (!options.host.empty()) {
    bool any = false;
    for (const auto& p : graph.processes) any |= ql::Graph::IsLocal(p, options.host);
    if (!any) {
      std::string hosts;
      for (const auto& p : graph.processes)
        if (!p.host.empty() && hosts.find("'" + p.host + "'") == std::string::npos)
          hosts += (hosts.empty() ? "'" : ", '") + p.host + "'";
      return UsageError(
          "--host " + options.host + ": no process of graph '" + graph.name +
          "' is assigned to it (hosts in the graph: " + (hosts.empty() ? "none" : hosts) + ")");
    }
  }
  options.lcm_url = ql::ResolveLcmUrl(url_flag, std::getenv("LCM_DEFAULT_URL"), graph.lcm_url);
  if (!ql::ResolveBusKeyFile(key_flag, std::getenv(quadsag::bus::kBusKeyFileEnv),
                             graph.bus_key_file, &options.bus_key_file, &error)) {
    std::fprintf(stderr, "quadsag_launch: authenticated bus: %s\n", error.c_str());
    return kExitUsage;
  }

  if (!isolated.empty()) {
    const ql::Isolation iso = ql::EnterPrivateNetwork(&error);
    if (iso == ql::Isolation::kIsolated) {
      std::fprintf(stderr, "[launch] isolated: private network namespace, loopback multicast\n");
    } else if (iso == ql::Isolation::kBroken) {
      std::fprintf(stderr, "quadsag_launch: --isolated: %s (the private namespace has no bus)\n",
                   error.c_str());
      return kExitUsage;
    } else if (isolated == "strict") {
      std::fprintf(stderr,
                   "quadsag_launch: --isolated=strict: cannot create a network namespace: %s\n",
                   error.c_str());
      return kExitUsage;
    } else {
      const std::string ttl0 = ql::WithTtlZero(options.lcm_url);
      std::fprintf(stderr,
                   "[launch] WARNING: --isolated: cannot create a network namespace (%s); "
                   "running in the current network namespace with %s\n",
                   error.c_str(), ttl0.c_str());
      options.lcm_url = ttl0;
    }
  }

  if (options.run_dir.empty()) options.run_dir = DefaultRunDir(graph.name);
  options.self_dir = SelfDir();
  options.color = !no_color && isatty(STDOUT_FILENO) && !std::getenv("NO_COLOR");
  return ql::RunGraph(graph, options);
}
