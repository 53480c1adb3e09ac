// quadsag_run: one scenario through the real process graph, or a batch of them.
//   quadsag_run run SCENARIO.yaml [--seed N] [--realtime] [--log DIR] [--video] ...
//   quadsag_run batch FILE[@SEED].. [--jobs N] [--seeds N] [--csv FILE] [--out DIR] ...
// A run enters its own network namespace, starts quadsag_launch on a graph derived from
// configs/graphs/sim.yaml, watches SIM_TRUTH / BT_STATUS / SAG_COMMAND / HEARTBEAT itself, stops
// the graph with SIGINT and prints one JSON line. Details: tools/run/README.md.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "batch_runner.hpp"
#include "benchmark_batch.hpp"
#include "inject.hpp"
#include "quadsag/bt_status_t.hpp"
#include "quadsag/bus/auth.hpp"
#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/wire.hpp"
#include "quadsag/heartbeat_t.hpp"
#include "quadsag/launcher/graph.hpp"
#include "quadsag/launcher/launcher.hpp"
#include "quadsag/sag_command_t.hpp"
#include "quadsag/scenario/scenario.hpp"
#include "quadsag/sim_truth_t.hpp"
#include "run_monitor.hpp"
#include "run_support.hpp"
#include "soak.hpp"

namespace fs = std::filesystem;

namespace quadsag::run {
namespace {

constexpr char kUsage[] = R"(usage:
  quadsag_run run SCENARIO.yaml [--seed N] [--realtime] [--log DIR] [--video] [--graph FILE]
                  [--lcm-url URL] [--wall-timeout S] [--progress] [--verbose] [--no-isolate]
                  [--inject SPEC]... [--key FILE]
  quadsag_run batch FILE[@SEED]... [--jobs N] [--seeds N] [--out DIR] [--csv FILE] [--realtime]
                  [--wall-timeout S]
  quadsag_run batch --benchmark FILE --count N [--seed S] [--jobs J] [--out DIR]
                  [--keep all|failed|none] [--shard K/N] [--no-clips]
  quadsag_run batch --merge DIR... [--out DIR]

run: starts the graph (default configs/graphs/sim.yaml, lockstep) in a private network
namespace on the scenario, lets the supervisor work until the target is lifted and held
(SIM_TRUTH), the tree fails, the robot falls or the scenario's duration of sim time passes,
stops the graph with SIGINT and prints one JSON line:
  {"scenario":..,"result":"grasped|not_found|lost|approach_failed|grasp_failed|fell|timeout|
   done|error","t_found":..,"t_aligned":..,"t_approached":..,"t_grasped":..,"sim_time":..,
   "wall_time":..,"log":..,"file":..,"seed":..,"expected":..,"pass":..,"rtf":..,"max_lift":..,
   "closes":..,"displaced_closes":..,"reason":..}
  --log DIR        run folder (default $QUADSAG_RUN_ROOT/run-<name>-<date>-<time>-<pid>):
                   scenario.yaml, graph.yaml, bus.lcmlog, <process>.log, launch.log, result.json
  --seed N         randomisation seed for the simulator (default: the file's)
  --realtime       the simulator paced to the wall clock (default: lockstep)
  --video          afterwards, the log as a video (quadsag_viz video), path in "video"
  --wall-timeout S give up after S s of wall time (default 90 + 6 x the scenario's duration)
  --progress       a line per behavior-tree phase on stderr while it runs
  --verbose        the launcher's prefixed process output on stderr
  --inject SPEC    a fault, repeatable: kill:PROC@T (SIGKILL at T s of sim time),
                   stop:PROC@T+D (SIGSTOP at T, SIGCONT D s of wall time later), loss:P (P %
                   of the datagrams in the run's namespace dropped), garbage:CHANNEL@HZ
                   (malformed datagrams), forge:CHANNEL@HZ (valid-looking messages stamped
                   with the sim time), clock:CHANNEL@T[,DT] (one message stamped DT s, default
                   +1000, from the sim time), estop:T[+D] (ESTOP ENGAGE at T; RESET D s
                   of sim time later); the JSON line gets "injected", "restarts",
                   "restart_count" and "stalls"
  --key FILE       an authenticated bus (default: $QUADSAG_BUS_KEY_FILE, else the graph's
                   bus_key_file): the graph's processes sign and check with the key; the
                   injected faults do not have it (an E-stop's RESET is signed: the operator's)
Exit status: 0 grasped, 1 any other result, 2 bad usage or scenario file.

batch: runs each FILE (FILE@SEED for one seed; --seeds N runs a randomised scenario with seeds
1..N), --jobs N at a time (default 1), each in its own namespace, and prints a table, the success
rate, the median time of each phase and the results by count; the runs as CSV in --csv
(default <out>/batch.csv) and JSON lines in <out>/batch.jsonl. Exit status 0 when every run got
its scenario's expected result (mission.expect, default grasped), else 1.

batch --benchmark / --merge: a benchmark batch and its report; see `quadsag_run batch --help`.

soak: the graph in real time for N minutes, missions back to back, each process' memory and
error counters over time; see `quadsag_run soak --help`.
)";

std::atomic<bool> g_interrupted{false};
void OnSignal(int) {
  g_interrupted = true;
}

double WallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

double ParsePositive(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v > 0.0)) {
    throw UsageError(flag + " needs a positive number, got '" + text + "'");
  }
  return v;
}

uint64_t ParseSeed(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || text[0] == '-') {
    throw UsageError(flag + " needs an integer >= 0, got '" + text + "'");
  }
  return v;
}

// The repository root: graphs and mission trees name files relative to it.
std::string RepoRoot() {
  if (const char* r = std::getenv("QUADSAG_REPO"); r && r[0]) return r;
  return QUADSAG_SOURCE_DIR;
}

std::string SelfDir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : self.parent_path().string();
}

