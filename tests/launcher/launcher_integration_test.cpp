// quadsag_launch on real processes (quadsag_heartbeat_node), every run in its own private
// network namespace (--isolated=strict: the test fails rather than touch the host's network).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "quadsag/heartbeat_t.hpp"

namespace {

const std::string kNode = QUADSAG_HEARTBEAT_NODE;

double NowS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One line of <run_dir>/events.log: "<monotonic s> <what> <name> [key=value...]".
struct Event {
  double t = 0;
  std::string what, name, detail;
  int Pid() const {
    const auto at = detail.find("pid=");
    return at == std::string::npos ? -1 : std::atoi(detail.c_str() + at + 4);
  }
};

// A dead process (gone, or a zombie nobody reaped yet) counts as gone.
bool ProcessGone(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  if (!in) return true;
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto paren = stat.rfind(')');
  return paren == std::string::npos || paren + 2 >= stat.size() || stat[paren + 2] == 'Z' ||
         stat[paren + 2] == 'X';
}

bool WaitUntil(const std::function<bool()>& done, double timeout_s) {
  const double until = NowS() + timeout_s;
  while (NowS() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

class LauncherTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Every launch here is --isolated=strict. Where no network namespace can be made at all (an
    // unprivileged container build), say so instead of touching the host's network.
    if (std::system("unshare --net true 2>/dev/null") != 0 &&
        std::system("unshare --net --map-root-user true 2>/dev/null") != 0)
      GTEST_SKIP() << "no network namespace can be created here (unshare --net refused)";
    char tmpl[] = "/tmp/quadsag-launcher-test-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    run_dir_ = dir_ + "/run";
  }
  void TearDown() override {
    if (launcher_ > 0) {  // a failed assertion left it running: never leak it
      kill(launcher_, SIGKILL);
      waitpid(launcher_, nullptr, 0);
    }
    if (!HasFailure())
      std::system(("rm -rf " + dir_).c_str());
    else
      std::printf("launcher output and run directory kept in %s\n", dir_.c_str());
  }

  // Writes the graph (with NODE replaced by the heartbeat node's path) and starts the launcher.
  void Start(std::string graph, std::vector<std::string> flags) {
    for (std::size_t at; (at = graph.find("NODE")) != std::string::npos;)
      graph.replace(at, 4, kNode);
    const std::string file = dir_ + "/graph.yaml";
    std::ofstream(file) << graph;
    StartFile(file, std::move(flags));
  }

  void StartFile(const std::string& file, std::vector<std::string> flags) {
    std::vector<std::string> args = prefix_;
    for (const std::string& a : {std::string(QUADSAG_LAUNCH), file, isolation_,
                                 std::string("--run-dir"), run_dir_, std::string("--no-color")})
      args.push_back(a);
    args.insert(args.end(), flags.begin(), flags.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string out = dir_ + "/launcher.out";
    launcher_ = fork();
    ASSERT_GE(launcher_, 0);
    if (launcher_ == 0) {
      std::freopen(out.c_str(), "a", stdout);
      std::freopen(out.c_str(), "a", stderr);
      execvp(argv[0], argv.data());
      _exit(127);
    }
  }

  // Waits for the launcher to exit; returns its wait status, or -1 after killing it.
  int Wait(double timeout_s) {
    int status = 0;
    const bool exited =
        WaitUntil([&] { return waitpid(launcher_, &status, WNOHANG) == launcher_; }, timeout_s);
    if (!exited) {
      kill(launcher_, SIGKILL);
      waitpid(launcher_, nullptr, 0);
      status = -1;
    }
    launcher_ = -1;
    return status;
  }

  std::vector<Event> Events() const {
    std::vector<Event> events;
    std::ifstream in(run_dir_ + "/events.log");
    for (std::string line; std::getline(in, line);) {
      std::istringstream ls(line);
      Event e;
      ls >> e.t >> e.what >> e.name;
      std::getline(ls, e.detail);
      if (ls.fail() && e.name.empty()) continue;
      events.push_back(e);
    }
    return events;
  }

  std::vector<Event> Find(const std::string& what, const std::string& name) const {
    std::vector<Event> found;
    for (const auto& e : Events())
      if (e.what == what && e.name == name) found.push_back(e);
    return found;
  }

  // Waits until at least `count` events (what, name) exist.
  bool WaitForEvents(const std::string& what, const std::string& name, std::size_t count,
                     double timeout_s) const {
    return WaitUntil([&] { return Find(what, name).size() >= count; }, timeout_s);
  }

  double First(const std::string& what, const std::string& name) const {
    const auto found = Find(what, name);
    EXPECT_FALSE(found.empty()) << "no '" << what << "' event for " << name << "\n" << Output();
    return found.empty() ? -1.0 : found.front().t;
  }

  std::string Output() const { return ReadText(dir_ + "/launcher.out"); }

  std::string dir_, run_dir_;
  std::vector<std::string> prefix_;  // a wrapper command the launcher runs under
  std::string isolation_ = "--isolated=strict";
  pid_t launcher_ = -1;
};

bool ExitedWith(int status, int code) {
  return WIFEXITED(status) && WEXITSTATUS(status) == code;
}

TEST_F(LauncherTest, StartsInDependencyOrderAndWaitsForHeartbeats) {
  Start(R"(name: order
processes:
  - {name: c, command: [NODE, --name, c, --rate, "20"], depends_on: [b], ready: heartbeat}
  - {name: a, command: [NODE, --name, a, --rate, "20", --delay-s, "1.0"], ready: heartbeat}
  - {name: b, command: [NODE, --name, b, --rate, "20", --delay-s, "0.5"], depends_on: [a],
     ready: heartbeat}
)",
        {"--duration", "4"});
  const int status = Wait(20);
  ASSERT_TRUE(ExitedWith(status, 0)) << status << "\n" << Output();
  const double start_a = First("start", "a"), ready_a = First("ready", "a");
  const double start_b = First("start", "b"), ready_b = First("ready", "b");
  const double start_c = First("start", "c");
  EXPECT_LT(start_a, ready_a);
  EXPECT_LT(ready_a, start_b);
  EXPECT_LT(start_b, ready_b);
  EXPECT_LT(ready_b, start_c);
  // The dependents really waited for the slow starts' first heartbeats.
  EXPECT_GE(ready_a - start_a, 0.95);
  EXPECT_GE(ready_b - start_b, 0.45);
  // Cross-check with the node's own clock (CLOCK_MONOTONIC, shared by every process).
  double first_heartbeat_a = 0;
  const std::string log_a = ReadText(run_dir_ + "/a.log");
  const auto at = log_a.find("first heartbeat at mono ");
  ASSERT_NE(at, std::string::npos) << log_a;
  first_heartbeat_a = std::atof(log_a.c_str() + at + 24);
  EXPECT_GT(start_b, first_heartbeat_a);
  // Output is prefixed by name and saved per process.
  EXPECT_NE(Output().find("c | c: first heartbeat"), std::string::npos) << Output();
  EXPECT_NE(ReadText(run_dir_ + "/c.log").find("c: stopping after"), std::string::npos);
  std::printf(
      "measured: a ready %.3f s after start (delay 1.0), b started %.3f s after a's "
      "first heartbeat\n",
      ready_a - start_a, start_b - first_heartbeat_a);
}

TEST_F(LauncherTest, RestartsAKilledProcessWithinItsBackoff) {
  Start(R"(name: restart
processes:
  - name: x
    command: [NODE, --name, x, --rate, "20"]
    ready: heartbeat
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 4, max_restarts: 5}
)",
        {"--duration", "30"});
  const double expected_delays[] = {0.5, 1.0};  // doubles on a quick second failure
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(WaitForEvents("ready", "x", k + 1, 10)) << Output();
    const int pid = Find("start", "x").back().Pid();
    ASSERT_GT(pid, 0);
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    const double killed_at = NowS();
    ASSERT_TRUE(WaitForEvents("start", "x", k + 2, 10)) << Output();
    const double restarted_at = Find("start", "x").back().t;
    const double exit_at = Find("exit", "x").back().t;
    EXPECT_NE(Find("start", "x").back().Pid(), pid);
    const double delay = restarted_at - exit_at;
    EXPECT_GE(delay, expected_delays[k] - 0.02);
    EXPECT_LE(delay, expected_delays[k] + 1.0);  // generous: a loaded machine
    EXPECT_LE(restarted_at - killed_at, expected_delays[k] + 1.5);
    std::printf(
        "measured: restart %d came %.3f s after the exit (backoff %.1f s), %.3f s after "
        "SIGKILL\n",
        k + 1, delay, expected_delays[k], restarted_at - killed_at);
  }
  ASSERT_TRUE(WaitForEvents("ready", "x", 3, 10)) << Output();
  kill(launcher_, SIGINT);
  const int status = Wait(15);
  EXPECT_TRUE(ExitedWith(status, 0)) << status << "\n" << Output();
}

