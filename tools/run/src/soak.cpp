#include "soak.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "quadsag/bt_status_t.hpp"
#include "quadsag/bus/auth.hpp"
#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/wire.hpp"
#include "quadsag/estop_t.hpp"
#include "quadsag/heartbeat_t.hpp"
#include "quadsag/launcher/graph.hpp"
#include "quadsag/launcher/launcher.hpp"
#include "quadsag/sag_command_t.hpp"
#include "quadsag/scenario/scenario.hpp"
#include "quadsag/sim_control_t.hpp"
#include "quadsag/sim_truth_t.hpp"
#include "run_monitor.hpp"
#include "run_support.hpp"

namespace fs = std::filesystem;

namespace quadsag::run {

bool IsErrorCounter(const std::string& name) {
  // Besides these, any "...error..." (decode_errors, send_errors, control_errors) or timeout.
  static const char* kSuffixes[] = {".rejected", ".unauthenticated", ".replayed"};
  for (const char* s : kSuffixes) {
    const std::size_t n = std::strlen(s);
    if (name.size() > n && name.compare(name.size() - n, n, s) == 0) return true;
  }
  return name.find("timeout") != std::string::npos || name.find("error") != std::string::npos;
}

std::vector<SoakVerdict> JudgeSoak(const std::vector<SoakSample>& samples, double warmup_s,
                                   double max_growth,
                                   const std::map<std::string, int64_t>& per_mission_allowed) {
  std::map<std::string, std::vector<const SoakSample*>> by_process;
  for (const auto& s : samples) by_process[s.process].push_back(&s);
  std::vector<SoakVerdict> out;
  for (const auto& [process, list] : by_process) {
    SoakVerdict v;
    v.process = process;
    const auto start_it = std::find_if(list.begin(), list.end(),
                                       [&](const SoakSample* s) { return s->wall_s >= warmup_s; });
    if (start_it == list.end()) {
      v.grown.push_back("no sample after the warm-up");
      out.push_back(v);
      continue;
    }
    const SoakSample& start = **start_it;
    const SoakSample& end = *list.back();
    v.rss_start_kb = start.rss_kb;
    v.rss_end_kb = end.rss_kb;
    for (auto it = start_it; it != list.end(); ++it) {
      v.rss_max_kb = std::max(v.rss_max_kb, (*it)->rss_kb);
      v.pid_changed |= (*it)->pid != start.pid;
    }
    v.rss_growth = start.rss_kb > 0 ? static_cast<double>(end.rss_kb - start.rss_kb) /
                                          static_cast<double>(start.rss_kb)
                                    : 0.0;
    const int missions = std::max(0, end.mission - start.mission);
    for (const auto& [name, value] : end.errors) {
      const auto before = start.errors.find(name);
      const int64_t grew = value - (before == start.errors.end() ? 0 : before->second);
      const auto allowed = per_mission_allowed.find(name);
      const int64_t allowance =
          allowed == per_mission_allowed.end() ? 0 : allowed->second * (missions + 1);
      if (grew > allowance) v.grown.push_back(name + " +" + std::to_string(grew));
    }
    v.ok = !v.pid_changed && v.grown.empty() && std::abs(v.rss_growth) <= max_growth;
    out.push_back(v);
  }
  return out;
}

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) {
  g_stop = true;
}

double MonoNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int64_t RssKb(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/statm");
  long long pages_total = 0, pages_resident = 0;
  if (!(in >> pages_total >> pages_resident)) return -1;
  return pages_resident * (sysconf(_SC_PAGESIZE) / 1024);
}

struct SoakOptions {
  double minutes = 30;
  std::string scenario = "configs/scenarios/thesis/grasp_bottle_ground.yaml";
  std::string graph;
  std::string out;
  std::string key_file;
  double sample_s = 10;
  double max_growth = 0.05;
  bool lockstep = false;  // --lockstep: missions paced by the slowest process, not the wall clock
  // --allow NAME=N per mission. Each mission restarts the robot clock (the scenario reload
  // starts the simulator's time over), and a clock takes a restart only on the third state that
  // continues from it: the first two are rejected by design (quadsag/bus/clock.hpp).
  std::map<std::string, int64_t> allow = {{"ROBOT_STATE.rejected", 2}, {"CAMERA.rejected", 2}};
};

