#pragma once
// The batch runner shared by `batch FILE...` and `batch --benchmark`: each job is one
// `quadsag_run run FILE --log DIR` child process (its own namespace and its own multicast port
// per slot), `jobs` at a time; and a small pool for other commands (the failure clips).
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "run_support.hpp"

namespace quadsag::run {

struct RunJob {
  std::string file;  // the scenario file
  std::optional<uint64_t> seed;
  std::string dir;    // the run folder (made here)
  std::string label;  // for progress lines and error records (the file's stem if empty)
};

struct RunnerOptions {
  std::string self;  // the quadsag_run executable
  int jobs = 1;
  bool realtime = false;
  std::optional<double> wall_timeout_s;
  // Set by the caller's signal handler: no new runs start and the running ones get SIGINT.
  const std::atomic<bool>* interrupted = nullptr;
};

// Runs the jobs and returns the records of those started, in job order (the run's own JSON
// line, or an `error` record saying why there is none). `on_done(i, &record)` is called in this
// process as each run ends, before its progress line (keep or delete its log, ...).
std::vector<RunRecord> RunJobs(const std::vector<RunJob>& jobs, const RunnerOptions& options,
                               const std::function<void(std::size_t, RunRecord*)>& on_done);

// Runs each argv (argv[0] a path) with stdout and stderr into logs[i], `jobs` at a time;
// returns each one's wait status (-1: could not start).
std::vector<int> RunCommands(const std::vector<std::vector<std::string>>& argvs,
                             const std::vector<std::string>& logs, int jobs);

// "exit code N" / "killed by signal N (name)".
std::string DescribeWaitStatus(int status);
// The last `n` non-empty lines of a file joined with " | ".
std::string TailLines(const std::string& file, int n);

}  // namespace quadsag::run
