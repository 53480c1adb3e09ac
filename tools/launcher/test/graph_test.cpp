#include "quadsag/launcher/graph.hpp"

#include <gtest/gtest.h>

#include <string>

#include "quadsag/bus/bus.hpp"
#include "quadsag/launcher/launcher.hpp"

namespace quadsag::launcher {
namespace {

constexpr const char* kGood = R"(name: demo
lcm_url: "udpm://239.255.76.67:7667?ttl=0"
processes:
  - name: supervisor
    command: [quadsag_heartbeat_node, --name, supervisor]
    depends_on: [detector, sim]
    ready: heartbeat
  - name: sim
    command: [quadsag_heartbeat_node, --name, sim, --rate, 10]
    env: {QUADSAG_X: 1}
    host: robot-pc
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 4, max_restarts: 3}
  - name: detector
    command: [quadsag_heartbeat_node, --name, detector]
    depends_on: [sim]
    required: false
    ready_timeout_s: 2
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string Error(const std::string& text) {
  Graph g;
  std::string error;
  EXPECT_FALSE(LoadGraphString(text, "g.yaml", &g, &error));
  return error;
}

TEST(GraphTest, LoadsEveryField) {
  Graph g;
  std::string error;
  ASSERT_TRUE(LoadGraphString(kGood, "g.yaml", &g, &error)) << error;
  EXPECT_EQ(g.name, "demo");
  EXPECT_EQ(g.lcm_url, "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(g.shutdown_grace_s, 5.0);
  ASSERT_EQ(g.processes.size(), 3u);
  const ProcessSpec& sup = g.processes[0];
  EXPECT_EQ(sup.ready, "heartbeat");
  EXPECT_EQ(sup.depends_on, (std::vector<std::string>{"detector", "sim"}));
  EXPECT_EQ(sup.restart.policy, "never");  // default
  EXPECT_TRUE(sup.required);
  const ProcessSpec& sim = g.processes[1];
  EXPECT_EQ(sim.command,
            (std::vector<std::string>{"quadsag_heartbeat_node", "--name", "sim", "--rate", "10"}));
  EXPECT_EQ(sim.env.at("QUADSAG_X"), "1");
  EXPECT_EQ(sim.host, "robot-pc");
  EXPECT_EQ(sim.ready, "started");
  EXPECT_EQ(sim.restart.policy, "on-failure");
  EXPECT_EQ(sim.restart.backoff_s, 0.5);
  EXPECT_EQ(sim.restart.max_backoff_s, 4.0);
  EXPECT_EQ(sim.restart.max_restarts, 3);
  EXPECT_FALSE(g.processes[2].required);
  EXPECT_EQ(g.processes[2].ready_timeout_s, 2.0);
}

TEST(GraphTest, StartOrderPutsDependenciesFirst) {
  Graph g;
  std::string error;
  ASSERT_TRUE(LoadGraphString(kGood, "g.yaml", &g, &error)) << error;
  EXPECT_EQ(StartOrder(g), (std::vector<int>{1, 2, 0}));  // sim, detector, supervisor
}

TEST(GraphTest, StartOrderKeepsFileOrderAmongIndependentProcesses) {
  Graph g;
  std::string error;
  ASSERT_TRUE(LoadGraphString(R"(name: g
processes:
  - {name: c, command: [x], depends_on: [a]}
  - {name: b, command: [x]}
  - {name: a, command: [x]}
)",
                              "g.yaml", &g, &error))
      << error;
  EXPECT_EQ(StartOrder(g), (std::vector<int>{1, 2, 0}));  // b, a, c
}

TEST(GraphTest, HostFilterDecidesWhatIsLocal) {
  ProcessSpec p;
  p.host = "jetson";
  EXPECT_TRUE(Graph::IsLocal(p, ""));
  EXPECT_TRUE(Graph::IsLocal(p, "jetson"));
  EXPECT_FALSE(Graph::IsLocal(p, "robot-pc"));
  p.host = "";
  EXPECT_FALSE(Graph::IsLocal(p, "robot-pc"));
}

TEST(GraphValidationTest, UnknownDependency) {
  EXPECT_EQ(Error(Replace(kGood, "depends_on: [sim]", "depends_on: [simulator]")),
            "g.yaml: processes[2].depends_on[0]: 'detector' depends on unknown process "
            "'simulator' (known: supervisor, sim, detector)");
}

TEST(GraphValidationTest, DuplicateName) {
  EXPECT_EQ(Error(Replace(kGood, "- name: detector", "- name: sim")),
            "g.yaml: processes[2].name: duplicate process name 'sim' (first used by "
            "processes[1])");
}

TEST(GraphValidationTest, DependencyListedTwice) {
  EXPECT_EQ(Error(Replace(kGood, "[detector, sim]", "[sim, sim]")),
            "g.yaml: processes[0].depends_on[1]: 'supervisor' lists 'sim' twice");
}

TEST(GraphValidationTest, Cycle) {
  const std::string text =
      Replace(kGood, "- name: sim\n", "- name: sim\n    depends_on: [supervisor]\n");
  EXPECT_EQ(Error(text),
            "g.yaml: dependency cycle: supervisor -> detector -> sim -> supervisor (each arrow "
            "reads 'depends on')");
}

TEST(GraphValidationTest, SelfDependency) {
  EXPECT_EQ(Error(Replace(kGood, "depends_on: [sim]", "depends_on: [detector]")),
            "g.yaml: dependency cycle: detector -> detector (each arrow reads 'depends on')");
}

TEST(GraphValidationTest, EmptyGraph) {
  EXPECT_EQ(Error("name: g\nprocesses: []\n"), "g.yaml: processes: the graph has no processes");
}

TEST(GraphValidationTest, FieldErrorsNameKeyAndLine) {
  EXPECT_EQ(Error(Replace(kGood, "policy: on-failure", "policy: sometimes")),
            "g.yaml: processes[1].restart.policy: 'sometimes' is not one of: never, on-failure, "
            "always (line 12)");
  EXPECT_EQ(Error(Replace(kGood, "ready: heartbeat", "ready: soon")),
            "g.yaml: processes[0].ready: 'soon' is not one of: heartbeat, started (line 7)");
  EXPECT_EQ(
      Error(Replace(kGood, "    command: [quadsag_heartbeat_node, --name, supervisor]\n", "")),
      "g.yaml: processes[0].command: missing required key (line 4)");
  EXPECT_EQ(Error(Replace(kGood, "required: false", "requires: false")).substr(0, 52),
            "g.yaml: processes[2].requires: unknown key (known ke");
  EXPECT_EQ(Error(Replace(kGood, "backoff_s: 0.5,", "backoff_s: -1,")),
            "g.yaml: processes[1].restart.backoff_s: -1 is out of range [0, 3600] (line 12)");
  EXPECT_EQ(Error(Replace(kGood, "max_backoff_s: 4", "max_backoff_s: 0.1")),
            "g.yaml: processes[1].restart: max_backoff_s must not be less than backoff_s "
            "(line 12)");
}

TEST(GraphValidationTest, BadNameAndEmptyCommand) {
  EXPECT_EQ(Error(Replace(kGood, "- name: detector", "- name: \"my detector\"")),
            "g.yaml: processes[2]: name 'my detector' must be letters, digits, '_', '-' or '.' "
            "(line 13)");
  EXPECT_EQ(
      Error(Replace(kGood, "command: [quadsag_heartbeat_node, --name, detector]", "command: []")),
      "g.yaml: processes[2]: command of 'detector' must name a program (line 13)");
}

TEST(GraphValidationTest, HeartbeatWatchdog) {
  Graph g;
  std::string error;
  ASSERT_TRUE(LoadGraphString(Replace(kGood, "    ready: heartbeat\n",
                                      "    ready: heartbeat\n    heartbeat_timeout_s: 1.5\n"),
                              "g.yaml", &g, &error))
      << error;
  EXPECT_EQ(g.processes[0].heartbeat_timeout_s, 1.5);
  EXPECT_EQ(g.processes[1].heartbeat_timeout_s, 0.0);  // default: off
  EXPECT_EQ(Error(Replace(kGood, "    ready_timeout_s: 2\n",
                          "    ready_timeout_s: 2\n    heartbeat_timeout_s: 1.5\n")),
            "g.yaml: processes[2]: heartbeat_timeout_s of 'detector' needs 'ready: heartbeat' "
            "(the watchdog reads the heartbeats readiness waits for) (line 13)");
  EXPECT_EQ(Error(Replace(kGood, "    ready: heartbeat\n",
                          "    ready: heartbeat\n    heartbeat_timeout_s: 0.2\n")),
            "g.yaml: processes[0]: heartbeat_timeout_s of 'supervisor' must be 0 (off) or at least "
            "0.5 s (heartbeats come at 2 Hz) (line 4)");
}

TEST(GraphValidationTest, MissingFile) {
  Graph g;
  std::string error;
  EXPECT_FALSE(LoadGraph("/nonexistent/graph.yaml", &g, &error));
  EXPECT_EQ(error, "/nonexistent/graph.yaml: cannot open file");
}

TEST(GraphTest, RepositoryGraphsLoad) {
  for (const char* name : {"demo.yaml"}) {
    Graph g;
    std::string error;
    EXPECT_TRUE(LoadGraph(std::string(QUADSAG_SOURCE_DIR) + "/configs/graphs/" + name, &g, &error))
        << error;
  }
}

TEST(LcmUrlTest, FlagThenEnvironmentThenGraphThenDefault) {
  EXPECT_EQ(ResolveLcmUrl("memq://", "udpm://1.2.3.4:1", "file://x"), "memq://");
  EXPECT_EQ(ResolveLcmUrl("", "udpm://1.2.3.4:1", "file://x"), "udpm://1.2.3.4:1");
  EXPECT_EQ(ResolveLcmUrl("", "", "file://x"), "file://x");
  EXPECT_EQ(ResolveLcmUrl("", nullptr, ""), bus::kDefaultLcmUrl);
}

TEST(LcmUrlTest, TtlZeroIsForced) {
  EXPECT_EQ(WithTtlZero("udpm://239.255.76.67:7667?ttl=1"), "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(WithTtlZero("udpm://239.255.76.67:7667?recv_buf_size=1000&ttl=3"),
            "udpm://239.255.76.67:7667?recv_buf_size=1000&ttl=0");
  EXPECT_EQ(WithTtlZero("udpm://239.255.76.67:7667?recv_buf_size=1000"),
            "udpm://239.255.76.67:7667?recv_buf_size=1000&ttl=0");
  EXPECT_EQ(WithTtlZero("udpm://239.255.76.67:7667"), "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(WithTtlZero("memq://"), "memq://");
}

}  // namespace
}  // namespace quadsag::launcher