constexpr char kSoakUsage[] =
    R"(usage: quadsag_run soak [--minutes M] [--scenario FILE] [--graph FILE]
                        [--out DIR] [--sample-s S] [--max-growth F] [--allow NAME=N]...
                        [--key FILE] [--lockstep]

Runs the graph (default configs/graphs/sim.yaml) in real time for M minutes (default 30) in a
private network namespace, missions of the scenario (default the thesis bottle on the ground)
back to back in the same processes: when one ends (grasped, failed, timed out), the E-stop is
engaged, the scenario reloaded (SIM_CONTROL RESET) and the E-stop reset, so every node starts
over. Every S s (default 10) it samples each process' resident memory (/proc/PID/statm) and the
error counters of its heartbeat (rejected, decode_errors, send_errors, unauthenticated,
replayed, timeouts, errors) and its loop overruns (a sign of load, not judged) into <out>/soak.csv, and at the end prints and writes
<out>/soak.md: the missions and, per process, its memory at the end of the first mission and at
the end, and the error counters that grew after the first mission (--allow NAME=N allows N per
mission; by default ROBOT_STATE.rejected=2 and CAMERA.rejected=2, the two stamps of each
mission's clock restart that a robot clock refuses before it takes the third). The bus is not recorded. Exit status 0 when every process kept its memory within
--max-growth (default 0.05), was never restarted, no error counter grew, and every mission ended
as the scenario expects; 1 otherwise; 2 bad usage. --lockstep runs the simulator in lockstep
instead (for a loaded machine, where real time cannot be kept: the missions then test the
processes, not their speed).
)";

SoakOptions ParseSoak(const std::vector<std::string>& args) {
  SoakOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
      return args[++i];
    };
    auto number = [&](double lo, double hi) {
      const std::string v = value();
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(x) || x < lo || x > hi)
        throw std::invalid_argument(a + " needs a number in [" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + "], got '" + v + "'");
      return x;
    };
    if (a == "--minutes")
      o.minutes = number(0.1, 24 * 60);
    else if (a == "--scenario")
      o.scenario = value();
    else if (a == "--graph")
      o.graph = value();
    else if (a == "--out")
      o.out = value();
    else if (a == "--key")
      o.key_file = value();
    else if (a == "--lockstep")
      o.lockstep = true;
    else if (a == "--sample-s")
      o.sample_s = number(1, 600);
    else if (a == "--max-growth")
      o.max_growth = number(0, 10);
    else if (a == "--allow") {
      const std::string v = value();
      const auto eq = v.find('=');
      char* end = nullptr;
      const long long n = eq == std::string::npos ? -1 : std::strtoll(v.c_str() + eq + 1, &end, 10);
      if (eq == std::string::npos || eq == 0 || n < 0 || *end != '\0')
        throw std::invalid_argument("--allow needs NAME=N (N >= 0 per mission), got '" + v + "'");
      o.allow[v.substr(0, eq)] = n;
    } else {
      throw std::invalid_argument("unknown argument '" + a + "'");
    }
  }
  return o;
}

// What the soak hears on the bus: the monitor's inputs, heartbeats (pid and counters per
// process), the driver's E-stop word. On a keyed bus every datagram is checked.
struct Ears {
  std::unique_ptr<RunMonitor> monitor;
  bus::RawGate* gate = nullptr;
  std::map<std::string, int> pid;
  std::map<std::string, std::map<std::string, int64_t>> counters;
  std::map<std::string, int64_t> overruns;  // loop overruns: load, not an error
  bool sim_engaged = false, sim_released = false;
  double last_truth_wall = 0;
  double last_sim_time = -1;
  bool live = false;  // a mission is being watched

