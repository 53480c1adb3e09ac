#pragma once
// `quadsag_run soak` (tools/sag soak): the whole graph in real time for N minutes, missions back
// to back in the same processes, each process' memory and error counters sampled over time.
// Between missions the runner engages the E-stop, reloads the scenario (SIM_CONTROL RESET:
// the simulator's time starts over) and resets the E-stop: every node starts the mission over,
// as after an operator's stop. The judgement (memory flat, no error counter growing) is pure
// and unit-tested (test/soak_test.cpp).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace quadsag::run {

// One process at one sample time.
struct SoakSample {
  double wall_s = 0;  // since the soak began
  int mission = 0;    // missions finished so far
  std::string process;
  int pid = 0;
  int64_t rss_kb = 0;
  std::map<std::string, int64_t> errors;  // the heartbeat's error counters by name
};

struct SoakVerdict {
  std::string process;
  int64_t rss_start_kb = 0;  // at the end of the warm-up
  int64_t rss_end_kb = 0;
  int64_t rss_max_kb = 0;
  double rss_growth = 0;  // (end - start) / start
  bool pid_changed = false;
  // Counters that grew after the warm-up, "NAME +N"; the first mission's start-up is the
  // warm-up, and growth at each mission's start (the clock restarting) is allowed when it is
  // the same every mission (`per_mission_allowed`).
  std::vector<std::string> grown;
  bool ok = false;
};

// Which heartbeat counters are errors: drops, rejects, failed sends, timeouts. Loop overruns
// are not: they measure the machine's load (sampled beside, not judged).
bool IsErrorCounter(const std::string& name);

// Judges each process: memory at the end within `max_growth` of the end of the warm-up (the
// first sample at or after `warmup_s`), no restart, and no error counter growing by more than
// `per_mission_allowed[name]` per mission after it.
std::vector<SoakVerdict> JudgeSoak(const std::vector<SoakSample>& samples, double warmup_s,
                                   double max_growth,
                                   const std::map<std::string, int64_t>& per_mission_allowed);

struct SoakContext {
  std::string self_dir, repo_root;
};
// The soak command; `args` after "soak". Exit 0 when every process was judged ok and every
// mission ended as its scenario expects, 1 otherwise, 2 on bad usage.
int SoakMain(const std::vector<std::string>& args, const SoakContext& context);

}  // namespace quadsag::run
