#pragma once
// Fault injection for `quadsag_run run --inject SPEC` (repeatable):
//   kill:PROC@T      SIGKILL to the process group of PROC when sim time reaches T s
//   stop:PROC@T+D    SIGSTOP at sim time T, SIGCONT D s of wall time later
//   loss:P           P % of the datagrams received in the run's namespace are dropped (tc netem
//                    on lo where the kernel has sch_netem, else an nftables input rule)
// The injector fires on the sim time the runner sees on SIM_TRUTH and signals the pids the
// launcher's events.log names; what it did is reported in the run's JSON line.
#include <sys/types.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace quadsag::run {

struct Injection {
  enum class Kind { kKill, kStop, kLoss };
  Kind kind = Kind::kKill;
  std::string spec;     // as given
  std::string process;  // kill, stop
  double t = 0;         // s of sim time: kill, stop
  double duration = 0;  // s of wall time: stop
  double percent = 0;   // loss
};

// Parses one --inject SPEC. `processes` are the graph's process names. Returns false with a
// message naming the spec and what is wrong.
bool ParseInjection(const std::string& spec, const std::vector<std::string>& processes,
                    Injection* out, std::string* error);

// What happened to one injection, for the JSON line.
struct InjectionResult {
  std::string spec;
  bool fired = false;
  double sim_time = -1;  // when it fired
  pid_t pid = -1;
  std::string detail;  // e.g. "SIGKILL", "SIGSTOP; SIGCONT after 2.00 s", "netem", an error
};

class Injector {
 public:
  explicit Injector(std::vector<Injection> injections);

  // Sets up datagram loss in the current network namespace (call inside the run's own
  // namespace only, before the graph starts). Returns false with a reason when it cannot.
  bool SetUpLoss(std::string* error);

  // Fires what is due at sim time `sim_t`; `pids` maps a process to its current pid (the leader
  // of its process group); `wall_now` in s. Returns a line per action for the run's log.
  std::vector<std::string> Poll(double sim_t, const std::map<std::string, pid_t>& pids,
                                double wall_now);
  // Resumes every stopped process (the run ends; nothing may stay stopped).
  void ResumeAll();

  bool any() const { return !injections_.empty(); }
  const std::vector<InjectionResult>& results() const { return results_; }

 private:
  std::vector<Injection> injections_;
  std::vector<InjectionResult> results_;
  struct Stopped {
    std::size_t index;
    pid_t pid;
    double resume_wall;
    double stop_wall;
  };
  std::vector<Stopped> stopped_;
};

// Adds "injected" (each injection and what happened), "restarts" and "stalls" (per process,
// from events.log, as "name=N,..."), and "restart_count" to a JSON object line `json`
// ("{...}"), as flat values.
std::string AddFaultFields(const std::string& json, const std::vector<InjectionResult>& injected,
                           const std::map<std::string, int>& restarts,
                           const std::map<std::string, int>& stalls);

}  // namespace quadsag::run