// A path as the user meant it: relative to where they are, else to the repository root.
std::string ResolvePath(const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  if (fs::exists(path)) return fs::absolute(path).lexically_normal().string();
  const fs::path in_repo = fs::path(RepoRoot()) / path;
  if (fs::exists(in_repo)) return in_repo.lexically_normal().string();
  return fs::absolute(path).lexically_normal().string();
}

bool WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  return static_cast<bool>(out);
}

// ------------------------------------------------------------------------------------- run

struct RunOptions {
  std::string scenario_file;
  std::optional<uint64_t> seed;
  bool realtime = false;
  std::string log_dir;
  bool video = false;
  std::string graph_file;
  std::string lcm_url;
  std::optional<double> wall_timeout_s;
  bool verbose = false;
  bool progress = false;  // a line per phase on stderr while it runs (sag demo)
  bool isolate = true;
  std::vector<std::string> inject;  // --inject SPEC, as given
  std::string key_file;             // --key FILE
};

RunOptions ParseRun(const std::vector<std::string>& args) {
  RunOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "--seed")
      o.seed = ParseSeed(a, value());
    else if (a == "--realtime")
      o.realtime = true;
    else if (a == "--lockstep")
      o.realtime = false;
    else if (a == "--log")
      o.log_dir = value();
    else if (a == "--video")
      o.video = true;
    else if (a == "--graph")
      o.graph_file = value();
    else if (a == "--lcm-url")
      o.lcm_url = value();
    else if (a == "--wall-timeout")
      o.wall_timeout_s = ParsePositive(a, value());
    else if (a == "--progress")
      o.progress = true;
    else if (a == "--verbose")
      o.verbose = true;
    else if (a == "--no-isolate")
      o.isolate = false;
    else if (a == "--inject")
      o.inject.push_back(value());
    else if (a == "--key")
      o.key_file = value();
    else if (!a.empty() && a[0] == '-')
      throw UsageError("unknown flag '" + a + "'");
    else if (o.scenario_file.empty())
      o.scenario_file = a;
    else
      throw UsageError("one scenario per run (got '" + o.scenario_file + "' and '" + a + "')");
  }
  if (o.scenario_file.empty()) throw UsageError("run: which scenario? (a .yaml file)");
  return o;
}

