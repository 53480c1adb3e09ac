#include "quadsag/bus/heartbeat.hpp"

#include <time.h>
#include <unistd.h>

#include <cmath>

namespace quadsag::bus {
namespace {

std::string HostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

int64_t WallUtime() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return int64_t{ts.tv_sec} * 1000000 + ts.tv_nsec / 1000;
}

}  // namespace

HeartbeatPublisher::HeartbeatPublisher(Bus& bus, std::string process, double rate_hz)
    : publisher_(bus, kHeartbeatChannel, 4096),
      period_us_(std::llround(1e6 / std::max(0.01, rate_hz))) {
  msg_.process = std::move(process);
  msg_.host = HostName();
  msg_.pid = static_cast<int32_t>(getpid());
  msg_.state = heartbeat_t::STARTING;
  source_id_ = bus.auth().source();
  TrackCounter("bus.source_id", &source_id_);
}

void HeartbeatPublisher::Track(const CountedChannel& channel) {
  static constexpr const char* kSuffixes[] = {"messages",    "rejected",        "decode_errors",
                                              "send_errors", "unauthenticated", "replayed",
                                              "publishers",  "restart_drops"};
  channels_.push_back({&channel, msg_.num_counters});
  for (const char* s : kSuffixes) {
    msg_.counter_names.push_back(channel.channel() + "." + s);
    msg_.counter_values.push_back(0);
    ++msg_.num_counters;
  }
}

void HeartbeatPublisher::TrackCounter(const std::string& name, const int64_t* value) {
  counters_.emplace_back(msg_.num_counters, value);
  msg_.counter_names.push_back(name);
  msg_.counter_values.push_back(0);
  ++msg_.num_counters;
}

void HeartbeatPublisher::SetState(int8_t state, const std::string& detail) {
  msg_.state = state;
  if (msg_.detail != detail) msg_.detail = detail;
}

void HeartbeatPublisher::Fill(int64_t robot_utime) {
  msg_.utime = robot_utime;
  msg_.wall_utime = WallUtime();
  for (const auto& e : channels_) {
    const ChannelCounters& c = e.channel->counters();
    msg_.counter_values[e.first_index + 0] = static_cast<int64_t>(c.messages);
    msg_.counter_values[e.first_index + 1] = static_cast<int64_t>(c.rejected);
    msg_.counter_values[e.first_index + 2] = static_cast<int64_t>(c.decode_errors);
    msg_.counter_values[e.first_index + 3] = static_cast<int64_t>(c.send_errors);
    msg_.counter_values[e.first_index + 4] = static_cast<int64_t>(c.unauthenticated);
    msg_.counter_values[e.first_index + 5] = static_cast<int64_t>(c.replayed);
    msg_.counter_values[e.first_index + 6] = static_cast<int64_t>(c.publishers);
    msg_.counter_values[e.first_index + 7] = static_cast<int64_t>(c.restart_drops);
  }
  for (const auto& [index, value] : counters_) msg_.counter_values[index] = *value;
  if (loop_ != nullptr) {
    const LoopStatsSnapshot s = loop_->Snapshot();
    msg_.ticks = s.ticks;
    msg_.overruns = s.overruns;
    msg_.period_mean_us = s.period_mean_us;
    msg_.period_max_us = s.period_max_us;
    msg_.compute_mean_us = s.compute_mean_us;
    msg_.compute_p99_us = s.compute_p99_us;
    msg_.compute_max_us = s.compute_max_us;
  }
}

bool HeartbeatPublisher::Update(int64_t robot_utime, bool force) {
  const int64_t now = WallClockRate::NowMonotonicUs();
  if (!force && last_publish_us_ != 0 && now - last_publish_us_ < period_us_) return false;
  last_publish_us_ = now;
  Fill(robot_utime);
  return publisher_.Publish(msg_);
}

}  // namespace quadsag::bus
