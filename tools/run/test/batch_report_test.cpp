// A benchmark batch's report maths, rows, merge refusals and figures, on fabricated rows.
#include "batch_report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "batch_figures.hpp"

namespace quadsag::run {
namespace {

namespace fs = std::filesystem;

BatchRow Row(int index, const std::string& category, const std::string& cls,
             const std::string& result, double sim_time = 30.0) {
  BatchRow r;
  r.index = index;
  r.category = category;
  r.object_class = cls;
  r.run.scenario = "sag_" + std::to_string(index) + "_" + category;
  r.run.result = result;
  r.run.expected = "grasped";
  r.run.sim_time = sim_time;
  r.run.rtf = 0.5;
  if (result == "grasped") r.run.t_grasped = sim_time - 3.0;
  r.dir = std::to_string(index) + "-" + category;
  return r;
}

BatchFolder Shard(const std::string& dir, int k, int n, int count, uint64_t seed = 1,
                  const std::string& hash = "abc") {
  BatchFolder f;
  f.dir = dir;
  f.meta.benchmark = "sag";
  f.meta.benchmark_file = "configs/benchmarks/sag.yaml";
  f.meta.benchmark_hash = hash;
  f.meta.count = count;
  f.meta.seed = seed;
  f.meta.shard_k = k;
  f.meta.shard_n = n;
  for (const int i : ShardIndices(count, k, n))
    f.rows.push_back(Row(i, "front", "bottle", "grasped"));
  return f;
}

TEST(Wilson, MatchesTheClosedFormAtKnownPoints) {
  // 8/10: center (0.8 + 1.92/10) / 1.384, half 1.96 sqrt(0.016 + 0.0096) / 1.384.
  const auto a = Wilson(8, 10);
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->lo, 0.4902, 1e-4);
  EXPECT_NEAR(a->hi, 0.9433, 1e-4);
  // All successes: the upper end is 1, the lower one n / (n + z^2).
  const auto b = Wilson(20, 20);
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->hi, 1.0, 1e-12);
  EXPECT_NEAR(b->lo, 20.0 / (20.0 + 1.959963984540054 * 1.959963984540054), 1e-9);
  const auto c = Wilson(0, 5);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->lo, 0.0, 1e-12);
  EXPECT_NEAR(c->hi, 1.0 - 5.0 / (5.0 + 1.959963984540054 * 1.959963984540054), 1e-9);
  // Narrower with more runs at the same rate; none without runs or with k > n.
  const auto d = Wilson(80, 100);
  EXPECT_LT(d->hi - d->lo, a->hi - a->lo);
  EXPECT_FALSE(Wilson(0, 0));
  EXPECT_FALSE(Wilson(3, 2));
}

