#include "inject.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "run_support.hpp"

namespace quadsag::run {
namespace {

const std::vector<std::string> kProcs = {"sim", "trunk_controller", "supervisor"};

TEST(Inject, ParsesEveryKind) {
  Injection i;
  std::string error;
  ASSERT_TRUE(ParseInjection("kill:trunk_controller@12.5", kProcs, &i, &error)) << error;
  EXPECT_EQ(i.kind, Injection::Kind::kKill);
  EXPECT_EQ(i.process, "trunk_controller");
  EXPECT_DOUBLE_EQ(i.t, 12.5);
  ASSERT_TRUE(ParseInjection("stop:supervisor@3+2", kProcs, &i, &error)) << error;
  EXPECT_EQ(i.kind, Injection::Kind::kStop);
  EXPECT_DOUBLE_EQ(i.t, 3.0);
  EXPECT_DOUBLE_EQ(i.duration, 2.0);
  ASSERT_TRUE(ParseInjection("loss:10", kProcs, &i, &error)) << error;
  EXPECT_EQ(i.kind, Injection::Kind::kLoss);
  EXPECT_DOUBLE_EQ(i.percent, 10.0);
}

TEST(Inject, RejectsBadSpecsWithAReason) {
  Injection i;
  std::string error;
  EXPECT_FALSE(ParseInjection("kill:detector@3", kProcs, &i, &error));
  EXPECT_EQ(error,
            "--inject 'kill:detector@3': no process 'detector' in the graph (sim, "
            "trunk_controller, supervisor)");
  EXPECT_FALSE(ParseInjection("kill:sim", kProcs, &i, &error));
  EXPECT_EQ(error, "--inject 'kill:sim': expected kill:PROC@T (T in s of sim time)");
  EXPECT_FALSE(ParseInjection("stop:sim@3", kProcs, &i, &error));
  EXPECT_EQ(error, "--inject 'stop:sim@3': expected stop:PROC@T+D (D: how long, s of wall)");
  EXPECT_FALSE(ParseInjection("stop:sim@3+0", kProcs, &i, &error));
  EXPECT_EQ(error, "--inject 'stop:sim@3+0': the stop's duration must be in (0, 600] s, got '0'");
  EXPECT_FALSE(ParseInjection("loss:150", kProcs, &i, &error));
  EXPECT_EQ(error, "--inject 'loss:150': the loss must be a percentage in (0, 100], got '150'");
  EXPECT_FALSE(ParseInjection("kill:sim@-1", kProcs, &i, &error));
  EXPECT_EQ(error,
            "--inject 'kill:sim@-1': the time must be a number of s of sim time >= 0, "
            "got '-1'");
  EXPECT_FALSE(ParseInjection("crash:sim@1", kProcs, &i, &error));
  EXPECT_EQ(error, "--inject 'crash:sim@1': unknown kind 'crash' (kill, stop or loss)");
  EXPECT_FALSE(ParseInjection("nonsense", kProcs, &i, &error));
}

// A real child in its own process group, like the launcher's children.
pid_t SpawnSleeper() {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    execlp("sleep", "sleep", "60", static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

TEST(Inject, KillsAtItsSimTimeAndNotBefore) {
  const pid_t pid = SpawnSleeper();
  ASSERT_GT(pid, 0);
  Injection i;
  std::string error;
  ASSERT_TRUE(ParseInjection("kill:supervisor@2", kProcs, &i, &error)) << error;
  Injector injector({i});
  const std::map<std::string, pid_t> pids = {{"supervisor", pid}};
  EXPECT_TRUE(injector.Poll(1.999, pids, 0.0).empty());
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, WNOHANG), 0);  // still running
  EXPECT_EQ(injector.Poll(2.004, pids, 0.1).size(), 1u);
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  ASSERT_EQ(injector.results().size(), 1u);
  EXPECT_TRUE(injector.results()[0].fired);
  EXPECT_DOUBLE_EQ(injector.results()[0].sim_time, 2.004);
  EXPECT_EQ(injector.results()[0].pid, pid);
  EXPECT_TRUE(injector.Poll(3.0, pids, 0.2).empty());  // once
}

TEST(Inject, StopsAndResumesAfterItsWallDuration) {
  const pid_t pid = SpawnSleeper();
  ASSERT_GT(pid, 0);
  Injection i;
  std::string error;
  ASSERT_TRUE(ParseInjection("stop:trunk_controller@1+2", kProcs, &i, &error)) << error;
  Injector injector({i});
  const std::map<std::string, pid_t> pids = {{"trunk_controller", pid}};
  EXPECT_EQ(injector.Poll(1.0, pids, 10.0).size(), 1u);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, WUNTRACED), pid);
  EXPECT_TRUE(WIFSTOPPED(status));
  EXPECT_TRUE(injector.Poll(1.5, pids, 11.9).empty());  // still within its 2 s
  EXPECT_EQ(injector.Poll(2.0, pids, 12.0).size(), 1u);
  ASSERT_EQ(waitpid(pid, &status, WCONTINUED), pid);
  EXPECT_TRUE(WIFCONTINUED(status));
  EXPECT_EQ(injector.results()[0].detail, "SIGSTOP; SIGCONT after 2.00 s");
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
}

TEST(Inject, WaitsForAProcessThatIsNotRunning) {
  Injection i;
  std::string error;
  ASSERT_TRUE(ParseInjection("kill:supervisor@0", kProcs, &i, &error)) << error;
  Injector injector({i});
  EXPECT_TRUE(injector.Poll(5.0, {{"supervisor", -1}}, 0.0).empty());  // exited, restarting
  EXPECT_FALSE(injector.results()[0].fired);
}

TEST(Inject, FaultFieldsKeepTheLineAFlatObject) {
  RunRecord rec;
  rec.scenario = "s";
  rec.result = "grasped";
  InjectionResult r{"kill:trunk_controller@5", true, 5.004, 123, "SIGKILL"};
  const std::string line =
      AddFaultFields(ToJson(rec), {r}, {{"trunk_controller", 1}, {"detector", 2}}, {});
  std::map<std::string, std::optional<std::string>> keys;
  ASSERT_TRUE(ParseFlatJson(line, &keys)) << line;
  EXPECT_EQ(keys["injected"], "kill:trunk_controller@5 (SIGKILL at 5.004 s)");
  EXPECT_EQ(keys["restarts"], "detector=2,trunk_controller=1");
  EXPECT_EQ(keys["restart_count"], "3");
  EXPECT_EQ(keys["stalls"], "");
  RunRecord back;
  EXPECT_TRUE(FromJson(line, &back));  // the batch still reads it
  EXPECT_EQ(back.result, "grasped");
}

}  // namespace
}  // namespace quadsag::run
