// Log replay on the golden logs in tests/data (real lockstep and realtime runs of the SAG graph):
// unchanged code matches, a 1 % gain change is found and named, --update rewrites, bad input
// gets a specific error.
#include "replay.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "log_io.hpp"
#include "run_settings.hpp"
#include "types_dir.hpp"

namespace quadsag::replay {
namespace {

namespace fs = std::filesystem;

const std::string kData = QUADSAG_SOURCE_DIR "/tests/data/";
const std::string kConfigs = QUADSAG_SOURCE_DIR "/configs/controllers/";

std::string Golden(const std::string& node) {
  return kData + "bottle_ground_" + node + ".lcmlog";
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class ReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/quadsag-replay-test-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    std::string from;
    types_ = logtools::LoadTypes("", &from);
  }
  void TearDown() override { fs::remove_all(dir_); }

  ReplayResult Run(const std::string& log, const std::string& node, ReplayOptions options = {}) {
    if (node == "supervisor") options.settings.target_class = "bottle";
    ReplayResult result;
    std::string error;
    EXPECT_TRUE(Replay(log, *FindNode(node), options, types_, false, &result, &error)) << error;
    return result;
  }

  std::string RunError(const std::string& log, const std::string& node,
                       ReplayOptions options = {}) {
    ReplayResult result;
    std::string error;
    EXPECT_FALSE(Replay(log, *FindNode(node), options, types_, false, &result, &error));
    return error;
  }

  // A copy of a controller config with one text replaced (the gain under test).
  std::string ConfigWith(const std::string& file, const std::string& from, const std::string& to) {
    std::string text = ReadText(kConfigs + file);
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from << " not in " << file;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const std::string path = dir_ + "/" + file;
    std::ofstream(path) << text;
    return path;
  }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }

  std::string dir_;
  lcmreflect::TypeRegistry types_;
};

class GoldenTest : public ReplayTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(GoldenTest, UnchangedCodeReplaysBitExactly) {
  const std::string node = GetParam();
  const ReplayResult r = Run(Golden(node), node);
  EXPECT_FALSE(r.report.Diverged()) << FormatReport(r.report, true) << r.report.FirstDivergence();
  EXPECT_GT(r.LogSeconds(), 1.0);
  for (const auto& [channel, c] : r.report.channels) {
    EXPECT_EQ(c.missing, 0) << channel;
    EXPECT_EQ(c.extra, 0) << channel;
    EXPECT_EQ(c.identical, c.compared) << channel;
  }
  const NodeSpec& spec = *FindNode(node);
  EXPECT_GT(r.report.channels.at(spec.tick_output).compared, 100);
}

INSTANTIATE_TEST_SUITE_P(Nodes, GoldenTest,
                         ::testing::Values("trunk_controller", "arm_controller", "supervisor"));

// The golden logs sit beside the graph they were recorded with (tests/data/graph.yaml): the
// supervisor's --target comes from it, with nothing repeated by hand.
TEST_F(ReplayTest, TheSupervisorsTargetComesFromTheRunsGraph) {
  ReplayOptions options;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(FillSettingsFromRun(Golden("supervisor"), "supervisor", &options.settings, &notes,
                                  &error))
      << error;
  EXPECT_EQ(options.settings.target_class, "bottle");
  ReplayResult result;
  ASSERT_TRUE(Replay(Golden("supervisor"), *FindNode("supervisor"), options, types_, false,
                     &result, &error))
      << error;
  EXPECT_FALSE(result.report.Diverged()) << result.report.FirstDivergence();
}