TEST_F(LauncherTest, SigintStopsEverythingAndEscalatesToSigkill) {
  Start(R"(name: stop
shutdown_grace_s: 1.0
processes:
  - {name: base, command: [NODE, --name, base, --rate, "20"], ready: heartbeat}
  - {name: stubborn, command: [NODE, --name, stubborn, --ignore-sigint], depends_on: [base],
     ready: heartbeat}
  - name: shell
    command: [bash, -c, "sleep 300 & echo grandchild $!; exec NODE --name shell"]
    depends_on: [base]
    ready: heartbeat
)",
        {});
  for (const char* name : {"base", "stubborn", "shell"})
    ASSERT_TRUE(WaitForEvents("ready", name, 1, 10)) << name << "\n" << Output();
  std::vector<int> pids;
  for (const char* name : {"base", "stubborn", "shell"})
    pids.push_back(Find("start", name)[0].Pid());
  int grandchild = -1;
  ASSERT_TRUE(WaitUntil(
      [&] {
        const std::string log = ReadText(run_dir_ + "/shell.log");
        const auto at = log.find("grandchild ");
        if (at != std::string::npos) grandchild = std::atoi(log.c_str() + at + 11);
        return grandchild > 0;
      },
      5));
  pids.push_back(grandchild);
  for (int pid : pids) ASSERT_FALSE(ProcessGone(pid)) << pid;

  const double sigint_at = NowS();
  kill(launcher_, SIGINT);
  const int status = Wait(15);
  const double stopped_after = NowS() - sigint_at;
  EXPECT_TRUE(ExitedWith(status, 0)) << status << "\n" << Output();
  EXPECT_TRUE(WaitUntil(
      [&] {
        for (int pid : pids)
          if (!ProcessGone(pid)) return false;
        return true;
      },
      3))
      << "a process outlived the launcher";
  for (int pid : pids) EXPECT_TRUE(ProcessGone(pid)) << "pid " << pid << " is still alive";

  // Everyone got SIGINT; only the one that ignores it needed SIGKILL, after the grace period.
  for (const char* name : {"base", "stubborn", "shell"}) EXPECT_EQ(Find("sigint", name).size(), 1u);
  EXPECT_EQ(Find("sigkill", "stubborn").size(), 1u) << Output();
  EXPECT_TRUE(Find("sigkill", "base").empty());
  EXPECT_TRUE(Find("sigkill", "shell").empty());
  EXPECT_GE(First("sigkill", "stubborn") - First("sigint", "stubborn"), 0.99);
  EXPECT_GE(stopped_after, 0.99);
  // Reverse dependency order: base is asked to stop only after its dependents have exited.
  EXPECT_GE(First("sigint", "base"), First("exit", "stubborn"));
  EXPECT_GE(First("sigint", "base"), First("exit", "shell"));
  std::printf("measured: stop took %.3f s with a 1.0 s grace period\n", stopped_after);
}

