#pragma once
// A benchmark batch's rows, its description (batch.json), the report's numbers (success with
// 95 % Wilson intervals overall, per category and per class; failures by result and reason;
// time to grasp; grasp attempts on a displaced target; real-time factor; what a kept log costs),
// report.md, and the checks that let shard folders be merged into one report. No processes, no
// drawing: unit-tested in test/batch_report_test.cpp on fabricated rows.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "run_support.hpp"

namespace quadsag::run {

// One run of a benchmark batch: the runner's record plus where it came from in the benchmark.
struct BatchRow {
  RunRecord run;
  int index = -1;  // 0..count-1 in the whole batch
  std::string category;
  std::string object_class;   // the target's class
  uint64_t draw_seed = 0;     // the seed of this draw
  std::string scenario_hash;  // FNV-1a 64 of the scenario file text (hex): the same draw
  int64_t log_bytes = -1;     // bus.lcmlog's size when the run ended (-1: no log)
  bool log_kept = false;      // bus.lcmlog still in the run folder
  std::string dir;            // the run folder, relative to its batch folder
  std::string clip;           // the failure clip, relative to its batch folder (empty: none)
  // Not in the row's line: the batch folder the row was read from (links are made from it).
  std::string batch_dir;

  bool success() const { return run.pass(); }
  // The moment a failed run ended (s of sim time): the clip is cut around it.
  double end_time() const { return run.sim_time; }
};

std::string RowToJson(const BatchRow& row);
bool RowFromJson(const std::string& line, BatchRow* row);

// batch.json: what the folder holds.
struct BatchMeta {
  std::string benchmark;                // its name
  std::string benchmark_file;           // as given
  std::string benchmark_hash;           // FNV-1a 64 of the benchmark file text (hex)
  std::vector<std::string> categories;  // the benchmark's order
  int count = 0;                        // runs in the whole batch
  uint64_t seed = 0;
  int shard_k = 1, shard_n = 1;  // this folder holds indices i with i % n == k - 1
  std::string keep = "failed";
  double wall_time = 0.0;  // s, the whole batch command (runs, clips, report)
  std::string command;     // how it was started
  bool merged = false;     // a --merge output (shard_k/shard_n then mean nothing)
};

std::string MetaToJson(const BatchMeta& meta);
bool MetaFromJson(const std::string& line, BatchMeta* meta, std::string* error);

std::string Fnv1aHex(const std::string& text);

// "K/N" with 1 <= K <= N: false with *error otherwise.
bool ParseShard(const std::string& text, int* k, int* n, std::string* error);
// The indices of a shard of a `count`-run batch: i % n == k - 1.
std::vector<int> ShardIndices(int count, int k, int n);

// The 95 % Wilson score interval of k successes in n (z = 1.959964); none for n == 0.
struct Interval {
  double lo = 0, hi = 0;
};
std::optional<Interval> Wilson(int k, int n, double z = 1.959963984540054);
// The p-quantile (0..1) with linear interpolation between closest ranks (numpy's default);
// none for no values.
std::optional<double> Percentile(std::vector<double> values, double p);
// A reason with its numbers replaced by '#', so reasons that differ only in times group.
std::string ReasonKind(const std::string& reason);

struct Rate {
  std::string name;
  int n = 0, k = 0;
  std::optional<Interval> ci;
  // Grasp attempts, summed over the attempt_runs (<= n) runs whose rows carry the counts
  // (RunRecord::closes_known): fingers closed after a reach, and of those on a displaced target.
  int attempt_runs = 0, closes = 0, displaced_closes = 0;
};

struct BatchStats {
  Rate overall;
  int grasped = 0;
  std::vector<Rate> categories;  // in the benchmark's order, then any others by name
  std::vector<Rate> classes;     // by name
  std::vector<std::pair<std::string, int>> results;  // failure results by count, descending
  std::vector<std::pair<std::string, int>> reasons;  // "result: reason kind" by count, desc.
  int n_grasped_times = 0;
  std::optional<double> grasp_median, grasp_p90;  // t_grasped, s of sim time
  std::optional<double> rtf_median;
  // Logs: bytes per s of sim time, of the kept logs and of every run's log before deletion.
  int64_t kept_bytes = 0;
  double kept_sim_time = 0;
  int kept_logs = 0;
  int64_t all_bytes = 0;
  double all_sim_time = 0;
  int all_logs = 0;
};

BatchStats ComputeStats(const std::vector<BatchRow>& rows,
                        const std::vector<std::string>& category_order);

// The tables a whole batch and its merged shards must share: success (overall, per category,
// per class), failures by result and reason, time to grasp, grasp attempts on a displaced target
// (overall, per category, per class). Markdown.
std::string ReportTables(const BatchStats& stats);

struct ReportInput {
  BatchMeta meta;
  std::vector<BatchRow> rows;          // sorted by index
  std::string report_dir;              // where report.md goes (links are relative to it)
  std::vector<std::string> sources;    // the shard folders of a merge
  double wall_time = 0.0;              // s: the batch, or the sum over the shards
  double wall_time_max = 0.0;          // s: the longest shard (merge)
  int64_t disk_bytes = 0;              // the batch folder(s) at the end
  std::string success_png, grasp_png;  // figure files, relative to report_dir (empty: none)
};

std::string ReportMarkdown(const ReportInput& in);

// A batch folder as written: its batch.json and batch.jsonl (rows get batch_dir = dir).
struct BatchFolder {
  std::string dir;
  BatchMeta meta;
  std::vector<BatchRow> rows;
};
bool ReadBatchFolder(const std::string& dir, BatchFolder* out, std::string* error);

// The rows of shard folders as one batch, sorted by index. False with *error when they are of
// different benchmarks, counts or seeds, when indices overlap, when a row does not belong to
// its shard, or when indices are missing (the error names them and the shards they belong to).
bool MergeShards(const std::vector<BatchFolder>& shards, BatchMeta* meta,
                 std::vector<BatchRow>* rows, std::string* error);

// Bytes of the regular files under a folder.
int64_t DiskBytes(const std::string& dir);

}  // namespace quadsag::run
