// The table of `tools/sag bench`: every figure the project has an aim for, read from the
// benchmarks' Google Benchmark JSON and from one lockstep run of the demo (its result line, its
// log, and replays of it), each beside its aim. No I/O here: main.cpp reads the files.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace quadsag::bench {

// One run of one benchmark (an "iteration" entry of Google Benchmark's JSON output).
struct BenchmarkRun {
  std::string name;         // "BM_StandingStep/50"
  std::string label;        // SetLabel text, may be empty
  double real_time_ns = 0;  // per iteration, converted from the file's time_unit
  std::string error;        // SkipWithError message; the run has no figures then
  std::map<std::string, double> counters;
};

// Parses one benchmark program's --benchmark_out JSON. False with *error (the reason) when it
// is not such a file; aggregate entries (mean, median, stddev) are skipped.
bool ParseBenchmarkJson(const std::string& text, std::vector<BenchmarkRun>* runs,
                        std::string* error);

// What a lockstep run of the demo measured (any part may be missing: that row says so).
struct GraphRun {
  std::optional<double> rtf;                 // sim time over wall time, the run's result line
  std::optional<double> sim_time_s;          // sim time the log covers
  std::optional<double> log_bytes;           // bus.lcmlog size
  std::vector<double> grasp_latency_ms;      // GRASP_REQUEST -> its GRASP_CANDIDATES, log times
  std::map<std::string, double> replay_rtf;  // node -> replay speed (x real time)
  std::string result;                        // "grasped", ...
};

// Pairs requests and answers by request id: for each id, the first answer's log time minus the
// first request's log time (microseconds in, milliseconds out). Ids never answered, and answers
// with no request before them, are left out.
std::vector<double> PairLatencies(const std::vector<std::pair<int64_t, int64_t>>& requests,
                                  const std::vector<std::pair<int64_t, int64_t>>& answers);

// Reads the speed from a line `quadsag_replay replay` prints ("... in 0.123 s: 45.6x real
// time ..."); nullopt when there is none.
std::optional<double> ParseReplaySpeed(const std::string& output);

enum class AimKind { kAtMost, kAtLeast, kInfo };

struct Row {
  std::string figure;  // what is measured
  std::string source;  // the benchmark or the step it comes from
  std::optional<double> value;
  std::string unit;
  AimKind kind = AimKind::kInfo;
  double aim = 0;
  std::string note;  // why there is no value, or detail
};

// Every figure: missing benchmark programs or runs give a row with no value and a note.
// `benchmarks` maps a program name ("sim_world_benchmark") to its runs.
std::vector<Row> BuildRows(const std::map<std::string, std::vector<BenchmarkRun>>& benchmarks,
                           const GraphRun& graph);

// "met", "MISSED" or "" (informative row or no value).
std::string Verdict(const Row& row);

// The Markdown table, then a line with how many aims were met and missed.
std::string FormatTable(const std::vector<Row>& rows);

}  // namespace quadsag::bench