TEST_F(LauncherTest, ChildrenDieWhenTheLauncherIsKilledHard) {
  Start(R"(name: orphans
processes:
  - {name: a, command: [NODE, --name, a], ready: heartbeat}
  - {name: b, command: [NODE, --name, b, --ignore-sigint], depends_on: [a], ready: heartbeat}
)",
        {});
  ASSERT_TRUE(WaitForEvents("ready", "b", 1, 10)) << Output();
  const std::vector<int> pids = {Find("start", "a")[0].Pid(), Find("start", "b")[0].Pid()};
  for (int pid : pids) ASSERT_FALSE(ProcessGone(pid));
  kill(launcher_, SIGKILL);
  Wait(5);
  EXPECT_TRUE(WaitUntil([&] { return ProcessGone(pids[0]) && ProcessGone(pids[1]); }, 3));
  for (int pid : pids) EXPECT_TRUE(ProcessGone(pid)) << "pid " << pid << " outlived the launcher";
}

TEST_F(LauncherTest, RecordWritesTheBusIncludingTheLastHeartbeats) {
  Start(R"(name: record
processes:
  - {name: a, command: [NODE, --name, a, --rate, "20"], ready: heartbeat}
  - {name: b, command: [NODE, --name, b, --rate, "20"], depends_on: [a], ready: heartbeat}
)",
        {"--record", "--duration", "3"});
  const int status = Wait(20);
  ASSERT_TRUE(ExitedWith(status, 0)) << status << "\n" << Output();
  lcm::LogFile log(run_dir_ + "/bus.lcmlog", "r");
  ASSERT_TRUE(log.good()) << Output();
  std::map<std::string, int> heartbeats;
  std::set<std::string> stopping;  // each node's last heartbeat says STOPPING
  int other = 0;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    if (e->channel != "HEARTBEAT") {
      ++other;
      continue;
    }
    quadsag::heartbeat_t hb;
    ASSERT_GE(hb.decode(e->data, 0, e->datalen), 0);
    ++heartbeats[hb.process];
    if (hb.state == quadsag::heartbeat_t::STOPPING) stopping.insert(hb.process);
  }
  EXPECT_GE(heartbeats["a"], 30);  // 20 Hz for about 3 s
  EXPECT_GE(heartbeats["b"], 20);
  EXPECT_EQ(other, 0);
  // The recorder stopped after everyone else, gently: the final heartbeats made it in.
  EXPECT_EQ(stopping, (std::set<std::string>{"a", "b"}));
  std::printf("measured: %d + %d heartbeats recorded\n", heartbeats["a"], heartbeats["b"]);

  // The recorded log exports to CSV: a header and one row per HEARTBEAT, in log order.
  const std::string csv = dir_ + "/heartbeat.csv";
  const std::string cmd = std::string(QUADSAG_LOG) + " export " + run_dir_ +
                          "/bus.lcmlog --channel HEARTBEAT --csv --out " + csv + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(csv);
  std::string header, line;
  ASSERT_TRUE(std::getline(in, header));
  EXPECT_EQ(header.rfind("log_utime,channel,", 0), 0u) << header;
  EXPECT_NE(header.find("process"), std::string::npos) << header;
  int rows = 0, rows_a = 0;
  while (std::getline(in, line)) {
    ++rows;
    rows_a += line.find(",a,") != std::string::npos;
  }
  EXPECT_EQ(rows, heartbeats["a"] + heartbeats["b"]);
  EXPECT_EQ(rows_a, heartbeats["a"]);
}

