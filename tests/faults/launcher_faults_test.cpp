// The launcher under faults, on real processes (quadsag_heartbeat_node) in a private network
// namespace each (--isolated=strict): a stalled process is killed by its heartbeat watchdog and
// restarted; a stop request during a shutdown the launcher began itself stops the graph once,
// in order, so lcm-logger gets SIGINT and closes its log.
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
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

double NowS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

bool WaitUntil(const std::function<bool()>& done, double timeout_s) {
  const double until = NowS() + timeout_s;
  while (NowS() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

struct Event {
  std::string what, name, detail;
};

class LauncherFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("unshare --net true 2>/dev/null") != 0 &&
        std::system("unshare --net --map-root-user true 2>/dev/null") != 0)
      GTEST_SKIP() << "no network namespace can be created here (unshare --net refused)";
    char tmpl[] = "/tmp/quadsag-faults-test-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    if (launcher_ > 0) {
      kill(launcher_, SIGKILL);
      waitpid(launcher_, nullptr, 0);
    }
    if (!HasFailure())
      std::system(("rm -rf " + dir_).c_str());
    else
      std::printf("run directory kept in %s\n", dir_.c_str());
  }

  void Start(std::string graph, const std::vector<std::string>& flags) {
    for (std::size_t at; (at = graph.find("NODE")) != std::string::npos;)
      graph.replace(at, 4, QUADSAG_HEARTBEAT_NODE);
    std::ofstream(dir_ + "/graph.yaml") << graph;
    std::vector<std::string> args = {QUADSAG_LAUNCH, dir_ + "/graph.yaml", "--isolated=strict",
                                     "--run-dir",    dir_ + "/run",        "--no-color"};
    args.insert(args.end(), flags.begin(), flags.end());
    launcher_ = fork();
    ASSERT_GE(launcher_, 0);
    if (launcher_ == 0) {
      const std::string out = dir_ + "/launcher.out";
      if (!std::freopen(out.c_str(), "a", stdout) || !std::freopen(out.c_str(), "a", stderr))
        _exit(126);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }

  int Wait(double timeout_s) {
    int status = -1;
    if (!WaitUntil([&] { return waitpid(launcher_, &status, WNOHANG) == launcher_; }, timeout_s)) {
      kill(launcher_, SIGKILL);
      waitpid(launcher_, nullptr, 0);
      status = -1;
    }
    launcher_ = -1;
    return status;
  }

  std::vector<Event> Events() const {
    std::vector<Event> events;
    std::ifstream in(dir_ + "/run/events.log");
    for (std::string line; std::getline(in, line);) {
      std::istringstream ls(line);
      std::string stamp;
      Event e;
      ls >> stamp >> e.what >> e.name;
      std::getline(ls, e.detail);
      events.push_back(e);
    }
    return events;
  }
  std::vector<Event> Find(const std::string& what, const std::string& name) const {
    std::vector<Event> out;
    for (const auto& e : Events())
      if (e.what == what && e.name == name) out.push_back(e);
    return out;
  }
  bool WaitFor(const std::string& what, const std::string& name, std::size_t n, double s) const {
    return WaitUntil([&] { return Find(what, name).size() >= n; }, s);
  }
  std::string Output() const {
    std::ifstream in(dir_ + "/launcher.out");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static int Pid(const Event& e) {
    const auto at = e.detail.find("pid=");
    return at == std::string::npos ? -1 : std::atoi(e.detail.c_str() + at + 4);
  }

  std::string dir_;
  pid_t launcher_ = -1;
};

TEST_F(LauncherFaults, AStalledProcessIsKilledByItsHeartbeatWatchdogAndRestarted) {
  Start(R"(name: stall
processes:
  - name: a
    command: [NODE, --name, a, --rate, "5"]
    ready: heartbeat
    heartbeat_timeout_s: 1.0
    restart: {policy: on-failure, backoff_s: 0.2, max_restarts: 2}
)",
        {});
  ASSERT_TRUE(WaitFor("ready", "a", 1, 10)) << Output();
  const auto starts = Find("start", "a");
  ASSERT_EQ(starts.size(), 1u);
  const int pid = Pid(starts[0]);
  ASSERT_GT(pid, 0);
  ASSERT_EQ(kill(pid, SIGSTOP), 0);  // stalled: alive, silent
  ASSERT_TRUE(WaitFor("ready", "a", 2, 15)) << Output();
  kill(launcher_, SIGINT);
  ASSERT_EQ(Wait(20), 0) << Output();
  // stale -> the stopped process killed (signal 9) -> backoff -> a new pid, ready again.
  std::vector<std::string> seq;
  for (const auto& e : Events())
    if (e.name == "a") seq.push_back(e.what);
  const std::vector<std::string> want = {"start", "ready", "stale",  "exit", "backoff",
                                         "start", "ready", "sigint", "exit"};
  EXPECT_EQ(seq, want) << Output();
  const auto exits = Find("exit", "a");
  ASSERT_FALSE(exits.empty());
  EXPECT_NE(exits[0].detail.find("status=9"), std::string::npos) << exits[0].detail;
  EXPECT_NE(Pid(Find("start", "a").back()), pid);
}

TEST_F(LauncherFaults, WatchdogNeedsHeartbeatReadiness) {
  Start(R"(name: bad
processes:
  - {name: a, command: [NODE, --name, a], heartbeat_timeout_s: 2}
)",
        {});
  EXPECT_TRUE(WIFEXITED(Wait(10)));
  EXPECT_NE(Output().find("heartbeat_timeout_s of 'a' needs 'ready: heartbeat'"), std::string::npos)
      << Output();
}

TEST_F(LauncherFaults, AStopRequestDuringItsOwnShutdownStopsTheGraphOnceInOrder) {
  // 'crash' fails for good after 1 s: the launcher stops the graph itself. 'slow' ignores
  // SIGINT, so the stop takes shutdown_grace_s; a runner's SIGINT arrives in that window.
  Start(R"(name: once
shutdown_grace_s: 2
processes:
  - {name: crash, command: [NODE, --name, crash, --exit-after, "1", --exit-code, "3"]}
  - {name: slow, command: [NODE, --name, slow, --ignore-sigint]}
)",
        {"--record"});
  ASSERT_TRUE(WaitUntil(
      [&] {
        for (const auto& e : Events())
          if (e.what == "shutdown") return true;
        return false;
      },
      15))
      << Output();
  kill(launcher_, SIGINT);
  const int status = Wait(30);
  ASSERT_TRUE(WIFEXITED(status)) << status << "\n" << Output();
  EXPECT_EQ(WEXITSTATUS(status), 1);  // a required process failed
  EXPECT_EQ(Find("sigint", "lcm-logger").size(), 1u) << Output();
  EXPECT_TRUE(Find("sigkill", "lcm-logger").empty()) << Output();
  // The process that ignored SIGINT got SIGKILL only after its grace period, not at once.
  EXPECT_EQ(Find("sigint", "slow").size(), 1u);
  EXPECT_EQ(Find("sigkill", "slow").size(), 1u);
  EXPECT_EQ(Output().find("second stop request"), std::string::npos) << Output();
}

}  // namespace