  template <class Msg>
  bool Decode(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Msg* msg) {
    std::size_t size = 0;
    return gate->Pass(channel, rbuf->data, rbuf->data_size, &size) &&
           bus::SafeDecode(rbuf->data, size, msg, nullptr);
  }
};

template <class Msg, void (*kHandler)(Ears*, const Msg&)>
void OnMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Ears* ears) {
  Msg msg;
  if (ears->Decode(rbuf, channel, &msg)) kHandler(ears, msg);
}

void OnTruth(Ears* e, const sim_truth_t& m) {
  const double t = 1e-6 * static_cast<double>(m.utime);
  if (t != e->last_sim_time) e->last_truth_wall = MonoNow();
  e->last_sim_time = t;
  if (e->live) e->monitor->OnSimTruth(m);
}
void OnBt(Ears* e, const bt_status_t& m) {
  if (e->live) e->monitor->OnBtStatus(m);
}
void OnSag(Ears* e, const sag_command_t& m) {
  if (e->live) e->monitor->OnSagCommand(m);
}
void OnEstop(Ears* e, const estop_t& m) {
  if (m.source != "sim") return;
  if (m.command == estop_t::ENGAGE) e->sim_engaged = true;
  if (m.command == estop_t::RELEASED) e->sim_released = true;
  if (e->live) e->monitor->OnEstop(m);
}
void OnHeartbeat(Ears* e, const heartbeat_t& m) {
  e->pid[m.process] = m.pid;
  auto& values = e->counters[m.process];
  const std::size_t n =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(0, m.num_counters)),
                            std::min(m.counter_names.size(), m.counter_values.size()));
  for (std::size_t i = 0; i < n; ++i)
    if (IsErrorCounter(m.counter_names[i])) values[m.counter_names[i]] = m.counter_values[i];
  e->overruns[m.process] = m.overruns;
}

}  // namespace

