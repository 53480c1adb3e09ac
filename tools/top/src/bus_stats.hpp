// Statistics behind `quadsag_top`: per-channel rates over a sliding window, per-process
// heartbeat summaries, and the text table. No I/O and no clock: callers pass the times in.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace quadsag::top {

struct ChannelSnapshot {
  std::string channel;
  std::string type_name;
  double rate_hz = 0.0;          // messages per second over the window
  double kilobytes_per_s = 0.0;  // 1 kB = 1000 bytes
  double age_s = 0.0;            // since the last message
  int64_t total_messages = 0;    // since the monitor started
};

class ChannelStatistics {
 public:
  // `start_us`: when the monitor started listening. Until a whole window has passed, rates are
  // over the time since then, so the first frames are not biased low.
  ChannelStatistics(double window_s, int64_t start_us);

  void OnMessage(const std::string& channel, const std::string& type_name, size_t bytes,
                 int64_t now_us);
  // Drops samples older than the window and returns every channel ever seen, sorted by name.
  std::vector<ChannelSnapshot> Snapshot(int64_t now_us);

 private:
  struct Sample {
    int64_t utime;
    size_t bytes;
  };
  struct Channel {
    std::string type_name;
    std::deque<Sample> window;
    size_t window_bytes = 0;
    int64_t last_us = 0;
    int64_t total = 0;
  };
  void Prune(Channel& channel, int64_t now_us) const;

  int64_t window_us_;
  int64_t start_us_;
  std::map<std::string, Channel> channels_;
};

// What a HEARTBEAT says, plus when it arrived (monitor clock).
struct ProcessStatus {
  std::string process;
  std::string host;
  int32_t pid = 0;
  int state = 0;
  std::string detail;
  int64_t ticks = 0;
  int64_t overruns = 0;
  double period_mean_us = 0;
  double period_max_us = 0;
  double compute_mean_us = 0;
  double compute_p99_us = 0;
  double compute_max_us = 0;
  std::vector<std::pair<std::string, int64_t>> counters;
  int64_t received_us = 0;
};

// The latest heartbeat of every process, keyed by process name and host (a restarted process
// replaces its old entry).
class ProcessTable {
 public:
  void Update(ProcessStatus status);
  // Sorted by process name, then host.
  std::vector<ProcessStatus> Rows() const;
  int64_t rejected() const { return rejected_; }
  void CountRejected() { ++rejected_; }

 private:
  std::map<std::pair<std::string, std::string>, ProcessStatus> processes_;
  int64_t rejected_ = 0;
};

// heartbeat_t.state as text ("RUNNING"), "STATE<n>" for unknown values.
std::string StateName(int state);

struct RenderOptions {
  bool color = false;          // ANSI colours for stale ages and bad states
  double stale_after_s = 2.0;  // ages above this are highlighted
};

// The channel and process tables as text.
std::string RenderTables(const std::vector<ChannelSnapshot>& channels,
                         const std::vector<ProcessStatus>& processes, int64_t now_us,
                         int64_t undecodable_heartbeats, const RenderOptions& options);

}  // namespace quadsag::top