TEST_F(LauncherTest, RequiredProcessFailingForGoodFailsTheLaunch) {
  Start(R"(name: failing
processes:
  - {name: steady, command: [NODE, --name, steady]}
  - name: crashy
    command: [NODE, --name, crashy, --exit-after, "0.2", --exit-code, "3"]
    restart: {policy: on-failure, backoff_s: 0.1, max_backoff_s: 0.2, max_restarts: 2}
)",
        {"--duration", "30"});
  const int status = Wait(20);
  EXPECT_TRUE(ExitedWith(status, 1)) << status << "\n" << Output();
  EXPECT_EQ(Find("start", "crashy").size(), 3u);  // first run + 2 restarts
  EXPECT_EQ(Find("failed", "crashy").size(), 1u);
  EXPECT_EQ(Find("sigint", "steady").size(), 1u);
  EXPECT_NE(Output().find("'crashy' failed for good (exit status 3; gave up after 2 restarts)"),
            std::string::npos)
      << Output();
}

TEST_F(LauncherTest, ReadinessTimeoutIsAClearError) {
  Start(R"(name: silent
processes:
  - {name: mute, command: [sleep, "30"], ready: heartbeat, ready_timeout_s: 1}
  - {name: after, command: [NODE, --name, after], depends_on: [mute]}
)",
        {});
  const int status = Wait(15);
  EXPECT_TRUE(ExitedWith(status, 1)) << status << "\n" << Output();
  EXPECT_TRUE(Find("start", "after").empty());
  EXPECT_NE(Output().find("'mute' sent no HEARTBEAT within 1 s"), std::string::npos) << Output();
}