// A run stopped right after a state: the log ends before the node's answer to it. The replay
// compares up to the last answered state and says so; it is no divergence.
TEST_F(ReplayTest, ALogEndingBeforeTheAnswerToItsLastStateStillMatches) {
  std::vector<LogMessage> messages;
  std::string error;
  ASSERT_TRUE(ForEachLogEvent(
      Golden("arm_controller"),
      [&](int64_t t, int64_t, const std::string& channel, const uint8_t* data, int32_t size) {
        messages.push_back({t, 0, channel, {data, data + size}});
        return true;
      },
      &error))
      << error;
  // Drop everything after the last ROBOT_STATE: its ARM_COMMAND (and BASE_COMMAND) never made
  // it into the log.
  std::size_t last_state = 0;
  for (std::size_t i = 0; i < messages.size(); ++i)
    if (messages[i].channel == "ROBOT_STATE") last_state = i;
  messages.resize(last_state + 1);
  const std::string cut = dir_ + "/stopped.lcmlog";
  ASSERT_TRUE(WriteLog(cut, messages, &error)) << error;
  const ReplayResult r = Run(cut, "arm_controller");
  EXPECT_FALSE(r.report.Diverged()) << r.report.FirstDivergence();
  bool noted = false;
  for (const std::string& n : r.notes) noted |= n.find("the log ends before the ARM_COMMAND") == 0;
  EXPECT_TRUE(noted);
  EXPECT_EQ(r.report.channels.at("ARM_COMMAND").extra, 0);
}

TEST_F(ReplayTest, RunOptionsFillWhatTheReplayWasNotGiven) {
  fs::create_directories(dir_ + "/run");
  Write("run/graph.yaml",
        "name: g\nprocesses:\n"
        "  - name: sim\n    command: [quadsag_simulator, --lockstep]\n"
        "  - name: supervisor\n    command: [quadsag_supervisor, --target, ball, --tree, "
        "configs/trees/sag.xml, --lcm-url, \"udpm://239.255.76.67:7667?ttl=0\", "
        "--grasp-class, box]\n"
        "  - name: arm_controller\n    command: [quadsag_arm_controller, --config]\n");
  const std::string log = dir_ + "/run/bus.lcmlog";
  NodeSettings s;
  s.grasp_class = "bottle";  // given to the replay: wins over the run's
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(FillSettingsFromRun(log, "supervisor", &s, &notes, &error)) << error;
  EXPECT_EQ(s.target_class, "ball");
  EXPECT_EQ(s.tree_path, QUADSAG_SOURCE_DIR "/configs/trees/sag.xml");  // found in the source
  EXPECT_EQ(s.grasp_class, "bottle");
  ASSERT_EQ(notes.size(), 4u);
  EXPECT_NE(notes[2].find("--lcm-url udpm://239.255.76.67:7667?ttl=0 left out"),
            std::string::npos)
      << notes[2];
  EXPECT_NE(notes[3].find("not taken (given to the replay: bottle)"), std::string::npos)
      << notes[3];

  NodeSettings arm;
  EXPECT_FALSE(FillSettingsFromRun(log, "arm_controller", &arm, &notes, &error));
  EXPECT_NE(error.find("process arm_controller: --config has no value"), std::string::npos)
      << error;

  NodeSettings trunk;  // no such process in the graph, and no graph at all: nothing changes
  EXPECT_TRUE(FillSettingsFromRun(log, "trunk_controller", &trunk, &notes, &error));
  EXPECT_TRUE(FillSettingsFromRun(dir_ + "/bus.lcmlog", "supervisor", &trunk, &notes, &error));
  EXPECT_TRUE(trunk.config_path.empty() && trunk.target_class.empty());

  Write("run/graph.yaml", "name: g\nprocesses: [");
  EXPECT_FALSE(FillSettingsFromRun(log, "supervisor", &trunk, &notes, &error));
  EXPECT_NE(error.find("graph.yaml"), std::string::npos) << error;
}

// In realtime mode the logger and the controller receive the datagrams separately, so a
// BASE_COMMAND can sit on the other side of a ROBOT_STATE in the log than it did for the process:
// the replay then differs. For this recording in the last digits (up to 1.5e-9 N m); another
// recording differed by 0.8 N m, so record_golden.sh keeps this one unless asked (--realtime).
TEST_F(ReplayTest, RealtimeLogReplays) {
  ReplayOptions options;
  options.tolerances.fields["LEG_COMMAND.tau_ff[*]"] = 1e-6;
  const ReplayResult r =
      Run(kData + "bottle_ground_realtime_trunk_controller.lcmlog", "trunk_controller", options);
  EXPECT_FALSE(r.report.Diverged()) << FormatReport(r.report, true) << r.report.FirstDivergence();
  EXPECT_GT(r.report.channels.at("LEG_COMMAND").compared, 100);
}

