#include "bench_report.hpp"

#include <gtest/gtest.h>

namespace quadsag::bench {
namespace {

// The shape of what Google Benchmark 1.7 writes with --benchmark_out (trimmed).
constexpr char kWorldJson[] = R"({
  "context": {"date": "2026-12-18", "num_cpus": 2},
  "benchmarks": [
    {"name": "BM_StandingStep/20/min_time:2.000", "run_name": "BM_StandingStep/20/min_time:2.000",
     "run_type": "iteration", "iterations": 30000, "real_time": 66.5, "cpu_time": 66.1,
     "time_unit": "us", "rtf": 15.04},
    {"name": "BM_StandingStep/50/min_time:2.000", "run_name": "BM_StandingStep/50/min_time:2.000",
     "run_type": "iteration", "iterations": 14000, "real_time": 140.0, "cpu_time": 139.0,
     "time_unit": "us", "rtf": 7.8},
    {"name": "BM_StandingStep/50_mean", "run_type": "aggregate", "aggregate_name": "mean",
     "real_time": 1.0, "time_unit": "us", "rtf": 999.0}
  ]
})";

TEST(BenchmarkJson, ReadsIterationsWithTheirCountersAndSkipsAggregates) {
  std::vector<BenchmarkRun> runs;
  std::string error;
  ASSERT_TRUE(ParseBenchmarkJson(kWorldJson, &runs, &error)) << error;
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].name, "BM_StandingStep/50/min_time:2.000");
  EXPECT_DOUBLE_EQ(runs[1].real_time_ns, 140.0e3);
  ASSERT_EQ(runs[1].counters.count("rtf"), 1u);
  EXPECT_DOUBLE_EQ(runs[1].counters.at("rtf"), 7.8);
  EXPECT_EQ(runs[1].counters.count("iterations"), 0u);  // a reserved key, not a counter
}

TEST(BenchmarkJson, ASkippedBenchmarkKeepsItsErrorAndBadFilesAreRefused) {
  std::vector<BenchmarkRun> runs;
  std::string error;
  ASSERT_TRUE(ParseBenchmarkJson(
      R"({"benchmarks": [{"name": "BM_SagStep/approach:1", "run_type": "iteration",
          "error_occurred": true, "error_message": "not in the expected phase"}]})",
      &runs, &error));
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].error, "not in the expected phase");

  EXPECT_FALSE(ParseBenchmarkJson("{\"benchmarks\": [", &runs, &error));
  EXPECT_EQ(error, "not JSON");
  EXPECT_FALSE(ParseBenchmarkJson("{\"context\": {}}", &runs, &error));
  EXPECT_NE(error.find("no \"benchmarks\" array"), std::string::npos) << error;
  EXPECT_FALSE(ParseBenchmarkJson(
      R"({"benchmarks": [{"name": "x", "real_time": 1, "time_unit": "fortnights"}]})", &runs,
      &error));
  EXPECT_NE(error.find("time_unit"), std::string::npos) << error;
}

const Row& RowNamed(const std::vector<Row>& rows, const std::string& prefix) {
  for (const Row& r : rows)
    if (r.figure.rfind(prefix, 0) == 0) return r;
  static const Row kNone{"(none)", "", std::nullopt, "", AimKind::kInfo, 0, ""};
  ADD_FAILURE() << "no row starting with '" << prefix << "'";
  return kNone;
}

TEST(BenchRows, EachFigureAgainstItsAimAndMissingOnesSaySo) {
  std::map<std::string, std::vector<BenchmarkRun>> b;
  std::string error;
  ASSERT_TRUE(ParseBenchmarkJson(kWorldJson, &b["sim_world_benchmark"], &error)) << error;
  BenchmarkRun skipped;
  skipped.name = "BM_SagStep/approach:1";
  skipped.error = "not in the expected phase";
  BenchmarkRun search;
  search.name = "BM_SagStep/approach:0";
  search.counters["mean_ns"] = 420.0;
  b["behavior_tick_benchmark"] = {search, skipped};

  GraphRun graph;
  graph.rtf = 1.5;
  graph.sim_time_s = 20.0;
  graph.log_bytes = 186e6;
  graph.grasp_latency_ms = {80.0, 90.0, 100.0};
  graph.replay_rtf["arm_controller"] = 250.0;
  const std::vector<Row> rows = BuildRows(b, graph);

  const Row& physics = RowNamed(rows, "physics, standing robot, 50");
  ASSERT_TRUE(physics.value.has_value());
  EXPECT_DOUBLE_EQ(*physics.value, 7.8);
  EXPECT_EQ(Verdict(physics), "MISSED");                                  // aim >= 20
  EXPECT_EQ(Verdict(RowNamed(rows, "physics, standing robot, 20")), "");  // informative

  const Row& bt_search = RowNamed(rows, "BT tick, SAG step in search");
  ASSERT_TRUE(bt_search.value.has_value());
  EXPECT_DOUBLE_EQ(*bt_search.value, 0.42);  // ns to us
  EXPECT_EQ(Verdict(bt_search), "met");
  const Row& bt_approach = RowNamed(rows, "BT tick, SAG step in approach");
  EXPECT_FALSE(bt_approach.value.has_value());
  EXPECT_NE(bt_approach.note.find("not in the expected phase"), std::string::npos);
  EXPECT_EQ(RowNamed(rows, "trunk controller tick").note, "locomotion_benchmark not run");

  EXPECT_DOUBLE_EQ(*RowNamed(rows, "log size per second").value, 9.3);
  EXPECT_EQ(Verdict(RowNamed(rows, "log size per second")), "MISSED");
  EXPECT_DOUBLE_EQ(*RowNamed(rows, "grasp in the graph, request to candidates (median)").value,
                   90.0);
  EXPECT_DOUBLE_EQ(*RowNamed(rows, "grasp in the graph, request to candidates (max)").value, 100.0);
  EXPECT_EQ(Verdict(RowNamed(rows, "replay of the arm_controller")), "met");
  EXPECT_FALSE(RowNamed(rows, "replay of the trunk_controller").value.has_value());

  const std::string table = FormatTable(rows);
  EXPECT_NE(table.find("| physics, standing robot, 50 solver iterations (configs/sim) | 7.80 x "
                       "real time | >= 20.0 x real time | MISSED |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("aims: "), std::string::npos);
}

TEST(GraspLatency, PairsByRequestIdFirstRequestToFirstAnswer) {
  // id 1 asked twice (the first counts), answered twice (the first counts); id 2 never
  // answered; id 3 answered with no request; id 4 answered before its request (left out).
  const std::vector<std::pair<int64_t, int64_t>> requests = {
      {1, 1'000'000}, {1, 1'010'000}, {2, 2'000'000}, {4, 5'000'000}};
  const std::vector<std::pair<int64_t, int64_t>> answers = {
      {1, 1'025'000}, {1, 1'040'000}, {3, 3'000'000}, {4, 4'000'000}};
  const std::vector<double> ms = PairLatencies(requests, answers);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_DOUBLE_EQ(ms[0], 25.0);
}

TEST(ReplaySpeed, ReadFromTheReplayToolsLine) {
  EXPECT_EQ(ParseReplaySpeed("note: x\nreplay arm_controller: 19.000 s of log (t = 1.0-20.0 s, "
                             "19000 states, 25000 inputs) replayed and compared in 0.100 s: "
                             "190.0x real time (150.2x with reading the log)\nMATCH\n"),
            190.0);
  EXPECT_FALSE(ParseReplaySpeed("replay: error").has_value());
}

}  // namespace
}  // namespace quadsag::bench