// Watches the launcher's events.log. A process that exits is an error only once the launcher
// gives up on it (`failed`: restart policy never, or its restarts used up), or when no restart
// follows its exit; restarts (`backoff`) and heartbeat-watchdog kills (`stale`) are counted, and
// each process' current pid is kept (fault injection signals it).
class EventsWatcher {
 public:
  explicit EventsWatcher(std::string file) : file_(std::move(file)) {}
  // The first unrecoverable exit or failure since the last call, as a reason; empty when none.
  std::string Poll(const std::string& run_dir, double wall_now) {
    std::ifstream in(file_);
    if (!in) return "";
    in.seekg(static_cast<std::streamoff>(offset_));
    std::string line, found;
    while (std::getline(in, line)) {
      if (in.eof()) break;  // a partial line: read it whole next time
      offset_ += line.size() + 1;
      std::istringstream words(line);
      std::string stamp, what, name, detail;
      words >> stamp >> what >> name;
      std::getline(words, detail);
      if (const auto b = detail.find_first_not_of(' '); b != std::string::npos)
        detail = detail.substr(b);
      if (what == "shutdown") {
        shutdown_ = true;
        continue;
      }
      if (name == "lcm-logger") continue;
      if (what == "start") {
        if (const auto s = detail.find("pid="); s != std::string::npos)
          pids_[name] = static_cast<pid_t>(std::atoi(detail.c_str() + s + 4));
      } else if (what == "exit") {
        pids_[name] = -1;
        std::string how = detail;
        if (const auto s = detail.find("status="); s != std::string::npos)
          how = DescribeWaitStatus(std::atoi(detail.c_str() + s + 7));
        pending_[name] = {how, wall_now};
      } else if (what == "backoff") {
        ++restarts_[name];
        pending_.erase(name);
      } else if (what == "stale") {
        ++stalls_[name];
      } else if (what == "failed" && found.empty()) {
        const auto p = pending_.find(name);
        const std::string how = p != pending_.end() ? p->second.how : "";
        const int restarts = restarts_.count(name) ? restarts_.at(name) : 0;
        if (name == "sim") {
          found = "the simulator (process 'sim') died (" + (how.empty() ? detail : how) +
                  "); it is never restarted: the run cannot go on";
        } else if (!how.empty()) {
          found = "process '" + name + "' exited (" + how + ") and the launcher gave up on it (" +
                  std::to_string(restarts) + " restarts before)";
        } else {
          found = "process '" + name + "' failed (" + detail + ")";
        }
        const std::string tail = TailLines(run_dir + "/" + name + ".log", 3);
        if (!tail.empty()) found += "; its last output: " + tail;
      }
      if (what == "failed") pending_.erase(name);
    }
    // The launcher writes `backoff` or `failed` right after `exit`: an exit with neither after a
    // second is a clean exit nothing restarts, which a running mission cannot lose either.
    for (const auto& [name, p] : pending_) {
      if (!found.empty() || wall_now - p.wall < 1.0) continue;
      found = "process '" + name + "' exited (" + p.how + ") and is not restarted";
      const std::string tail = TailLines(run_dir + "/" + name + ".log", 3);
      if (!tail.empty()) found += "; its last output: " + tail;
    }
    return found;
  }
  const std::map<std::string, pid_t>& pids() const { return pids_; }
  const std::map<std::string, int>& restarts() const { return restarts_; }
  const std::map<std::string, int>& stalls() const { return stalls_; }
  bool shutdown() const { return shutdown_; }  // the launcher began stopping the graph itself

 private:
  struct Pending {
    std::string how;
    double wall;
  };
  std::string file_;
  std::size_t offset_ = 0;
  std::map<std::string, pid_t> pids_;
  std::map<std::string, int> restarts_, stalls_;
  std::map<std::string, Pending> pending_;
  bool shutdown_ = false;
};

struct Listener {
  RunMonitor* monitor = nullptr;
  double last_truth_wall = 0.0, first_truth_wall = 0.0, last_sim_time = -1.0;
  double first_sim_time = 0.0;
  std::map<std::string, double> heartbeat_wall;  // process -> wall time of its last heartbeat
  // Counters of the graph's own processes (a forged heartbeat may name any process).
  const std::vector<std::string>* processes = nullptr;
  ProcessCounters* counters = nullptr;
  // Trailer checks; on a keyed bus a forged SIM_TRUTH or BT_STATUS cannot make a failed run
  // look grasped.
  bus::RawGate* gate = nullptr;

  void OnTruth(const lcm::ReceiveBuffer*, const std::string&, const sim_truth_t* m) {
    const double t = 1e-6 * static_cast<double>(m->utime);
    const double now = WallNow();
    if (first_truth_wall == 0.0) {
      first_truth_wall = now;
      first_sim_time = t;
    }
    if (t > last_sim_time) {
      last_sim_time = t;
      last_truth_wall = now;
    }
    monitor->OnSimTruth(*m);
  }
  void OnBt(const lcm::ReceiveBuffer*, const std::string&, const bt_status_t* m) {
    monitor->OnBtStatus(*m);
  }
  void OnSag(const lcm::ReceiveBuffer*, const std::string&, const sag_command_t* m) {
    monitor->OnSagCommand(*m);
  }
  // The driver's word on the E-stop (its ENGAGE repeats and RELEASED), not anyone's request.
  void OnEstop(const lcm::ReceiveBuffer*, const std::string&, const estop_t* m) {
    if (m->source == "sim") monitor->OnEstop(*m);
  }
  void OnHeartbeat(const lcm::ReceiveBuffer*, const std::string&, const heartbeat_t* m) {
    heartbeat_wall[m->process] = WallNow();
    if (counters == nullptr || processes == nullptr) return;
    bool ours = false;
    for (const auto& p : *processes) ours |= p == m->process;
    if (!ours) return;
    auto& values = (*counters)[m->process];
    const int n = std::min<int>(
        m->num_counters,
        static_cast<int>(std::min(m->counter_names.size(), m->counter_values.size())));
    for (int i = 0; i < n; ++i)
      values[m->counter_names[static_cast<std::size_t>(i)]] =
          m->counter_values[static_cast<std::size_t>(i)];
  }
  std::string Silent(const std::vector<std::string>& expected, double now, double max_age) const {
    std::string out;
    for (const auto& name : expected) {
      const auto it = heartbeat_wall.find(name);
      if (it == heartbeat_wall.end() || now - it->second > max_age)
        out += (out.empty() ? "" : ", ") + name;
    }
    return out;
  }
};