TEST_F(ReplayTest, OnePercentTrunkGainChangeIsFoundWithFieldAndTime) {
  ReplayOptions options;
  options.settings.config_path =
      ConfigWith("trunk_controller.yaml", "kp_orientation: [600, 900, 400]",
                 "kp_orientation: [600, 909, 400]");
  const ReplayResult r = Run(Golden("trunk_controller"), "trunk_controller", options);
  ASSERT_TRUE(r.report.Diverged());
  const std::string first = r.report.FirstDivergence();
  EXPECT_NE(first.find("LEG_COMMAND.tau_ff["), std::string::npos) << first;
  EXPECT_NE(first.find(" at t = "), std::string::npos) << first;
  const ChannelReport& legs = r.report.channels.at("LEG_COMMAND");
  EXPECT_EQ(legs.missing, 0);
  EXPECT_GT(legs.fields.at("tau_ff[0]").max_error, 1e-6);
  EXPECT_EQ(legs.fields.at("utime").max_error, 0);  // matched by utime
}

TEST_F(ReplayTest, OnePercentArmGainChangeIsFoundWithFieldAndTime) {
  ReplayOptions options;
  options.settings.config_path =
      ConfigWith("arm_controller.yaml", "wrist_kp: 800", "wrist_kp: 808");
  const ReplayResult r = Run(Golden("arm_controller"), "arm_controller", options);
  ASSERT_TRUE(r.report.Diverged());
  const std::string first = r.report.FirstDivergence();
  EXPECT_NE(first.find("ARM_COMMAND."), std::string::npos) << first;
  EXPECT_NE(first.find(" at t = "), std::string::npos) << first;
}

TEST_F(ReplayTest, ToleranceHidesSmallErrorsAndLongestPatternWins) {
  ReplayOptions options;
  options.settings.config_path =
      ConfigWith("trunk_controller.yaml", "kp_orientation: [600, 900, 400]",
                 "kp_orientation: [600, 909, 400]");
  options.tolerances.fields["LEG_COMMAND.*"] = 1e9;
  EXPECT_FALSE(Run(Golden("trunk_controller"), "trunk_controller", options).report.Diverged());
  options.tolerances.fields["LEG_COMMAND.tau_ff[*]"] = 1e-12;
  EXPECT_TRUE(Run(Golden("trunk_controller"), "trunk_controller", options).report.Diverged());
}

TEST_F(ReplayTest, WindowLimitsTheComparison) {
  ReplayOptions options;
  options.from_s = 0.5;
  options.to_s = 1.0;
  const ReplayResult r = Run(Golden("trunk_controller"), "trunk_controller", options);
  EXPECT_FALSE(r.report.Diverged());
  EXPECT_LE(r.last_state_utime, 1'000'000);
  // 0.5-1.0 s at 250 Hz, both ends included.
  EXPECT_EQ(r.report.channels.at("LEG_COMMAND").compared, 126);
}

TEST_F(ReplayTest, UpdateRewritesTheExpectedOutputs) {
  const std::string log = dir_ + "/trunk.lcmlog";
  fs::copy_file(Golden("trunk_controller"), log);
  ReplayOptions changed;
  changed.settings.config_path =
      ConfigWith("trunk_controller.yaml", "kp_orientation: [600, 900, 400]",
                 "kp_orientation: [600, 909, 400]");
  ReplayResult r = Run(log, "trunk_controller", changed);
  ASSERT_TRUE(r.report.Diverged());
  std::string error;
  ASSERT_TRUE(UpdateLog(log, *FindNode("trunk_controller"), r, &error)) << error;
  EXPECT_FALSE(Run(log, "trunk_controller", changed).report.Diverged());
  EXPECT_TRUE(Run(log, "trunk_controller").report.Diverged());
}

