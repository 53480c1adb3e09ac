#pragma once
// Fault injection for `quadsag_run run --inject SPEC` (repeatable):
//   kill:PROC@T      SIGKILL to the process group of PROC when sim time reaches T s
//   stop:PROC@T+D    SIGSTOP at sim time T, SIGCONT D s of wall time later
//   loss:P           P % of the datagrams received in the run's namespace are dropped (tc netem
//                    on lo where the kernel has sch_netem, else an nftables input rule)
//   garbage:CH@HZ    malformed datagrams of CH's type on CH, HZ per s of wall time, the whole run:
//                    truncated, wrong fingerprint, random bytes, bad string lengths and array
//                    counts, NaN and 1e300 in every field (quadsag/bus/malformed.hpp)
//   forge:CH@HZ      valid-looking messages of CH's type on CH (a sample message stamped with the
//                    current sim time): what only an authenticated bus can refuse
//   clock:CH@T[,DT]  at sim time T one valid message on CH stamped DT s from the sim time
//                    (default +1000: a future stamp; negative: a past one)
//   estop:T[+D]      ESTOP ENGAGE at sim time T; with +D, RESET D s of sim time later (the
//                    driver answers RELEASED and the mission starts over)
// The injector fires on the sim time the runner sees on SIM_TRUTH and signals the pids the
// launcher's events.log names; what it did is reported in the run's JSON line.
#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace quadsag::run {

struct Injection {
  enum class Kind { kKill, kStop, kLoss, kGarbage, kForge, kClock, kEstop };
  Kind kind = Kind::kKill;
  std::string spec;        // as given
  std::string process;     // kill, stop
  std::string channel;     // garbage, forge, clock
  double t = 0;            // s of sim time: kill, stop, clock
  double duration = 0;     // s of wall time: stop; s of sim time: estop (0: no reset)
  double percent = 0;      // loss
  double rate_hz = 0;      // garbage, forge
  double offset_s = 1000;  // clock: the stamp's distance from the sim time
};

// The channels garbage, forge and clock can be sent on (every bus channel with a known type).
std::vector<std::string> InjectableChannels();

// Datagrams for the bus injections: a valid message of `channel`'s type stamped `utime`, and the
// malformed versions of it. Empty for an unknown channel.
std::vector<uint8_t> ValidDatagram(const std::string& channel, int64_t utime);
std::vector<std::vector<uint8_t>> MalformedDatagrams(const std::string& channel);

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
  // Sends one datagram on the run's bus (garbage, forge, clock).
  using Publish = std::function<void(const std::string& channel, const std::vector<uint8_t>&)>;
  explicit Injector(std::vector<Injection> injections, Publish publish = {});
  // The E-stop injection is the operator's, not an attacker's: on a keyed bus the runner signs
  // what goes through this (garbage, forge and clock never do). Default: `publish`.
  void SetOperatorPublish(Publish publish) { operator_publish_ = std::move(publish); }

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
  const std::vector<Injection>& injections() const { return injections_; }
  const std::vector<InjectionResult>& results() const { return results_; }

 private:
  std::vector<Injection> injections_;
  std::vector<InjectionResult> results_;
  Publish publish_;
  Publish operator_publish_;
  // Per injection: datagrams sent, the malformed list (garbage) and when sending began (wall).
  struct Stream {
    long sent = 0;
    long skipped = 0;             // fell behind by more than a burst: not sent later
    double next_reset_wall = -1;  // estop: RESET is sent every 0.2 s (wall) for 1 s
    int resets = 0;
    double start_wall = -1;
    std::vector<std::vector<uint8_t>> datagrams;
  };
  std::vector<Stream> streams_;
  void PollBus(std::size_t k, double sim_t, double wall_now, std::vector<std::string>* lines);
  void PollEstop(std::size_t k, double sim_t, double wall_now, std::vector<std::string>* lines);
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
                           const std::map<std::string, int>& stalls, const std::string& drops = "");

// The latest heartbeat counters of each process (name -> counter -> value).
using ProcessCounters = std::map<std::string, std::map<std::string, int64_t>>;

// What the receivers dropped on the channels garbage, forge and clock sent on, from their
// heartbeats' "<CHANNEL>.decode_errors" and "<CHANNEL>.rejected" counters, e.g.
// "DETECTIONS: grasp_generator 120 decode errors + 31 rejected, supervisor 118 + 33". Empty when
// no injection sends on the bus.
std::string DescribeDrops(const std::vector<Injection>& injections,
                          const ProcessCounters& counters);

}  // namespace quadsag::run
