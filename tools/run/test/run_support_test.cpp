// The per-run graph, the result line and the batch summary.
#include "run_support.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace quadsag::run {
namespace {

std::string Args(const YAML::Node& cmd) {
  std::string s;
  for (const auto& a : cmd) s += (s.empty() ? "" : " ") + a.as<std::string>();
  return s;
}

TEST(DeriveGraph, TheSimGraphGetsTheRunsScenarioSeedModeAndTarget) {
  GraphOverrides o;
  o.scenario_path = "/tmp/r/scenario.yaml";
  o.seed = 7;
  o.realtime = true;
  o.target_class = "ball";
  o.tree_path = "/x/align.xml";
  std::string text, error;
  ASSERT_TRUE(DeriveGraph(QUADSAG_SOURCE_DIR "/configs/graphs/sim.yaml", o, &text, &error))
      << error;
  const YAML::Node g = YAML::Load(text);
  std::map<std::string, std::string> cmd;
  for (const auto& p : g["processes"]) cmd[p["name"].as<std::string>()] = Args(p["command"]);
  EXPECT_EQ(cmd["sim"], "quadsag_simulator --scenario /tmp/r/scenario.yaml --seed 7 --realtime");
  EXPECT_EQ(cmd["supervisor"], "quadsag_supervisor --target ball --tree /x/align.xml");
  EXPECT_EQ(cmd["detector"], "quadsag_detector");
  EXPECT_EQ(g["processes"].size(), 6u);

  o.seed.reset();
  o.realtime = false;
  o.tree_path.clear();
  ASSERT_TRUE(DeriveGraph(QUADSAG_SOURCE_DIR "/configs/graphs/split.yaml", o, &text, &error))
      << error;
  const YAML::Node s = YAML::Load(text);
  for (const auto& p : s["processes"]) cmd[p["name"].as<std::string>()] = Args(p["command"]);
  EXPECT_EQ(cmd["sim"], "quadsag_simulator --scenario /tmp/r/scenario.yaml --lockstep");
  EXPECT_EQ(cmd["supervisor"], "quadsag_supervisor --target ball");
}

TEST(DeriveGraph, AGraphWithoutSimOrSupervisorIsAnError) {
  const std::string file = testing::TempDir() + "/g_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(file) << "name: g\nprocesses:\n  - name: sim\n    command: [a]\n";
  std::string text, error;
  EXPECT_FALSE(DeriveGraph(file, {}, &text, &error));
  EXPECT_EQ(error, file +
                       ": a scenario run needs the processes 'sim' and 'supervisor' (no "
                       "'supervisor')");
  EXPECT_FALSE(DeriveGraph(file + ".missing", {}, &text, &error));
  EXPECT_NE(error.find(file + ".missing"), std::string::npos) << error;
}

TEST(ResultLine, RoundTripsWithNullsAndEscapes) {
  RunRecord r;
  r.scenario = "bottle_ground";
  r.file = "configs/scenarios/thesis/x.yaml";
  r.seed = 3;
  r.result = "grasp_failed";
  r.expected = "grasped";
  r.reason = "said \"no\"\nthen left";
  r.t_found = 4.5;
  r.t_approached = 20.25;
  r.sim_time = 33.0;
  r.wall_time = 61.5;
  r.rtf = 0.54;
  r.log = "/r/bus.lcmlog";
  const std::string line = ToJson(r);
  EXPECT_EQ(line.rfind("{\"scenario\":\"bottle_ground\",\"result\":\"grasp_failed\","
                       "\"t_found\":4.500,\"t_aligned\":null,\"t_approached\":20.250,"
                       "\"t_grasped\":null,\"sim_time\":33.000,\"wall_time\":61.500,"
                       "\"log\":\"/r/bus.lcmlog\"",
                       0),
            0u)
      << line;
  RunRecord back;
  ASSERT_TRUE(FromJson(line, &back));
  EXPECT_EQ(back.scenario, r.scenario);
  EXPECT_EQ(back.reason, r.reason);
  EXPECT_EQ(*back.seed, 3u);
  EXPECT_FALSE(back.t_aligned);
  EXPECT_DOUBLE_EQ(*back.t_approached, 20.25);
  EXPECT_DOUBLE_EQ(back.rtf, 0.54);
  EXPECT_FALSE(back.pass());
  EXPECT_FALSE(FromJson("quadsag_run: oops", &back));
}

TEST(ResultLine, CarriesTheGraspAttemptsAndOldLinesLoadWithout) {
  RunRecord r;
  r.scenario = "box_left_ground";
  r.result = "grasp_failed";
  r.max_lift = 0.012;
  r.closes = 3;
  r.displaced_closes = 2;
  const std::string line = ToJson(r);
  EXPECT_NE(line.find("\"max_lift\":0.012,\"closes\":3,\"displaced_closes\":2,\"reason\":"),
            std::string::npos)
      << line;
  RunRecord back;
  ASSERT_TRUE(FromJson(line, &back));
  EXPECT_EQ(back.closes, 3);
  EXPECT_EQ(back.displaced_closes, 2);
  EXPECT_TRUE(back.closes_known);
  EXPECT_EQ(ToJson(back), line);

  // A result.json from before the counts: loads, as 0, known to be unknown, and is written back
  // without them (a merge does not invent zeros).
  const std::string old =
      "{\"scenario\":\"bottle_ground\",\"result\":\"grasped\",\"t_found\":4.100,"
      "\"t_aligned\":6.000,\"t_approached\":12.300,\"t_grasped\":21.700,\"sim_time\":24.700,"
      "\"wall_time\":80.200,\"log\":null,\"file\":\"configs/scenarios/bottle_ground.yaml\","
      "\"seed\":null,\"expected\":\"grasped\",\"pass\":true,\"rtf\":0.410,\"max_lift\":0.150,"
      "\"reason\":\"target lifted\"}";
  RunRecord o;
  o.closes = 7;  // overwritten
  ASSERT_TRUE(FromJson(old, &o));
  EXPECT_EQ(o.result, "grasped");
  EXPECT_DOUBLE_EQ(*o.t_grasped, 21.7);
  EXPECT_EQ(o.closes, 0);
  EXPECT_EQ(o.displaced_closes, 0);
  EXPECT_FALSE(o.closes_known);
  EXPECT_EQ(ToJson(o).find("closes"), std::string::npos) << ToJson(o);
}

TEST(Batch, MediansRatesAndCsv) {
  EXPECT_FALSE(Median({}));
  EXPECT_DOUBLE_EQ(*Median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(*Median({4, 1, 2, 3}), 2.5);
  std::vector<RunRecord> runs(3);
  runs[0].scenario = "a";
  runs[0].result = runs[0].expected = "grasped";
  runs[0].t_found = 4;
  runs[0].t_grasped = 30;
  runs[1].scenario = "b";
  runs[1].result = "lost";
  runs[1].expected = "grasped";
  runs[1].t_found = 6;
  runs[2].scenario = "c";
  runs[2].result = runs[2].expected = "not_found";
  const std::string t = BatchTable(runs, 100);
  EXPECT_NE(t.find("success rate (grasped): 1/3 = 33 %; as expected: 2/3 = 67 %"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("found      5.0 s (n=2)"), std::string::npos) << t;
  EXPECT_NE(t.find("results: grasped 1 lost 1 not_found 1"), std::string::npos) << t;
  EXPECT_NE(t.find("grasp attempts: 0 fingers closed, 0 of them (- %) on a target displaced"),
            std::string::npos)
      << t;
  runs[0].closes = 1;
  runs[1].closes = 3;
  runs[1].displaced_closes = 2;
  runs[2].closes_known = false;  // an older line: left out, whatever it holds
  runs[2].closes = 9;
  const std::string t2 = BatchTable(runs, 100);
  EXPECT_NE(t2.find("grasp attempts: 4 fingers closed, 2 of them (50.0 %) on a target displaced "
                    "more than 1 cm since the reach began (1 run without the counts left out)\n"),
            std::string::npos)
      << t2;
  const std::string csv = BatchCsv(runs);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "scenario,file,seed,result,expected,pass,t_found,t_aligned,t_approached,t_grasped,"
            "sim_time,wall_time,rtf,max_lift,reason,log,closes,displaced_closes");
  EXPECT_NE(csv.find("\"b\",\"\",,lost,grasped,0,6.000,,,,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",\"\",\"\",3,2\n"), std::string::npos) << csv;  // b: reason, log, counts
  EXPECT_NE(csv.find("\"c\",\"\",,not_found,not_found,1,"), std::string::npos) << csv;
  EXPECT_EQ(csv.substr(csv.rfind(",\"\",\"\",")), ",\"\",\"\",,\n") << csv;  // c: unknown
}

}  // namespace
}  // namespace quadsag::run