TEST(Percentile, InterpolatesBetweenClosestRanks) {
  EXPECT_FALSE(Percentile({}, 0.5));
  EXPECT_DOUBLE_EQ(*Percentile({4.0}, 0.9), 4.0);
  // 1..10: h = 0.9 * 9 = 8.1 -> 9 + 0.1 * (10 - 9).
  std::vector<double> v;
  for (int i = 10; i >= 1; --i) v.push_back(i);
  EXPECT_NEAR(*Percentile(v, 0.9), 9.1, 1e-12);
  EXPECT_NEAR(*Percentile(v, 0.5), 5.5, 1e-12);
  EXPECT_DOUBLE_EQ(*Percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(*Percentile(v, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(*Percentile({1.0, 2.0, 30.0}, 0.5), 2.0);
}

TEST(ReasonKind, NumbersBecomeHashesNamesStay) {
  EXPECT_EQ(ReasonKind("the scenario's 60.00 s of sim time passed (phase search)"),
            "the scenario's # s of sim time passed (phase search)");
  EXPECT_EQ(ReasonKind("every grasp candidate failed (max lift 0.012 m) at 41.20 s"),
            "every grasp candidate failed (max lift # m) at # s");
  EXPECT_EQ(ReasonKind("process 'quadsag_det2' exited (exit code -6)"),
            "process 'quadsag_det2' exited (exit code #)");
}

TEST(Rows, RoundTripThroughTheirJsonLine) {
  BatchRow r = Row(17, "bottle_far", "bottle", "timeout", 90.0);
  r.run.reason = "the scenario's \"90\" s passed";
  r.draw_seed = 0xfedcba9876543210ull;
  r.scenario_hash = Fnv1aHex("name: x\n");
  r.log_bytes = 123456789012;
  r.log_kept = true;
  r.clip = r.dir + "/clip.avi";
  BatchRow back;
  ASSERT_TRUE(RowFromJson(RowToJson(r), &back)) << RowToJson(r);
  EXPECT_EQ(back.index, 17);
  EXPECT_EQ(back.category, "bottle_far");
  EXPECT_EQ(back.object_class, "bottle");
  EXPECT_EQ(back.draw_seed, r.draw_seed);
  EXPECT_EQ(back.scenario_hash, r.scenario_hash);
  EXPECT_EQ(back.log_bytes, r.log_bytes);
  EXPECT_TRUE(back.log_kept);
  EXPECT_EQ(back.dir, r.dir);
  EXPECT_EQ(back.clip, r.clip);
  EXPECT_EQ(back.run.result, "timeout");
  EXPECT_EQ(back.run.reason, r.run.reason);
  EXPECT_DOUBLE_EQ(back.run.sim_time, 90.0);
  EXPECT_EQ(back.run.closes, 0);
  EXPECT_TRUE(back.run.closes_known);
  r.run.closes = 4;
  r.run.displaced_closes = 1;
  ASSERT_TRUE(RowFromJson(RowToJson(r), &back));
  EXPECT_EQ(back.run.closes, 4);
  EXPECT_EQ(back.run.displaced_closes, 1);
  // A row of an older batch.jsonl, without the counts: 0 and unknown.
  ASSERT_TRUE(
      RowFromJson("{\"scenario\":\"sag_3_front\",\"result\":\"grasped\",\"expected\":\"grasped\","
                  "\"sim_time\":30.000,\"index\":3,\"category\":\"front\",\"class\":\"box\"}",
                  &back));
  EXPECT_EQ(back.index, 3);
  EXPECT_EQ(back.run.closes, 0);
  EXPECT_EQ(back.run.displaced_closes, 0);
  EXPECT_FALSE(back.run.closes_known);
  // A runner's line without an index is not a benchmark row.
  EXPECT_FALSE(RowFromJson(ToJson(r.run), &back));
  EXPECT_FALSE(RowFromJson("{\"scenario\":\"x\",\"result\":\"grasped\",\"index\":-2}", &back));
}

TEST(Meta, RoundTripsAndNamesWhatIsMissing) {
  BatchMeta m;
  m.benchmark = "sag";
  m.benchmark_file = "configs/benchmarks/sag.yaml";
  m.benchmark_hash = "0123";
  m.categories = {"a", "b_c"};
  m.count = 200;
  m.seed = 7;
  m.shard_k = 3;
  m.shard_n = 4;
  m.keep = "none";
  m.wall_time = 12.5;
  BatchMeta back;
  std::string error;
  ASSERT_TRUE(MetaFromJson(MetaToJson(m), &back, &error)) << error;
  EXPECT_EQ(back.categories, m.categories);
  EXPECT_EQ(back.count, 200);
  EXPECT_EQ(back.seed, 7u);
  EXPECT_EQ(back.shard_k, 3);
  EXPECT_EQ(back.shard_n, 4);
  EXPECT_EQ(back.keep, "none");
  EXPECT_FALSE(MetaFromJson("{\"benchmark\":\"sag\"}", &back, &error));
  EXPECT_EQ(error, "no 'benchmark_hash'");
}

TEST(Shards, ParseAndSplitTheIndices) {
  int k = 0, n = 0;
  std::string error;
  ASSERT_TRUE(ParseShard("2/3", &k, &n, &error));
  EXPECT_EQ(k, 2);
  EXPECT_EQ(n, 3);
  for (const char* bad : {"0/2", "3/2", "1/0", "1", "a/2", "1/2/3", "-1/2", ""}) {
    EXPECT_FALSE(ParseShard(bad, &k, &n, &error)) << bad;
    EXPECT_EQ(error, std::string("a shard is K/N with 1 <= K <= N (e.g. 1/4), got '") + bad + "'");
  }
  EXPECT_EQ(ShardIndices(7, 2, 3), (std::vector<int>{1, 4}));
  EXPECT_EQ(ShardIndices(7, 1, 3), (std::vector<int>{0, 3, 6}));
  EXPECT_EQ(ShardIndices(3, 1, 1), (std::vector<int>{0, 1, 2}));
}

TEST(Stats, RatesPerCategoryAndClassFailuresAndTimes) {
  std::vector<BatchRow> rows = {
      Row(0, "front", "bottle", "grasped", 20.0), Row(1, "behind", "box", "timeout", 60.0),
      Row(2, "front", "box", "grasped", 30.0), Row(3, "front", "bottle", "lost", 40.0),
      Row(4, "behind", "ball", "timeout", 60.0)};
  rows[1].run.reason = "the scenario's 60.00 s of sim time passed";
  rows[4].run.reason = "the scenario's 61.00 s of sim time passed";
  rows[3].run.reason = "the target was lost during the approach phase at 12.00 s";
  rows[0].log_bytes = 1000;
  rows[1].log_bytes = 6000;
  rows[1].log_kept = true;
  const BatchStats s = ComputeStats(rows, {"front", "table", "behind"});
  EXPECT_EQ(s.overall.n, 5);
  EXPECT_EQ(s.overall.k, 2);
  EXPECT_EQ(s.grasped, 2);
  ASSERT_EQ(s.categories.size(), 3u);  // the benchmark's order, with the empty one
  EXPECT_EQ(s.categories[0].name, "front");
  EXPECT_EQ(s.categories[0].n, 3);
  EXPECT_EQ(s.categories[0].k, 2);
  EXPECT_EQ(s.categories[1].name, "table");
  EXPECT_EQ(s.categories[1].n, 0);
  EXPECT_FALSE(s.categories[1].ci);
  EXPECT_EQ(s.categories[2].k, 0);
  ASSERT_EQ(s.classes.size(), 3u);  // by name
  EXPECT_EQ(s.classes[0].name, "ball");
  EXPECT_EQ(s.classes[1].name, "bottle");
  EXPECT_EQ(s.classes[1].k, 1);
  ASSERT_EQ(s.results.size(), 2u);
  EXPECT_EQ(s.results[0], (std::pair<std::string, int>{"timeout", 2}));
  EXPECT_EQ(s.results[1], (std::pair<std::string, int>{"lost", 1}));
  ASSERT_EQ(s.reasons.size(), 2u);
  EXPECT_EQ(s.reasons[0].first, "timeout: the scenario's # s of sim time passed");
  EXPECT_EQ(s.reasons[0].second, 2);
  EXPECT_EQ(s.n_grasped_times, 2);
  EXPECT_DOUBLE_EQ(*s.grasp_median, 22.0);
  EXPECT_DOUBLE_EQ(*s.grasp_p90, 17.0 + 0.9 * 10.0);
  EXPECT_DOUBLE_EQ(*s.rtf_median, 0.5);
  EXPECT_EQ(s.all_logs, 2);
  EXPECT_EQ(s.all_bytes, 7000);
  EXPECT_DOUBLE_EQ(s.all_sim_time, 80.0);
  EXPECT_EQ(s.kept_logs, 1);
  EXPECT_EQ(s.kept_bytes, 6000);
  const std::string tables = ReportTables(s);
  EXPECT_NE(tables.find("| **all** | 5 | 2 | 40.0 % | 11.8 - 76.9 % |"), std::string::npos)
      << tables;
  EXPECT_NE(tables.find("| table | 0 | 0 | - | - |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("| timeout | 2 |"), std::string::npos) << tables;
}

TEST(Stats, GraspAttemptsOnADisplacedTargetOverallPerCategoryAndClass) {
  std::vector<BatchRow> rows = {
      Row(0, "front", "bottle", "grasped"), Row(1, "front", "box", "grasp_failed"),
      Row(2, "behind", "box", "grasped"), Row(3, "behind", "ball", "lost"),
      Row(4, "front", "box", "grasped")};
  rows[0].run.closes = 1;  // clean
  rows[1].run.closes = 3;  // knocked over, then closed twice at the empty spot
  rows[1].run.displaced_closes = 3;
  rows[2].run.closes = 2;  // one slip, one clean
  rows[2].run.displaced_closes = 1;
  rows[3].run.closes = 0;            // never closed
  rows[4].run.closes_known = false;  // a row from before the counts: left out
  rows[4].run.closes = 5;            // (whatever it says)
  const BatchStats s = ComputeStats(rows, {"front", "table", "behind"});
  EXPECT_EQ(s.overall.attempt_runs, 4);
  EXPECT_EQ(s.overall.closes, 6);
  EXPECT_EQ(s.overall.displaced_closes, 4);
  ASSERT_EQ(s.categories.size(), 3u);
  EXPECT_EQ(s.categories[0].attempt_runs, 2);  // front
  EXPECT_EQ(s.categories[0].closes, 4);
  EXPECT_EQ(s.categories[0].displaced_closes, 3);
  EXPECT_EQ(s.categories[1].closes, 0);  // table
  EXPECT_EQ(s.categories[2].closes, 2);  // behind
  EXPECT_EQ(s.categories[2].displaced_closes, 1);
  ASSERT_EQ(s.classes.size(), 3u);
  EXPECT_EQ(s.classes[0].name, "ball");
  EXPECT_EQ(s.classes[0].closes, 0);
  EXPECT_EQ(s.classes[2].name, "box");
  EXPECT_EQ(s.classes[2].attempt_runs, 2);
  EXPECT_EQ(s.classes[2].closes, 5);
  EXPECT_EQ(s.classes[2].displaced_closes, 4);
  const std::string tables = ReportTables(s);
  EXPECT_NE(tables.find("grasp attempts: 6 fingers closed, 4 of them (66.7 %) on a target "
                        "displaced more than 1 cm since the reach began (over 4 runs; 1 without "
                        "the counts left out)."),
            std::string::npos)
      << tables;
  EXPECT_NE(tables.find("| front | 2 | 4 | 3 | 75.0 % |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("| table | 0 | 0 | 0 | - |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("| behind | 2 | 2 | 1 | 50.0 % |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("| ball | 1 | 0 | 0 | - |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("| bottle | 1 | 1 | 0 | 0.0 % |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("| box | 2 | 5 | 4 | 80.0 % |"), std::string::npos) << tables;

  // The runs table: each run's counts, "-" without them.
  ReportInput in;
  in.meta.benchmark = "sag";
  in.meta.categories = {"front", "table", "behind"};
  in.rows = rows;
  in.report_dir = "/data/b";
  for (BatchRow& r : in.rows) r.batch_dir = "/data/b";
  const std::string md = ReportMarkdown(in);
  EXPECT_NE(md.find(tables), std::string::npos) << md;
  EXPECT_NE(md.find("| box | grasp_failed | grasped | - | - | 3 / 3 | 30.0 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| box | grasped | grasped | - | 27.0 | - | 30.0 |"), std::string::npos) << md;
}

TEST(Merge, ShardsSumTheGraspAttempts) {
  BatchFolder a = Shard("/s1", 1, 2, 4), b = Shard("/s2", 2, 2, 4);
  a.rows[0].run.closes = 2;  // index 0
  a.rows[0].run.displaced_closes = 1;
  a.rows[1].run.closes = 1;  // index 2
  b.rows[0].run.closes = 4;  // index 1
  b.rows[0].run.displaced_closes = 3;
  b.rows[1].run.closes = 1;  // index 3
  // Through the rows' lines, as a merge reads them.
  for (BatchFolder* f : {&a, &b})
    for (BatchRow& r : f->rows) ASSERT_TRUE(RowFromJson(RowToJson(r), &r));
  BatchMeta meta;
  std::vector<BatchRow> rows;
  std::string error;
  ASSERT_TRUE(MergeShards({b, a}, &meta, &rows, &error)) << error;
  const BatchStats s = ComputeStats(rows, {"front"});
  EXPECT_EQ(s.overall.closes, 8);
  EXPECT_EQ(s.overall.displaced_closes, 4);
  EXPECT_EQ(s.categories[0].closes, 8);
  EXPECT_EQ(s.classes[0].displaced_closes, 4);
  EXPECT_NE(ReportTables(s).find("grasp attempts: 8 fingers closed, 4 of them (50.0 %) on a "
                                 "target displaced more than 1 cm since the reach began (over 4 "
                                 "runs)."),
            std::string::npos)
      << ReportTables(s);
}

TEST(Report, LinksAreRelativeToTheReportAndFailuresAreListed) {
  ReportInput in;
  in.meta.benchmark = "sag";
  in.meta.count = 2;
  in.meta.merged = true;
  in.report_dir = "/data/merged";
  BatchRow a = Row(0, "front", "bottle", "grasped");
  a.batch_dir = "/data/shard-1";
  BatchRow b = Row(1, "front", "box", "lost", 33.5);
  b.batch_dir = "/data/shard-2";
  b.run.reason = "the target was lost";
  b.log_kept = true;
  b.clip = b.dir + "/clip.avi";
  in.rows = {a, b};
  in.sources = {"/data/shard-1", "/data/shard-2"};
  const std::string md = ReportMarkdown(in);
  EXPECT_NE(md.find("(../shard-2/1-front/clip.avi)"), std::string::npos) << md;
  EXPECT_NE(md.find("[sag_0_front](../shard-1/0-front)"), std::string::npos) << md;
  EXPECT_NE(md.find("**lost** at 33.50 s: the target was lost"), std::string::npos) << md;
  EXPECT_NE(md.find("`../shard-1` `../shard-2`"), std::string::npos) << md;
}

TEST(Merge, TwoShardsGiveTheWholeBatchSortedByIndex) {
  BatchMeta meta;
  std::vector<BatchRow> rows;
  std::string error;
  ASSERT_TRUE(MergeShards({Shard("/s2", 2, 2, 5), Shard("/s1", 1, 2, 5)}, &meta, &rows, &error))
      << error;
  ASSERT_EQ(rows.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(rows[i].index, i);
  EXPECT_TRUE(meta.merged);
  EXPECT_EQ(meta.count, 5);
}

TEST(Merge, RefusesDifferentBenchmarksCountsSeedsAndSplits) {
  BatchMeta meta;
  std::vector<BatchRow> rows;
  std::string error;
  EXPECT_FALSE(
      MergeShards({Shard("/a", 1, 2, 4), Shard("/b", 2, 2, 4, 1, "def")}, &meta, &rows, &error));
  EXPECT_EQ(error,
            "shards of different benchmarks: /a is 'sag' (configs/benchmarks/sag.yaml, hash abc), "
            "/b is 'sag' (configs/benchmarks/sag.yaml, hash def)");
  EXPECT_FALSE(MergeShards({Shard("/a", 1, 2, 4), Shard("/b", 2, 2, 6)}, &meta, &rows, &error));
  EXPECT_EQ(error, "shards of different counts: /a is of a 4-run batch, /b of a 6-run batch");
  EXPECT_FALSE(MergeShards({Shard("/a", 1, 2, 4), Shard("/b", 2, 2, 4, 9)}, &meta, &rows, &error));
  EXPECT_EQ(error, "shards of different seeds: /a has seed 1, /b seed 9");
  EXPECT_FALSE(MergeShards({Shard("/a", 1, 2, 4), Shard("/b", 2, 3, 4)}, &meta, &rows, &error));
  EXPECT_EQ(error, "shards of different splits: /a is shard 1/2, /b shard 2/3");
  EXPECT_FALSE(MergeShards({}, &meta, &rows, &error));
}

TEST(Merge, RefusesOverlapsAndNamesTheMissingIndices) {
  BatchMeta meta;
  std::vector<BatchRow> rows;
  std::string error;
  EXPECT_FALSE(MergeShards({Shard("/a", 1, 2, 4), Shard("/b", 1, 2, 4)}, &meta, &rows, &error));
  EXPECT_EQ(error, "overlapping shards: /a and /b are both shard 1/2");
  BatchFolder odd = Shard("/b", 2, 2, 4);
  odd.rows.push_back(Row(3, "front", "box", "grasped"));
  EXPECT_FALSE(MergeShards({Shard("/a", 1, 2, 4), odd}, &meta, &rows, &error));
  EXPECT_EQ(error, "overlapping shards: run index 3 is in both /b and /b");
  BatchFolder stray = Shard("/b", 2, 2, 4);
  stray.rows.push_back(Row(2, "front", "box", "grasped"));
  EXPECT_FALSE(MergeShards({Shard("/a", 1, 2, 4), stray}, &meta, &rows, &error));
  EXPECT_EQ(error, "/b: run index 2 does not belong to shard 2/2 of 4");
  // Shard 3/3 not given; shard 1/3 cut short.
  BatchFolder cut = Shard("/a", 1, 3, 9);
  cut.rows.pop_back();
  EXPECT_FALSE(MergeShards({cut, Shard("/b", 2, 3, 9)}, &meta, &rows, &error));
  EXPECT_EQ(error,
            "incomplete batch (9 runs): shard 1/3 in /a lacks indices 6 (interrupted?); shard 3/3 "
            "is missing: indices 2, 5, 8");
  BatchFolder merged = Shard("/m", 1, 1, 4);
  merged.meta.merged = true;
  EXPECT_FALSE(MergeShards({merged}, &meta, &rows, &error));
  EXPECT_EQ(error, "/m is a merged report already; merge the shard folders themselves");
}

TEST(Folder, ReadsWhatABatchWroteAndSaysWhatIsNot) {
  const fs::path dir =
      fs::temp_directory_path() / ("batch_report_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  BatchFolder f;
  std::string error;
  EXPECT_FALSE(ReadBatchFolder(dir.string(), &f, &error));
  EXPECT_EQ(error, dir.string() + ": no batch.json (not a folder of `batch --benchmark`)");
  const BatchFolder s = Shard(dir.string(), 1, 1, 2);
  std::ofstream(dir / "batch.json") << MetaToJson(s.meta) << "\n";
  EXPECT_FALSE(ReadBatchFolder(dir.string(), &f, &error));
  EXPECT_EQ(error, dir.string() + ": no batch.jsonl (the batch did not finish?)");
  {
    std::ofstream rows(dir / "batch.jsonl");
    for (const auto& r : s.rows) rows << RowToJson(r) << "\n";
  }
  ASSERT_TRUE(ReadBatchFolder(dir.string(), &f, &error)) << error;
  ASSERT_EQ(f.rows.size(), 2u);
  EXPECT_EQ(f.rows[1].index, 1);
  EXPECT_EQ(f.rows[1].batch_dir, dir.string());
  std::ofstream(dir / "batch.jsonl", std::ios::app) << "{\"scenario\":\"x\"\n";
  EXPECT_FALSE(ReadBatchFolder(dir.string(), &f, &error));
  EXPECT_EQ(error, dir.string() + "/batch.jsonl: line 3 is not a benchmark row");
  EXPECT_GT(DiskBytes(dir.string()), 100);
  fs::remove_all(dir);
}

TEST(Figures, BothPngsAreWrittenAndDrawn) {
  std::vector<BatchRow> rows;
  for (int i = 0; i < 12; ++i)
    rows.push_back(Row(i, i % 3 ? "front" : "table", i % 2 ? "box" : "ball",
                       i % 4 ? "grasped" : "timeout", 15.0 + 2.0 * i));
  const BatchStats s = ComputeStats(rows, {"front", "table"});
  const fs::path dir =
      fs::temp_directory_path() / ("batch_figures_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::string error;
  ASSERT_TRUE(DrawSuccessByCategory(s, (dir / "s.png").string(), &error)) << error;
  ASSERT_TRUE(DrawTimeToGrasp(rows, (dir / "t.png").string(), &error)) << error;
  for (const char* f : {"s.png", "t.png"}) {
    const cv::Mat img = cv::imread((dir / f).string());
    ASSERT_FALSE(img.empty()) << f;
    // Not a blank page: some pixels are neither white nor the black of text and frame.
    int coloured = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
        if (std::abs(p[0] - p[2]) > 30) ++coloured;
      }
    EXPECT_GT(coloured, 500) << f;
  }
  // No grasped run: still a figure (empty histogram), not a failure.
  EXPECT_TRUE(DrawTimeToGrasp({Row(0, "front", "box", "lost")}, (dir / "e.png").string(), &error))
      << error;
  EXPECT_FALSE(DrawTimeToGrasp(rows, "/nonexistent-dir/t.png", &error));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace quadsag::run
