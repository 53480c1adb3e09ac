// A small real benchmark batch (tools/run/test/data/tiny_benchmark.yaml: 4 runs that time out
// after 3 s of sim time, all six processes in lockstep), run whole and as 2 shards merged:
// the same rows (index, scenario, category, class, the scenario file itself, result) and the
// same report tables. Also: --keep (the whole batch keeps its failed runs' logs and clips
// them, the shards keep none), and a merge with a shard missing is refused naming the indices.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "batch_report.hpp"

namespace quadsag::run {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = fs::path(QUADSAG_BINARY_DIR) / "batch_shards_test";
const std::string kBenchmark = QUADSAG_SOURCE_DIR "/tools/run/test/data/tiny_benchmark.yaml";

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs quadsag_run with the arguments; its exit status, output in `log`.
int Sag(const std::string& args, const fs::path& log) {
  const std::string cmd =
      std::string("'") + QUADSAG_RUN_EXE + "' " + args + " >'" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Batch(const std::string& out, const std::string& more) {
  return "batch --benchmark '" + kBenchmark + "' --count 4 --seed 3 --jobs 2 --out '" +
         (kRoot / out).string() + "' " + more;
}

TEST(BatchShards, TwoShardsMergedEqualTheWholeBatch) {
  fs::remove_all(kRoot);
  fs::create_directories(kRoot);
  ASSERT_EQ(Sag(Batch("whole", "--keep failed"), kRoot / "whole.out"), 0)
      << ReadText(kRoot / "whole.out");
  ASSERT_EQ(Sag(Batch("shard-1", "--keep none --shard 1/2"), kRoot / "s1.out"), 0)
      << ReadText(kRoot / "s1.out");
  ASSERT_EQ(Sag(Batch("shard-2", "--keep none --shard 2/2"), kRoot / "s2.out"), 0)
      << ReadText(kRoot / "s2.out");

  // One shard alone does not make the batch.
  EXPECT_EQ(Sag("batch --merge '" + (kRoot / "shard-1").string() + "' --out '" +
                    (kRoot / "bad").string() + "'",
                kRoot / "bad.out"),
            2);
  EXPECT_NE(ReadText(kRoot / "bad.out")
                .find("incomplete batch (4 runs): shard 2/2 is missing: indices 1, 3"),
            std::string::npos)
      << ReadText(kRoot / "bad.out");

  ASSERT_EQ(Sag("batch --merge '" + (kRoot / "shard-2").string() + "' '" +
                    (kRoot / "shard-1").string() + "' --out '" + (kRoot / "merged").string() + "'",
                kRoot / "merged.out"),
            0)
      << ReadText(kRoot / "merged.out");

  BatchFolder whole, merged;
  std::string error;
  ASSERT_TRUE(ReadBatchFolder((kRoot / "whole").string(), &whole, &error)) << error;
  ASSERT_TRUE(ReadBatchFolder((kRoot / "merged").string(), &merged, &error)) << error;
  ASSERT_EQ(whole.rows.size(), 4u);
  ASSERT_EQ(merged.rows.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const BatchRow& a = whole.rows[i];
    const BatchRow& b = merged.rows[i];
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(a.index, static_cast<int>(i));
    EXPECT_EQ(b.index, static_cast<int>(i));
    EXPECT_EQ(a.run.scenario, b.run.scenario);
    EXPECT_EQ(a.category, b.category);
    EXPECT_EQ(a.object_class, b.object_class);
    EXPECT_EQ(a.draw_seed, b.draw_seed);
    EXPECT_EQ(a.scenario_hash, b.scenario_hash);
    EXPECT_EQ(a.run.result, b.run.result);
    EXPECT_EQ(a.run.expected, b.run.expected);
    // The scenario each run actually ran, byte for byte.
    const std::string sa = ReadText(kRoot / "whole" / a.dir / "scenario.yaml");
    EXPECT_FALSE(sa.empty());
    EXPECT_EQ(sa, ReadText(kRoot / "merged" / b.dir / "scenario.yaml"));
    EXPECT_EQ(Fnv1aHex(sa), a.scenario_hash);
    // Every run of this benchmark times out; the whole batch kept those logs and clipped them,
    // the shards kept none but measured theirs.
    EXPECT_EQ(a.run.result, "timeout") << a.run.reason;
    EXPECT_GT(a.log_bytes, 0);
    EXPECT_GT(b.log_bytes, 0);
    EXPECT_TRUE(a.log_kept);
    EXPECT_TRUE(fs::exists(kRoot / "whole" / a.dir / "bus.lcmlog"));
    EXPECT_FALSE(b.log_kept);
    EXPECT_FALSE(fs::exists(kRoot / "merged" / b.dir / "bus.lcmlog"));
    EXPECT_TRUE(fs::exists(kRoot / "merged" / b.dir / "result.json"));
    EXPECT_FALSE(a.clip.empty());
    EXPECT_GT(fs::file_size(kRoot / "whole" / a.clip), 1000u);
    // Lockstep ends a timeout at the scenario's duration; the last SIM_TRUTH seen may differ by
    // a step or two between runs, so this is reported, not compared.
    if (a.run.sim_time != b.run.sim_time)
      std::printf("row %zu: sim_time %.3f whole, %.3f merged\n", i, a.run.sim_time, b.run.sim_time);
  }
  const std::string tables_whole = ReportTables(ComputeStats(whole.rows, whole.meta.categories));
  const std::string tables_merged = ReportTables(ComputeStats(merged.rows, merged.meta.categories));
  EXPECT_EQ(tables_whole, tables_merged);
  const std::string report_whole = ReadText(kRoot / "whole" / "report.md");
  const std::string report_merged = ReadText(kRoot / "merged" / "report.md");
  EXPECT_NE(report_whole.find(tables_whole), std::string::npos) << report_whole;
  EXPECT_NE(report_merged.find(tables_merged), std::string::npos) << report_merged;
  EXPECT_EQ(report_merged.find("[clip]"), std::string::npos);  // the shards kept no logs
  EXPECT_NE(report_whole.find("[clip](" + whole.rows[0].clip + ")"), std::string::npos)
      << report_whole;
  for (const char* png : {"success_by_category.png", "time_to_grasp.png"}) {
    EXPECT_TRUE(fs::exists(kRoot / "whole" / png)) << png;
    EXPECT_TRUE(fs::exists(kRoot / "merged" / png)) << png;
  }
  if (!HasFailure()) fs::remove_all(kRoot);  // the logs are large; kept to look at on failure
}

}  // namespace
}  // namespace quadsag::run