TEST_F(ReplayTest, BadLogsGetSpecificErrors) {
  EXPECT_NE(RunError(dir_ + "/none.lcmlog", "trunk_controller").find("no such file"),
            std::string::npos);
  EXPECT_NE(RunError(Write("text.lcmlog", "this is not an LCM log\n"), "trunk_controller")
                .find("not an LCM log"),
            std::string::npos);
  // Cut off in the middle of an event.
  const std::string cut = dir_ + "/cut.lcmlog";
  fs::copy_file(Golden("trunk_controller"), cut);
  fs::resize_file(cut, fs::file_size(cut) - 100);
  EXPECT_NE(RunError(cut, "trunk_controller").find("cut off or corrupt"), std::string::npos);
  // No ROBOT_STATE, no outputs.
  std::vector<LogMessage> messages;
  std::string error;
  ASSERT_TRUE(ForEachLogEvent(
      Golden("trunk_controller"),
      [&](int64_t t, int64_t, const std::string& channel, const uint8_t* data, int32_t size) {
        if (channel != "ROBOT_STATE") messages.push_back({t, 0, channel, {data, data + size}});
        return true;
      },
      &error));
  const std::string no_state = dir_ + "/no_state.lcmlog";
  ASSERT_TRUE(WriteLog(no_state, messages, &error)) << error;
  EXPECT_NE(RunError(no_state, "trunk_controller").find("no ROBOT_STATE in the log"),
            std::string::npos);
  EXPECT_NE(RunError(Golden("trunk_controller"), "arm_controller").find("no ARM_COMMAND"),
            std::string::npos);
}

TEST_F(ReplayTest, BadToleranceFilesGetSpecificErrors) {
  std::string error;
  Tolerances t;
  EXPECT_FALSE(LoadTolerances(Write("a.yaml", "default: -1\n"), &t, &error));
  EXPECT_NE(error.find("finite number >= 0"), std::string::npos) << error;
  t = {};
  EXPECT_FALSE(LoadTolerances(Write("b.yaml", "default: .nan\n"), &t, &error));
  EXPECT_NE(error.find("default: expected a number, got '.nan'"), std::string::npos) << error;
  t = {};
  EXPECT_FALSE(LoadTolerances(Write("c.yaml", "fields: {tau_ff: 1}\n"), &t, &error));
  EXPECT_NE(error.find("is not CHANNEL.field"), std::string::npos) << error;
  t = {};
  EXPECT_FALSE(LoadTolerances(Write("f.yaml", "fields: {\"ARM_COMMAND.kp\": .inf}\n"), &t, &error));
  EXPECT_NE(error.find("fields.ARM_COMMAND.kp: expected a number, got '.inf'"), std::string::npos)
      << error;
  t = {};
  EXPECT_FALSE(LoadTolerances(Write("d.yaml", "defualt: 1\n"), &t, &error));
  EXPECT_NE(error.find("defualt"), std::string::npos) << error;
  EXPECT_FALSE(LoadTolerances(Write("e.yaml", "default: [1\n"), &t, &error));
  EXPECT_FALSE(error.empty());
  EXPECT_FALSE(LoadTolerances(dir_ + "/missing.yaml", &t, &error));
  EXPECT_FALSE(error.empty());
  t = {};
  ASSERT_TRUE(LoadTolerances(Write("ok.yaml", "default: 0\nfields: {\"ARM_COMMAND.*\": 1e-6}\n"),
                             &t, &error))
      << error;
  EXPECT_EQ(t.For("ARM_COMMAND", "kp[1]"), 1e-6);
  EXPECT_EQ(t.For("BASE_COMMAND", "v_B[0]"), 0.0);
}

TEST(GlobMatchTest, StarOnly) {
  EXPECT_TRUE(GlobMatch("A.tau_ff[*]", "A.tau_ff[11]"));
  EXPECT_TRUE(GlobMatch("*", ""));
  EXPECT_TRUE(GlobMatch("A.*.x", "A.b.c.x"));
  EXPECT_FALSE(GlobMatch("A.tau_ff[*]", "A.tau_ff"));
  EXPECT_FALSE(GlobMatch("A.kp", "A.kp[0]"));
}

}  // namespace
}  // namespace quadsag::replay