TEST_F(LauncherTest, BadGraphIsAUsageError) {
  Start(R"(name: bad
processes:
  - {name: a, command: [NODE, --name, a], depends_on: [nobody]}
)",
        {});
  const int status = Wait(10);
  EXPECT_TRUE(ExitedWith(status, 2)) << status;
  EXPECT_NE(Output().find("graph.yaml: processes[0].depends_on[0]: 'a' depends on unknown "
                          "process 'nobody' (known: a)"),
            std::string::npos)
      << Output();
}

TEST_F(LauncherTest, HostFilterWaitsForRemoteHeartbeats) {
  // On host pc, "remote" belongs to host jetson; a pc process plays its part on the bus.
  Start(R"(name: hosts
processes:
  - {name: remote, host: jetson, command: [NODE, --name, remote], ready: heartbeat}
  - {name: stand_in, host: pc, command: [NODE, --name, remote, --delay-s, "1.0"]}
  - {name: user, host: pc, command: [NODE, --name, user], depends_on: [remote]}
)",
        {"--host", "pc", "--duration", "3"});
  const int status = Wait(20);
  ASSERT_TRUE(ExitedWith(status, 0)) << status << "\n" << Output();
  EXPECT_TRUE(Find("start", "remote").empty()) << "a remote process was started here";
  EXPECT_EQ(Find("wait", "remote").size(), 1u);
  const double ready_remote = First("ready", "remote");
  EXPECT_GE(ready_remote - First("start", "stand_in"), 0.95);
  EXPECT_GT(First("start", "user"), ready_remote);
}

TEST_F(LauncherTest, FallsBackLoudlyWhenNoNamespaceCanBeMade) {
  // A throwaway user namespace where network namespaces are forbidden (its own limit set to 0)
  // stands for a locked-down container. memq:// keeps this run off every network.
  if (std::system("unshare --user --map-root-user true 2>/dev/null") != 0)
    GTEST_SKIP() << "user namespaces are not available here";
  prefix_ = {"unshare",
             "--user",
             "--map-root-user",
             "bash",
             "-c",
             "echo 0 > /proc/sys/user/max_net_namespaces && echo 0 > "
             "/proc/sys/user/max_user_namespaces && exec \"$0\" \"$@\""};
  isolation_ = "--isolated";
  Start(R"(name: fallback
processes:
  - {name: a, command: [NODE, --name, a]}
)",
        {"--lcm-url", "memq://", "--duration", "1"});
  int status = Wait(15);
  EXPECT_TRUE(ExitedWith(status, 0)) << status << "\n" << Output();
  EXPECT_NE(Output().find("WARNING: --isolated: cannot create a network namespace"),
            std::string::npos)
      << Output();
  EXPECT_EQ(Find("start", "a").size(), 1u);

  isolation_ = "--isolated=strict";  // strict refuses instead
  run_dir_ = dir_ + "/run-strict";
  Start("name: fallback\nprocesses:\n  - {name: a, command: [NODE, --name, a]}\n",
        {"--lcm-url", "memq://", "--duration", "1"});
  status = Wait(15);
  EXPECT_TRUE(ExitedWith(status, 2)) << status << "\n" << Output();
  EXPECT_NE(Output().find("--isolated=strict: cannot create a network namespace"),
            std::string::npos)
      << Output();
}

TEST_F(LauncherTest, DemoGraphRuns) {
  StartFile(std::string(QUADSAG_SOURCE_DIR) + "/configs/graphs/demo.yaml", {"--duration", "3"});
  const int status = Wait(20);
  ASSERT_TRUE(ExitedWith(status, 0)) << status << "\n" << Output();
  for (const char* name :
       {"sim", "trunk_controller", "arm_controller", "detector", "grasp_generator", "supervisor"})
    EXPECT_EQ(Find("ready", name).size(), 1u) << name << "\n" << Output();
  EXPECT_GT(First("start", "supervisor"), First("ready", "detector"));
}

}  // namespace
