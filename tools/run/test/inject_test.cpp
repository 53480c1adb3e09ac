#include "inject.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>

#include "quadsag/bus/validate.hpp"
#include "quadsag/estop_t.hpp"
#include "quadsag/robot_state_t.hpp"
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
  ASSERT_TRUE(ParseInjection("garbage:DETECTIONS@100", kProcs, &i, &error)) << error;
  EXPECT_EQ(i.kind, Injection::Kind::kGarbage);
  EXPECT_EQ(i.channel, "DETECTIONS");
  EXPECT_DOUBLE_EQ(i.rate_hz, 100.0);
  ASSERT_TRUE(ParseInjection("forge:BASE_COMMAND@50", kProcs, &i, &error)) << error;
  EXPECT_EQ(i.kind, Injection::Kind::kForge);
  ASSERT_TRUE(ParseInjection("clock:ROBOT_STATE@4", kProcs, &i, &error)) << error;
  EXPECT_EQ(i.kind, Injection::Kind::kClock);
  EXPECT_DOUBLE_EQ(i.t, 4.0);
  EXPECT_DOUBLE_EQ(i.offset_s, 1000.0);
  ASSERT_TRUE(ParseInjection("clock:CAMERA@4,-30", kProcs, &i, &error)) << error;
  EXPECT_DOUBLE_EQ(i.offset_s, -30.0);
  ASSERT_TRUE(ParseInjection("estop:3+2", kProcs, &i, &error)) << error;
  EXPECT_EQ(i.kind, Injection::Kind::kEstop);
  EXPECT_DOUBLE_EQ(i.t, 3.0);
  EXPECT_DOUBLE_EQ(i.duration, 2.0);
  ASSERT_TRUE(ParseInjection("estop:5", kProcs, &i, &error)) << error;
  EXPECT_DOUBLE_EQ(i.duration, 0.0);  // never reset
}

