#pragma once
// `quadsag_run batch --benchmark FILE --count N ...` (draw N scenarios from a benchmark, run a
// shard or all of them, keep the logs asked for, clip the failures, write report.md and its
// figures) and `quadsag_run batch --merge DIR...` (one report from shard folders).
#include <string>
#include <vector>

namespace quadsag::run {

struct BatchEnv {
  std::string self_dir;   // where quadsag_run (and quadsag_viz) are
  std::string repo_root;  // relative benchmark paths resolve from here when not from the cwd
  std::string command;    // the command line, for the report
};

// True when the arguments ask for a benchmark batch or a merge (--benchmark or --merge).
bool IsBenchmarkBatch(const std::vector<std::string>& args);

// Exit status: 0 the batch ran to its end (or the merge was written), 1 interrupted or a
// failure writing the outputs, 2 bad usage, a bad benchmark file or shards that do not merge.
int BenchmarkBatchMain(const std::vector<std::string>& args, const BatchEnv& env);

extern const char kBenchmarkUsage[];

}  // namespace quadsag::run