// The runner's own subscriptions, schema-checked (quadsag/bus/wire.hpp): a malformed datagram
// is skipped instead of an exception out of LCM's decode, and no member-function subscribe (it
// trips UBSan in LCM 1.3: issue 17).
template <class Msg,
          void (Listener::*kHandler)(const lcm::ReceiveBuffer*, const std::string&, const Msg*)>
void OnChecked(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Listener* self) {
  std::size_t size = 0;
  if (!self->gate->Pass(channel, rbuf->data, rbuf->data_size, &size)) return;
  Msg msg;
  if (!quadsag::bus::SafeDecode(rbuf->data, size, &msg, nullptr)) return;
  (self->*kHandler)(rbuf, channel, &msg);
}

int Run(const RunOptions& opt) {
  const double wall_start = WallNow();
  RunRecord rec;
  rec.file = opt.scenario_file;
  rec.seed = opt.seed;
  rec.result = "error";
  std::optional<Injector> injector;
  lcm::LCM* inject_bus = nullptr;  // the run's bus once open
  std::optional<EventsWatcher> events;
  ProcessCounters heartbeat_counters;  // the graph's processes' latest heartbeat counters
  // The run's JSON line; with faults injected or processes restarted, what happened to them.
  auto json = [&]() {
    const std::string line = ToJson(rec);
    const bool faults = !opt.inject.empty() ||
                        (events && (!events->restarts().empty() || !events->stalls().empty()));
    if (!faults) return line;
    return AddFaultFields(
        line, injector ? injector->results() : std::vector<InjectionResult>{},
        events ? events->restarts() : std::map<std::string, int>{},
        events ? events->stalls() : std::map<std::string, int>{},
        injector ? DescribeDrops(injector->injections(), heartbeat_counters) : std::string());
  };
  auto emit = [&](int code) {
    std::printf("%s\n", json().c_str());
    std::fflush(stdout);
    return code;
  };

  // The scenario, with the simulator's own loader: its messages are exact.
  const std::string scenario_path = ResolvePath(opt.scenario_file);
  scenario::Scenario sc;
  std::string error;
  if (!scenario::LoadScenario(scenario_path, &sc, &error, opt.seed)) {
    std::fprintf(stderr, "quadsag_run: %s\n", error.c_str());
    rec.scenario = fs::path(opt.scenario_file).stem().string();
    rec.reason = error;
    return emit(2);
  }
  rec.scenario = sc.name;
  rec.expected = sc.mission.expect;
  if (!rec.seed && !sc.randomize.empty()) rec.seed = sc.seed;
  std::string tree;
  if (!sc.mission.tree.empty()) {
    tree = (fs::path(RepoRoot()) / sc.mission.tree).lexically_normal().string();
    if (!fs::exists(tree)) {
      rec.reason = scenario_path + ": mission.tree: no file '" + sc.mission.tree +
                   "' (paths are relative to the repository root)";
      std::fprintf(stderr, "quadsag_run: %s\n", rec.reason.c_str());
      return emit(2);
    }
  }

  const std::string graph_file = opt.graph_file.empty() ? RepoRoot() + "/configs/graphs/sim.yaml"
                                                        : ResolvePath(opt.graph_file);
  launcher::Graph graph;
  if (!launcher::LoadGraph(graph_file, &graph, &error)) {
    rec.reason = error;
    std::fprintf(stderr, "quadsag_run: %s\n", error.c_str());
    return emit(2);
  }
  // The launcher resolves the key the same way; the runner needs it to check what it judges by.
  std::string key_file;
  std::optional<bus::BusKey> key;
  if (!launcher::ResolveBusKeyFile(opt.key_file, std::getenv(bus::kBusKeyFileEnv),
                                   graph.bus_key_file, &key_file, &error, &key)) {
    rec.reason = "authenticated bus: " + error;
    std::fprintf(stderr, "quadsag_run: %s\n", rec.reason.c_str());
    return emit(2);
  }
  // The operator's E-stop RESET is signed on a keyed bus; nothing else the injector sends is.
  bus::BusAuth operator_auth(bus::MakeSourceId("sag run"), key);
  std::unique_ptr<bus::Mac> operator_mac = key ? std::make_unique<bus::Mac>(*key) : nullptr;
  {
    std::vector<std::string> process_names;
    for (const auto& p : graph.processes) process_names.push_back(p.name);
    std::vector<Injection> injections;
    for (const auto& spec : opt.inject) {
      Injection inj;
      if (!ParseInjection(spec, process_names, &inj, &error)) {
        rec.reason = error;
        std::fprintf(stderr, "quadsag_run: %s\n", error.c_str());
        return emit(2);
      }
      injections.push_back(inj);
    }
    // garbage, forge and clock send on the run's own bus, opened below.
    injector.emplace(
        std::move(injections), [&](const std::string& channel, const std::vector<uint8_t>& bytes) {
          if (inject_bus != nullptr)
            inject_bus->publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
        });
    if (operator_mac != nullptr)
      injector->SetOperatorPublish(
          [&](const std::string& channel, const std::vector<uint8_t>& bytes) {
            if (inject_bus == nullptr) return;
            const auto d = bus::SealedDatagram(operator_auth, operator_mac.get(), channel, bytes);
            if (!d.empty()) inject_bus->publish(channel, d.data(), static_cast<unsigned>(d.size()));
          });
  }

  // The run folder: what was run (scenario, graph) next to what happened (log, outputs).
  std::string run_dir = opt.log_dir;
  if (run_dir.empty()) {
    const char* root = std::getenv("QUADSAG_RUN_ROOT");
    run_dir = std::string(root && root[0] ? root : "runs") + "/run-" + sc.name + "-" + Stamp() +
              "-" + std::to_string(getpid());
  }
  run_dir = fs::absolute(run_dir).lexically_normal().string();
  std::error_code ec;
  fs::create_directories(run_dir, ec);
  if (ec || !fs::is_directory(run_dir)) {
    rec.reason = "cannot create the run folder " + run_dir + ": " + ec.message();
    std::fprintf(stderr, "quadsag_run: %s\n", rec.reason.c_str());
    return emit(2);
  }
  fs::copy_file(scenario_path, run_dir + "/scenario.yaml", fs::copy_options::overwrite_existing,
                ec);
  GraphOverrides ov;
  ov.scenario_path = run_dir + "/scenario.yaml";
  ov.seed = opt.seed;
  ov.realtime = opt.realtime;
  ov.target_class = sc.target.object_class;
  ov.tree_path = tree;
  std::string graph_text;
  if (ec || !DeriveGraph(graph_file, ov, &graph_text, &error) ||
      !WriteText(run_dir + "/graph.yaml", graph_text)) {
    rec.reason = ec ? "cannot copy the scenario into " + run_dir + ": " + ec.message()
                    : (error.empty() ? "cannot write " + run_dir + "/graph.yaml" : error);
    std::fprintf(stderr, "quadsag_run: %s\n", rec.reason.c_str());
    return emit(2);
  }
  rec.log = run_dir + "/bus.lcmlog";

  // A private bus before any LCM instance or thread exists.
  if (opt.isolate) {
    switch (launcher::EnterPrivateNetwork(&error)) {
      case launcher::Isolation::kIsolated:
        break;
      case launcher::Isolation::kUnavailable:
        std::fprintf(stderr,
                     "quadsag_run: no network namespace (%s); running on this host's loopback "
                     "with ttl=0\n",
                     error.c_str());
        for (const auto& spec : opt.inject) {
          if (spec.rfind("loss:", 0) != 0) continue;
          // Datagram loss is set up on the namespace's own loopback only, never the host's.
          rec.reason =
              "--inject " + spec + " needs the run's own network namespace (" + error + ")";
          std::fprintf(stderr, "quadsag_run: %s\n", rec.reason.c_str());
          return emit(1);
        }
        break;
      case launcher::Isolation::kBroken:
        rec.reason = "network namespace without a working loopback: " + error;
        std::fprintf(stderr, "quadsag_run: %s\n", rec.reason.c_str());
        return emit(1);
    }
  }
  if (!opt.isolate) {
    for (const auto& spec : opt.inject) {
      if (spec.rfind("loss:", 0) != 0) continue;
      rec.reason = "--inject " + spec + " needs the run's own network namespace (not --no-isolate)";
      std::fprintf(stderr, "quadsag_run: %s\n", rec.reason.c_str());
      return emit(2);
    }
  }
  if (!injector->SetUpLoss(&error)) {
    rec.reason = error;
    std::fprintf(stderr, "quadsag_run: %s\n", error.c_str());
    return emit(1);
  }
  const std::string url = launcher::WithTtlZero(
      launcher::ResolveLcmUrl(opt.lcm_url, std::getenv("LCM_DEFAULT_URL"), graph.lcm_url));
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    rec.reason = "cannot open the LCM bus at '" + url + "'";
    std::fprintf(stderr, "quadsag_run: %s\n", rec.reason.c_str());
    return emit(1);
  }
  inject_bus = &lcm;
  MonitorConfig mc;
  mc.lift_height = sc.success.lift_height;
  mc.hold_time = sc.success.hold_time;
  mc.duration = sc.duration;
  mc.expect_grasp = sc.mission.tree.empty();
  RunMonitor monitor(mc);
  Listener listener;
  listener.monitor = &monitor;
  bus::RawGate gate(key);
  listener.gate = &gate;
  std::vector<std::string> graph_processes;
  for (const auto& p : graph.processes) graph_processes.push_back(p.name);
  if (injector->any()) {  // the receivers' drop counters go into the JSON line
    listener.processes = &graph_processes;
    listener.counters = &heartbeat_counters;
  }
  lcm.subscribeFunction("SIM_TRUTH", &OnChecked<sim_truth_t, &Listener::OnTruth>, &listener);
  lcm.subscribeFunction("BT_STATUS", &OnChecked<bt_status_t, &Listener::OnBt>, &listener)
      ->setQueueCapacity(1000);
  // The grasp attempts (reach, close) against the target's SIM_TRUTH position; 50 Hz.
  lcm.subscribeFunction("SAG_COMMAND", &OnChecked<sag_command_t, &Listener::OnSag>, &listener)
      ->setQueueCapacity(200);
  lcm.subscribeFunction("HEARTBEAT", &OnChecked<heartbeat_t, &Listener::OnHeartbeat>, &listener)
      ->setQueueCapacity(200);
  lcm.subscribeFunction("ESTOP", &OnChecked<estop_t, &Listener::OnEstop>, &listener)
      ->setQueueCapacity(64);

  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);

  LauncherStart start;
  start.launcher = SelfDir() + "/quadsag_launch";
  start.graph_file = run_dir + "/graph.yaml";
  start.run_dir = run_dir;
  start.lcm_url = url;
  start.key_file = key_file;
  start.repo_root = RepoRoot();
  start.record = true;
  start.verbose = opt.verbose;
  const pid_t launcher_pid = StartLauncher(start, &error);
  if (launcher_pid < 0) {
    rec.reason = error;
    return emit(1);
  }

  std::vector<std::string> names;
  for (const auto& p : graph.processes) names.push_back(p.name);
  const double startup_limit_s = 90.0;  // the simulator's ready timeout is 30 s of that
  const double stall_limit_s = 30.0;
  const double wall_limit_s = opt.wall_timeout_s.value_or(90.0 + 6.0 * sc.duration);
  events.emplace(run_dir + "/events.log");
  int launcher_status = 0;
  bool launcher_gone = false;
  std::string shown_phase;
  bool shown_aligned = false;
  while (!monitor.finished()) {
    lcm.handleTimeout(100);
    const double now = WallNow();
    if (opt.progress) {
      const Outcome& o = monitor.outcome();
      if (o.last_phase != shown_phase) {
        shown_phase = o.last_phase;
        std::fprintf(stderr, "[run] %7.2f s sim  %6.1f s wall  phase %s\n", o.sim_time,
                     now - wall_start, shown_phase.c_str());
      }
      if (o.t_aligned && !shown_aligned) {
        shown_aligned = true;
        std::fprintf(stderr, "[run] %7.2f s sim  %6.1f s wall  aligned with the target\n",
                     *o.t_aligned, now - wall_start);
      }
    }
    if (g_interrupted) {
      monitor.Fail("interrupted");
      break;
    }
    if (const std::string why = events->Poll(run_dir, now); !why.empty()) {
      monitor.Fail(why);
      break;
    }
    if (injector->any() && listener.last_sim_time >= 0) {
      for (const std::string& line : injector->Poll(listener.last_sim_time, events->pids(), now))
        std::fprintf(stderr, "[run] inject %s\n", line.c_str());
    }
    if (waitpid(launcher_pid, &launcher_status, WNOHANG) == launcher_pid) {
      launcher_gone = true;
      const std::string tail = TailLines(run_dir + "/launch.log", 2);
      monitor.Fail("the launcher ended early (" + DescribeWaitStatus(launcher_status) + ")" +
                   (tail.empty() ? "" : ": " + tail));
      break;
    }
    if (!monitor.has_truth() && now - wall_start > startup_limit_s) {
      const std::string silent = listener.Silent(names, now, 1e9);
      monitor.Fail("no SIM_TRUTH on the bus " + std::to_string(static_cast<int>(startup_limit_s)) +
                   " s after the start" +
                   (silent.empty() ? "" : " (no heartbeat yet from: " + silent + ")"));
      break;
    }
    if (monitor.has_truth() && now - listener.last_truth_wall > stall_limit_s) {
      const std::string silent = listener.Silent(names, now, 5.0);
      char buf[160];
      std::snprintf(buf, sizeof(buf), "sim time stopped at %.2f s for %.0f s of wall time",
                    listener.last_sim_time, stall_limit_s);
      monitor.Fail(buf + (silent.empty() ? std::string(" (every process sends heartbeats)")
                                         : " (no heartbeat for 5 s from: " + silent + ")"));
      break;
    }
    if (now - wall_start > wall_limit_s) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), "wall-clock limit of %.0f s reached at %.2f s of sim time",
                    wall_limit_s, listener.last_sim_time);
      monitor.Fail(buf);
      break;
    }
  }
  const double run_end = WallNow();
  injector->ResumeAll();  // nothing stays stopped, or the launcher's stop would wait on it

  // Stop the graph: SIGINT, the launcher stops its processes in reverse dependency order and
  // the logger last. SIGKILL to its group if it has not finished 20 s later. When the launcher
  // is stopping already (a required process failed), it is only waited for: one stop, so
  // lcm-logger always closes its log cleanly.
  events->Poll(run_dir, WallNow());
  if (!launcher_gone) {
    if (!events->shutdown()) kill(launcher_pid, SIGINT);
    const double deadline = WallNow() + 20.0;
    while (waitpid(launcher_pid, &launcher_status, WNOHANG) == 0) {
      if (WallNow() > deadline) {
        std::fprintf(stderr, "quadsag_run: the launcher did not stop in 20 s; killing it\n");
        kill(-launcher_pid, SIGKILL);
        waitpid(launcher_pid, &launcher_status, 0);
        break;
      }
      usleep(50 * 1000);
    }
  }

  const Outcome& out = monitor.outcome();
  rec.result = ResultName(out.result);
  rec.reason = out.reason;
  rec.t_found = out.t_found;
  rec.t_aligned = out.t_aligned;
  rec.t_approached = out.t_approached;
  rec.t_grasped = out.t_grasped;
  rec.sim_time = out.sim_time;
  rec.max_lift = out.max_lift;
  rec.closes = out.closes;
  rec.displaced_closes = out.displaced_closes;
  rec.wall_time = WallNow() - wall_start;
  if (listener.first_truth_wall > 0.0 && run_end > listener.first_truth_wall)
    rec.rtf =
        (listener.last_sim_time - listener.first_sim_time) / (run_end - listener.first_truth_wall);
  if (!fs::exists(rec.log)) rec.log.clear();

  if (opt.video && !rec.log.empty()) {
    const std::string avi = run_dir + "/bus.avi";
    const std::string cmd = "'" + SelfDir() + "/quadsag_viz' video '" + rec.log + "' --out '" +
                            avi + "' --scenario '" + run_dir + "/scenario.yaml' >'" + run_dir +
                            "/video.log' 2>&1";
    if (std::system(cmd.c_str()) == 0 && fs::exists(avi)) {
      rec.video = avi;
    } else {
      std::fprintf(stderr, "quadsag_run: the video failed: %s (see %s/video.log)\n",
                   TailLines(run_dir + "/video.log", 2).c_str(), run_dir.c_str());
    }
  }
  events->Poll(run_dir, WallNow());  // restarts up to the end
  WriteText(run_dir + "/result.json", json() + "\n");
  std::fprintf(stderr, "quadsag_run: %s: %s: %s\n", sc.name.c_str(), rec.result.c_str(),
               rec.reason.c_str());
  return emit(rec.result == "grasped" ? 0 : 1);
}

