#pragma once
// The pieces of quadsag_run that are not process control: the per-run graph (the shared graph
// with this run's scenario, seed, mode and target), the result line (JSON), reading it back in
// a batch, and the batch summary. Unit-tested in test/run_support_test.cpp.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "run_monitor.hpp"

namespace quadsag::run {

struct GraphOverrides {
  std::string scenario_path;  // absolute: the run folder's scenario.yaml
  std::optional<uint64_t> seed;
  bool realtime = false;  // else lockstep
  std::string target_class;
  std::string tree_path;  // empty: the supervisor's default tree
};

// The graph text with process "sim" started on the run's scenario (--scenario, --seed,
// --lockstep|--realtime) and "supervisor" on its target (--target, --tree). False with *error
// when the graph cannot be read or lacks either process.
bool DeriveGraph(const std::string& graph_file, const GraphOverrides& o, std::string* text,
                 std::string* error);

struct RunRecord {
  std::string scenario;  // name
  std::string file;
  std::optional<uint64_t> seed;
  std::string result;  // ResultName
  std::string expected;
  std::string reason;
  std::optional<double> t_found, t_aligned, t_approached, t_grasped;
  double sim_time = 0.0;
  double wall_time = 0.0;
  double rtf = 0.0;  // sim time / wall time while the simulator ran
  double max_lift = 0.0;
  // Grasp attempts (Outcome::closes, displaced_closes). A line read without the keys (written
  // before they existed, or no result at all) loads them as 0 with closes_known false, and such a
  // record is written back without them.
  int closes = 0;
  int displaced_closes = 0;
  bool closes_known = true;
  std::string log;
  std::string video;
  bool pass() const { return !result.empty() && result == expected; }
};

// One line, no newline. Times are null when not reached.
std::string ToJson(const RunRecord& r);
// Reads a line ToJson wrote (flat object); false when it is not one.
bool FromJson(const std::string& line, RunRecord* r);

std::string JsonEscape(const std::string& s);
// The keys of a flat JSON object ("key": string | number | true | false | null) with their raw
// values (strings unescaped, numbers and true/false as written, null as none). False when the
// line is not one.
bool ParseFlatJson(const std::string& line, std::map<std::string, std::optional<std::string>>* out);

// The middle value (mean of the two middle ones for an even count); none for no values.
std::optional<double> Median(std::vector<double> values);

// The batch table and summary (success rate, per-phase medians, results by count) as text,
// and the runs as CSV (header + one row per run).
std::string BatchTable(const std::vector<RunRecord>& runs, double wall_s);
std::string BatchCsv(const std::vector<RunRecord>& runs);

// "grasp attempts: N fingers closed, M of them (P %) on a target displaced more than 1 cm since
// the reach began" (no newline; P "-" without closes): the batch summary's and report's line.
std::string AttemptsLine(int closes, int displaced_closes);

// "%.*f" of v; the local time as YYYYmmdd-HHMMSS (run and batch folder names).
std::string Fixed(double v, int digits);
std::string Stamp();

// quadsag_launch on a run's graph, as a child in its own process group that dies with this
// process: --run-dir, --lcm-url, --key when keyed, --record when asked; its output in
// <run_dir>/launch.log (or on stderr with `verbose`), started from the repository root (graphs
// name configs from there). Returns the pid, or -1 with *error.
struct LauncherStart {
  std::string launcher;  // path of quadsag_launch
  std::string graph_file, run_dir, lcm_url, key_file, repo_root;
  bool record = false;
  bool verbose = false;
};
int StartLauncher(const LauncherStart& s, std::string* error);

// In a forked child: execv(args), or a message on stderr and _exit(127).
[[noreturn]] void ExecOrExit(std::vector<std::string>& args);

}  // namespace quadsag::run