// ENGAGE (three datagrams) at its sim time; RESET D s of sim time later, repeated every 0.2 s of
// wall time five times in all (the driver answers each; the runner cannot hear it).
TEST(Inject, EngagesTheEstopAtItsTimeAndResetsItLater) {
  Injection i;
  std::string error;
  ASSERT_TRUE(ParseInjection("estop:1+0.5", kProcs, &i, &error)) << error;
  std::vector<estop_t> sent;
  Injector injector({i}, [&](const std::string& ch, const std::vector<uint8_t>& b) {
    ASSERT_EQ(ch, "ESTOP");
    estop_t m;
    ASSERT_GT(m.decode(b.data(), 0, static_cast<int>(b.size())), 0);
    sent.push_back(m);
  });
  for (int k = 0; k <= 300; ++k) injector.Poll(0.01 * k, {}, 100.0 + 0.01 * k);
  ASSERT_EQ(sent.size(), 8u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(sent[k].command, int8_t{estop_t::ENGAGE});
  for (int k = 3; k < 8; ++k) EXPECT_EQ(sent[k].command, int8_t{estop_t::RESET});
  EXPECT_EQ(sent[0].source, "sag run --inject");
  EXPECT_EQ(sent[0].reason, "estop:1+0.5");
  EXPECT_TRUE(bus::Validate(sent[3], nullptr));
  EXPECT_EQ(injector.results()[0].detail, "ENGAGE, RESET 0.500 s later");
}

// On a keyed bus the runner signs the operator's E-stop, never the garbage or forgeries sent on
// the same channel: they take the two different paths.
TEST(Inject, OnlyTheOperatorsEstopTakesTheOperatorPath) {
  Injection stop, garbage, forge;
  std::string error;
  ASSERT_TRUE(ParseInjection("estop:1+0.5", kProcs, &stop, &error)) << error;
  ASSERT_TRUE(ParseInjection("garbage:ESTOP@100", kProcs, &garbage, &error)) << error;
  ASSERT_TRUE(ParseInjection("forge:ESTOP@100", kProcs, &forge, &error)) << error;
  int attacker = 0, operator_sent = 0;
  Injector injector({stop, garbage, forge},
                    [&](const std::string&, const std::vector<uint8_t>&) { ++attacker; });
  injector.SetOperatorPublish([&](const std::string& ch, const std::vector<uint8_t>&) {
    EXPECT_EQ(ch, "ESTOP");
    ++operator_sent;
  });
  for (int k = 0; k <= 300; ++k) injector.Poll(0.01 * k, {}, 100.0 + 0.01 * k);
  EXPECT_EQ(operator_sent, 8);
  EXPECT_GT(attacker, 400);
}

// Every channel has a type: its valid message decodes with the stamp asked for, and its
// malformed versions are many and none of them is the valid message.
TEST(Inject, EveryChannelHasAValidAndMalformedDatagrams) {
  for (const std::string& channel : InjectableChannels()) {
    const auto valid = ValidDatagram(channel, 1234567);
    ASSERT_GE(valid.size(), 16u) << channel;
    const auto bad = MalformedDatagrams(channel);
    EXPECT_GT(bad.size(), 50u) << channel;
    for (const auto& b : bad) EXPECT_NE(b, valid) << channel;
  }
  robot_state_t s;
  const auto bytes = ValidDatagram("ROBOT_STATE", 42'000'000);
  ASSERT_EQ(s.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  EXPECT_EQ(s.utime, 42'000'000);
  EXPECT_TRUE(ValidDatagram("NO_SUCH_CHANNEL", 0).empty());
}

TEST(Inject, DescribesWhatTheReceiversDropped) {
  Injection garbage, kill;
  std::string error;
  ASSERT_TRUE(ParseInjection("garbage:DETECTIONS@100", kProcs, &garbage, &error)) << error;
  ASSERT_TRUE(ParseInjection("kill:sim@3", kProcs, &kill, &error)) << error;
  ProcessCounters counters;
  counters["supervisor"] = {
      {"DETECTIONS.decode_errors", 120}, {"DETECTIONS.rejected", 31}, {"ROBOT_STATE.rejected", 0}};
  counters["trunk_controller"] = {{"ROBOT_STATE.rejected", 2}};
  counters["grasp_generator"] = {{"DETECTIONS.rejected", 4}};
  EXPECT_EQ(DescribeDrops({garbage, kill}, counters),
            "DETECTIONS: grasp_generator 0 decode errors + 4 rejected, supervisor 120 decode "
            "errors + 31 rejected");
  EXPECT_EQ(DescribeDrops({kill}, counters), "");
  // A keyed bus: the forgeries are dropped before decoding, and said so.
  counters["supervisor"]["DETECTIONS.unauthenticated"] = 500;
  EXPECT_EQ(DescribeDrops({garbage}, counters),
            "DETECTIONS: grasp_generator 0 decode errors + 4 rejected, supervisor 120 decode "
            "errors + 31 rejected + 500 unauthenticated + 0 replayed");
  const std::string line = AddFaultFields("{\"a\":1}", {}, {}, {}, "X: y");
  EXPECT_NE(line.find(",\"drops\":\"X: y\"}"), std::string::npos) << line;
}

TEST(Inject, SendsGarbageAtItsRateAndOneClockJumpAtItsTime) {
  Injection garbage, clock;
  std::string error;
  ASSERT_TRUE(ParseInjection("garbage:HEARTBEAT@100", kProcs, &garbage, &error)) << error;
  ASSERT_TRUE(ParseInjection("clock:ROBOT_STATE@2,500", kProcs, &clock, &error)) << error;
  std::map<std::string, std::vector<std::vector<uint8_t>>> sent;
  Injector injector({garbage, clock}, [&](const std::string& ch, const std::vector<uint8_t>& b) {
    sent[ch].push_back(b);
  });
  // 1.5 s of wall time in 10 ms polls, the sim at half speed.
  for (int i = 0; i <= 150; ++i) injector.Poll(0.005 * i, {}, 100.0 + 0.01 * i);
  EXPECT_NEAR(static_cast<double>(sent["HEARTBEAT"].size()), 151.0, 1.0);
  EXPECT_TRUE(sent["ROBOT_STATE"].empty()) << "sim time 0.75 s < 2 s";
  for (int i = 0; i < 10; ++i) injector.Poll(2.0 + 0.01 * i, {}, 102.0 + 0.01 * i);
  ASSERT_EQ(sent["ROBOT_STATE"].size(), 1u) << "once";
  robot_state_t s;
  const auto& b = sent["ROBOT_STATE"][0];
  ASSERT_GT(s.decode(b.data(), 0, static_cast<int>(b.size())), 0);
  EXPECT_EQ(s.utime, 502'000'000);
  EXPECT_TRUE(injector.results()[0].fired);
  EXPECT_NE(injector.results()[0].detail.find("malformed datagrams"), std::string::npos);
  EXPECT_EQ(injector.results()[1].detail, "one ROBOT_STATE stamped +500.000 s from the sim time");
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
  EXPECT_EQ(error,
            "--inject 'crash:sim@1': unknown kind 'crash' (kill, stop, loss, garbage, forge, "
            "clock or estop)");
  EXPECT_FALSE(ParseInjection("garbage:NOPE@100", kProcs, &i, &error));
  EXPECT_NE(error.find("no channel 'NOPE' (one of ROBOT_STATE, LEG_COMMAND"), std::string::npos)
      << error;
  EXPECT_FALSE(ParseInjection("garbage:CAMERA@0", kProcs, &i, &error));
  EXPECT_EQ(error,
            "--inject 'garbage:CAMERA@0': the rate must be in (0, 10000] datagrams per s, got "
            "'0'");
  EXPECT_FALSE(ParseInjection("clock:ROBOT_STATE@3,0", kProcs, &i, &error));
  EXPECT_EQ(error,
            "--inject 'clock:ROBOT_STATE@3,0': the clock offset must be a nonzero number of s "
            "(at most 1e9), got '0'");
  EXPECT_FALSE(ParseInjection("forge:ROBOT_STATE", kProcs, &i, &error));
  EXPECT_EQ(error,
            "--inject 'forge:ROBOT_STATE': expected forge:CHANNEL@HZ (HZ datagrams per s of "
            "wall time)");
  EXPECT_FALSE(ParseInjection("estop:soon", kProcs, &i, &error));
  EXPECT_EQ(error, "--inject 'estop:soon': expected estop:T[+D] (T, D in s of sim time), got 'soon'");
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