// ----------------------------------------------------------------------------------- batch

struct BatchItem {
  std::string file;
  std::optional<uint64_t> seed;
};

struct BatchOptions {
  std::vector<BatchItem> items;
  int jobs = 1;
  int seeds = 0;
  std::string out_dir;
  std::string csv;
  bool realtime = false;
  std::optional<double> wall_timeout_s;
};

BatchOptions ParseBatch(const std::vector<std::string>& args) {
  BatchOptions o;
  std::vector<std::string> files;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "--jobs")
      o.jobs = static_cast<int>(ParsePositive(a, value()));
    else if (a == "--seeds")
      o.seeds = static_cast<int>(ParsePositive(a, value()));
    else if (a == "--out")
      o.out_dir = value();
    else if (a == "--csv")
      o.csv = value();
    else if (a == "--realtime")
      o.realtime = true;
    else if (a == "--wall-timeout")
      o.wall_timeout_s = ParsePositive(a, value());
    else if (!a.empty() && a[0] == '-')
      throw UsageError("unknown flag '" + a + "'");
    else
      files.push_back(a);
  }
  if (files.empty()) throw UsageError("batch: which scenarios? (.yaml files)");
  for (const auto& f : files) {
    const auto at = f.rfind('@');
    if (at != std::string::npos && at + 1 < f.size() && f.find('/', at) == std::string::npos) {
      o.items.push_back({f.substr(0, at), ParseSeed("FILE@SEED", f.substr(at + 1))});
    } else {
      o.items.push_back({f, std::nullopt});
    }
  }
  return o;
}