int SoakMain(const std::vector<std::string>& args, const SoakContext& ctx) {
  SoakOptions opt;
  try {
    for (const auto& a : args)
      if (a == "-h" || a == "--help") {
        std::fputs(kSoakUsage, stdout);
        return 0;
      }
    opt = ParseSoak(args);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "quadsag_run soak: %s\n\n%s", e.what(), kSoakUsage);
    return 2;
  }
  const auto resolve = [&](const std::string& p) {
    if (p.empty() || fs::path(p).is_absolute() || fs::exists(p))
      return fs::absolute(p).lexically_normal().string();
    return (fs::path(ctx.repo_root) / p).lexically_normal().string();
  };
  std::string error;
  scenario::Scenario sc;
  const std::string scenario_path = resolve(opt.scenario);
  if (!scenario::LoadScenario(scenario_path, &sc, &error)) {
    std::fprintf(stderr, "quadsag_run soak: %s\n", error.c_str());
    return 2;
  }
  const std::string graph_file =
      opt.graph.empty() ? ctx.repo_root + "/configs/graphs/sim.yaml" : resolve(opt.graph);
  launcher::Graph graph;
  if (!launcher::LoadGraph(graph_file, &graph, &error)) {
    std::fprintf(stderr, "quadsag_run soak: %s\n", error.c_str());
    return 2;
  }
  std::string key_file;
  std::optional<bus::BusKey> key;
  if (!launcher::ResolveBusKeyFile(opt.key_file, std::getenv(bus::kBusKeyFileEnv),
                                   graph.bus_key_file, &key_file, &error, &key)) {
    std::fprintf(stderr, "quadsag_run soak: authenticated bus: %s\n", error.c_str());
    return 2;
  }
  std::string out = opt.out;
  if (out.empty()) {
    const char* root = std::getenv("QUADSAG_RUN_ROOT");
    out = std::string(root && root[0] ? root : "runs") + "/soak-" + Stamp();
  }
  out = fs::absolute(out).lexically_normal().string();
  std::error_code ec;
  fs::create_directories(out, ec);
  fs::copy_file(scenario_path, out + "/scenario.yaml", fs::copy_options::overwrite_existing, ec);
  GraphOverrides ov;
  ov.scenario_path = out + "/scenario.yaml";
  ov.realtime = !opt.lockstep;
  ov.target_class = sc.target.object_class;
  std::string graph_text;
  if (ec || !DeriveGraph(graph_file, ov, &graph_text, &error)) {
    std::fprintf(stderr, "quadsag_run soak: %s\n",
                 ec ? ("cannot write " + out + ": " + ec.message()).c_str() : error.c_str());
    return 2;
  }
  std::ofstream(out + "/graph.yaml") << graph_text;

  switch (launcher::EnterPrivateNetwork(&error)) {
    case launcher::Isolation::kIsolated:
      break;
    case launcher::Isolation::kUnavailable:
      std::fprintf(stderr, "quadsag_run soak: no network namespace (%s); loopback, ttl=0\n",
                   error.c_str());
      break;
    case launcher::Isolation::kBroken:
      std::fprintf(stderr, "quadsag_run soak: network namespace without loopback: %s\n",
                   error.c_str());
      return 1;
  }
  const std::string url = launcher::WithTtlZero(
      launcher::ResolveLcmUrl("", std::getenv("LCM_DEFAULT_URL"), graph.lcm_url));
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::fprintf(stderr, "quadsag_run soak: cannot open the LCM bus at '%s'\n", url.c_str());
    return 1;
  }
  Ears ears;
  bus::RawGate gate(key);
  ears.gate = &gate;
  lcm.subscribeFunction("SIM_TRUTH", &OnMessage<sim_truth_t, &OnTruth>, &ears);
  lcm.subscribeFunction("BT_STATUS", &OnMessage<bt_status_t, &OnBt>, &ears)->setQueueCapacity(1000);
  lcm.subscribeFunction("SAG_COMMAND", &OnMessage<sag_command_t, &OnSag>, &ears)
      ->setQueueCapacity(200);
  lcm.subscribeFunction("HEARTBEAT", &OnMessage<heartbeat_t, &OnHeartbeat>, &ears)
      ->setQueueCapacity(200);
  lcm.subscribeFunction("ESTOP", &OnMessage<estop_t, &OnEstop>, &ears)->setQueueCapacity(64);
  // The soak is the operator here: what it sends is signed on a keyed bus.
  bus::BusAuth auth(bus::MakeSourceId("sag soak"), key);
  std::unique_ptr<bus::Mac> mac = key ? std::make_unique<bus::Mac>(*key) : nullptr;
  const auto send = [&](const char* channel, const auto& msg) {
    const auto d = bus::SealedMessage(auth, mac.get(), channel, msg);
    if (!d.empty()) lcm.publish(channel, d.data(), static_cast<unsigned>(d.size()));
  };
  const auto send_estop = [&](int8_t command) {
    estop_t m{};
    m.utime = bus::WallClockUs();
    m.command = command;
    m.source = "sag soak";
    m.reason = "soak: next mission";
    send("ESTOP", m);
  };

  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  LauncherStart start;
  start.launcher = ctx.self_dir + "/quadsag_launch";
  start.graph_file = out + "/graph.yaml";
  start.run_dir = out;
  start.lcm_url = url;
  start.key_file = key_file;
  start.repo_root = ctx.repo_root;  // not recorded: 30 minutes of camera frames
  const pid_t launcher_pid = StartLauncher(start, &error);
  if (launcher_pid < 0) {
    std::fprintf(stderr, "quadsag_run soak: %s\n", error.c_str());
    return 1;
  }

  MonitorConfig mc;
  mc.lift_height = sc.success.lift_height;
  mc.hold_time = sc.success.hold_time;
  mc.duration = sc.duration;
  mc.expect_grasp = true;
  const std::string expected = sc.mission.expect.empty() ? "grasped" : sc.mission.expect;
  std::vector<std::string> names;
  for (const auto& p : graph.processes) names.push_back(p.name);

  std::ofstream csv(out + "/soak.csv");
  csv << "wall_s,mission,process,pid,rss_kb,error_counters_total,overruns\n";
  std::vector<SoakSample> samples;
  std::vector<std::string> results;  // one per finished mission
  std::map<std::string, int> result_counts;
  std::string failure;
  const double t0 = MonoNow();
  const double end_s = 60.0 * opt.minutes;
  double next_sample = opt.sample_s;
  double first_mission_end = -1;
  enum class Phase { kStarting, kMission, kEngaging, kReloading, kReleasing };
  Phase phase = Phase::kStarting;
  double phase_since = 0;
  double last_reset_sent = -1;
  std::fprintf(stderr, "soak: %s for %.1f min (%s), missions of %s; folder %s\n",
               graph_file.c_str(), opt.minutes, opt.lockstep ? "lockstep" : "real time",
               sc.name.c_str(), out.c_str());
  const auto start_mission = [&](double now) {
    ears.monitor = std::make_unique<RunMonitor>(mc);
    ears.live = true;
    phase = Phase::kMission;
    phase_since = now;
  };
  while (!g_stop) {
    lcm.handleTimeout(50);
    const double now = MonoNow() - t0;
    int status = 0;
    if (waitpid(launcher_pid, &status, WNOHANG) == launcher_pid) {
      failure = "the launcher ended (see " + out + "/launch.log)";
      break;
    }
    if (now >= end_s) break;
    if (phase != Phase::kStarting && ears.last_truth_wall > 0 &&
        MonoNow() - ears.last_truth_wall > 30) {
      failure = "sim time stuck for 30 s of wall time";
      break;
    }
    switch (phase) {
      case Phase::kStarting:
        if (ears.last_sim_time >= 0)
          start_mission(now);
        else if (now > 90)
          failure = "no SIM_TRUTH 90 s after the start";
        break;
      case Phase::kMission:
        if (ears.monitor->finished()) {
          const Outcome& o = ears.monitor->outcome();
          const std::string r = ResultName(o.result);
          results.push_back(r);
          ++result_counts[r];
          if (first_mission_end < 0) first_mission_end = now;
          std::fprintf(stderr, "soak: mission %zu at %.0f s: %s (%s)\n", results.size(), now,
                       r.c_str(), o.reason.c_str());
          ears.live = false;
          ears.sim_engaged = ears.sim_released = false;
          send_estop(estop_t::ENGAGE);
          phase = Phase::kEngaging;
          phase_since = now;
        }
        break;
      case Phase::kEngaging:
        if (ears.sim_engaged) {
          sim_control_t c{};
          c.utime = bus::WallClockUs();
          c.command = sim_control_t::RESET;
          c.quat_W[0] = 1;
          send("SIM_CONTROL", c);
          phase = Phase::kReloading;
          phase_since = now;
        } else if (now - phase_since > 0.5 && now - phase_since < 5) {
          send_estop(estop_t::ENGAGE);  // again until the driver repeats it
          phase_since = now - 0.3;
        } else if (now - phase_since >= 5) {
          failure = "the simulator never latched the soak's E-stop";
        }
        break;
      case Phase::kReloading:
        if (now - phase_since >= 1.0) {
          phase = Phase::kReleasing;
          phase_since = now;
          last_reset_sent = -1;
        }
        break;
      case Phase::kReleasing:
        if (ears.sim_released) {
          start_mission(now);
        } else if (last_reset_sent < 0 || now - last_reset_sent >= 0.1) {
          send_estop(estop_t::RESET);
          last_reset_sent = now;
        }
        if (now - phase_since > 10) failure = "the simulator never released the E-stop";
        break;
    }
    if (!failure.empty()) break;
    if (now >= next_sample) {
      next_sample += opt.sample_s;
      for (const auto& name : names) {
        const auto p = ears.pid.find(name);
        if (p == ears.pid.end()) continue;
        SoakSample s;
        s.wall_s = now;
        s.mission = static_cast<int>(results.size());
        s.process = name;
        s.pid = p->second;
        s.rss_kb = RssKb(p->second);
        s.errors = ears.counters[name];
        int64_t total = 0;
        for (const auto& [k, v] : s.errors) total += v;
        csv << Fixed(now, 1) << "," << s.mission << "," << name << "," << s.pid << "," << s.rss_kb
            << "," << total << "," << ears.overruns[name] << "\n";
        samples.push_back(std::move(s));
      }
      csv.flush();
    }
  }
  // Stop the graph (the launcher stops it in order), SIGKILL after 20 s.
  kill(launcher_pid, SIGINT);
  const double stop_start = MonoNow();
  int status = 0;
  while (waitpid(launcher_pid, &status, WNOHANG) == 0) {
    if (MonoNow() - stop_start > 20) {
      kill(-launcher_pid, SIGKILL);
      waitpid(launcher_pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (g_stop && failure.empty()) failure = "interrupted";

  const double warmup = first_mission_end > 0 ? first_mission_end : end_s;
  const std::vector<SoakVerdict> verdicts = JudgeSoak(samples, warmup, opt.max_growth, opt.allow);
  std::ostringstream md;
  const double ran_min = (MonoNow() - t0) / 60.0;
  md << "# Soak: " << Fixed(ran_min, 1) << " min of " << graph_file << " ("
     << (opt.lockstep ? "lockstep" : "real time") << "), missions of " << sc.name << "\n\n";
  int as_expected = result_counts[expected];
  md << "Missions finished: " << results.size() << " (" << as_expected << " " << expected;
  for (const auto& [r, n] : result_counts)
    if (r != expected) md << ", " << n << " " << r;
  md << ")" << (failure.empty() ? "" : "; stopped early: " + failure) << "\n\n";
  md << "Memory from the end of the first mission (" << Fixed(warmup, 0)
     << " s) to the end; error counters that grew after it:\n\n";
  md << "| process | RSS start MB | RSS end MB | RSS max MB | growth | restarted | counters grown "
        "| ok |\n|---|---|---|---|---|---|---|---|\n";
  bool all_ok =
      failure.empty() && !results.empty() && as_expected == static_cast<int>(results.size());
  for (const auto& v : verdicts) {
    std::string grown;
    for (const auto& g : v.grown) grown += (grown.empty() ? "" : ", ") + g;
    md << "| " << v.process << " | " << Fixed(v.rss_start_kb / 1024.0, 1) << " | "
       << Fixed(v.rss_end_kb / 1024.0, 1) << " | " << Fixed(v.rss_max_kb / 1024.0, 1) << " | "
       << Fixed(100 * v.rss_growth, 1) << " % | " << (v.pid_changed ? "yes" : "no") << " | "
       << (grown.empty() ? "none" : grown) << " | " << (v.ok ? "yes" : "NO") << " |\n";
    all_ok &= v.ok;
  }
  if (verdicts.size() < names.size()) {
    md << "\nNot every process was sampled (" << verdicts.size() << " of " << names.size()
       << ").\n";
    all_ok = false;
  }
  md << "\nLoop overruns over the whole soak (a sign of the machine's load; not judged):";
  for (const auto& name : names) md << " " << name << " " << ears.overruns[name] << ";";
  md << "\n";
  md << "\nSamples every " << Fixed(opt.sample_s, 0) << " s: " << out
     << "/soak.csv. Verdict: " << (all_ok ? "PASS" : "FAIL") << "\n";
  std::ofstream(out + "/soak.md") << md.str();
  std::fputs(md.str().c_str(), stdout);
  return all_ok ? 0 : 1;
}

}  // namespace quadsag::run