int Batch(BatchOptions opt) {
  const double wall_start = WallNow();
  // Check every file first: a typo should not surface an hour into the batch.
  std::vector<BatchItem> runs;
  int bad = 0;
  for (const auto& item : opt.items) {
    scenario::Scenario sc;
    std::string error;
    if (!scenario::LoadScenario(ResolvePath(item.file), &sc, &error, item.seed)) {
      std::fprintf(stderr, "quadsag_run: %s\n", error.c_str());
      ++bad;
      continue;
    }
    if (!item.seed && opt.seeds > 0 && !sc.randomize.empty()) {
      for (int s = 1; s <= opt.seeds; ++s) runs.push_back({item.file, static_cast<uint64_t>(s)});
    } else {
      runs.push_back(item);
    }
  }
  if (bad > 0) {
    std::fprintf(stderr, "quadsag_run: batch: %d scenario file(s) do not load; nothing run\n", bad);
    return 2;
  }
  std::string out_dir = opt.out_dir;
  if (out_dir.empty()) {
    const char* root = std::getenv("QUADSAG_RUN_ROOT");
    out_dir = std::string(root && root[0] ? root : "runs") + "/batch-" + Stamp();
  }
  out_dir = fs::absolute(out_dir).lexically_normal().string();
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (opt.csv.empty()) opt.csv = out_dir + "/batch.csv";
  std::fprintf(stderr, "quadsag_run: batch of %zu runs, %d at a time, into %s\n", runs.size(),
               opt.jobs, out_dir.c_str());

  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  std::vector<RunJob> jobs;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%03zu-", i + 1);
    const std::string stem = fs::path(runs[i].file).stem().string();
    jobs.push_back(
        {runs[i].file, runs[i].seed,
         out_dir + "/" + name + stem + (runs[i].seed ? "-s" + std::to_string(*runs[i].seed) : ""),
         stem});
  }
  RunnerOptions ro;
  ro.self = SelfDir() + "/quadsag_run";
  ro.jobs = opt.jobs;
  ro.realtime = opt.realtime;
  ro.wall_timeout_s = opt.wall_timeout_s;
  ro.interrupted = &g_interrupted;
  std::vector<RunRecord> records = RunJobs(jobs, ro, nullptr);
  const std::string table = BatchTable(records, WallNow() - wall_start);
  std::printf("%s", table.c_str());
  std::string jsonl;
  bool all_pass = !records.empty() && !g_interrupted;
  for (const auto& r : records) {
    jsonl += ToJson(r) + "\n";
    all_pass = all_pass && r.pass();
  }
  WriteText(out_dir + "/batch.jsonl", jsonl);
  WriteText(out_dir + "/summary.txt", table);
  if (!WriteText(opt.csv, BatchCsv(records))) {
    std::fprintf(stderr, "quadsag_run: cannot write %s\n", opt.csv.c_str());
  }
  std::printf("CSV: %s\n", opt.csv.c_str());
  return all_pass ? 0 : 1;
}

}  // namespace
}  // namespace quadsag::run

int main(int argc, char** argv) {
  using namespace quadsag::run;
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
      std::fputs(kUsage, args.empty() ? stderr : stdout);
      return args.empty() ? 2 : 0;
    }
    const std::string cmd = args[0];
    args.erase(args.begin());
    for (const auto& a : args)
      if ((a == "-h" || a == "--help") && cmd != "soak") {
        std::fputs(kUsage, stdout);
        if (cmd == "batch") std::fputs(kBenchmarkUsage, stdout);
        return 0;
      }
    if (cmd == "run") return Run(ParseRun(args));
    if (cmd == "batch" && IsBenchmarkBatch(args)) {
      std::string line = "quadsag_run batch";
      for (const auto& a : args) line += " " + a;
      return BenchmarkBatchMain(args, {SelfDir(), RepoRoot(), line});
    }
    if (cmd == "batch") return Batch(ParseBatch(args));
    if (cmd == "soak") return SoakMain(args, {SelfDir(), RepoRoot()});
    throw UsageError("unknown command '" + cmd + "' (run, batch or soak)");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "quadsag_run: %s\n\n%s", e.what(), kUsage);
    return 2;
  }
}
