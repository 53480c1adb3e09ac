#include "bus_stats.hpp"

#include <algorithm>
#include <cstdio>

namespace quadsag::top {

ChannelStatistics::ChannelStatistics(double window_s, int64_t start_us)
    : window_us_(static_cast<int64_t>(window_s * 1e6)), start_us_(start_us) {}

void ChannelStatistics::OnMessage(const std::string& channel, const std::string& type_name,
                                  size_t bytes, int64_t now_us) {
  Channel& entry = channels_[channel];
  entry.type_name = type_name;
  entry.window.push_back({now_us, bytes});
  entry.window_bytes += bytes;
  entry.last_us = now_us;
  ++entry.total;
  Prune(entry, now_us);  // keeps memory bounded between snapshots
}

void ChannelStatistics::Prune(Channel& channel, int64_t now_us) const {
  while (!channel.window.empty() && channel.window.front().utime <= now_us - window_us_) {
    channel.window_bytes -= channel.window.front().bytes;
    channel.window.pop_front();
  }
}

std::vector<ChannelSnapshot> ChannelStatistics::Snapshot(int64_t now_us) {
  const int64_t span_us = std::min(window_us_, now_us - start_us_);
  const double span_s = static_cast<double>(span_us) * 1e-6;
  std::vector<ChannelSnapshot> rows;
  rows.reserve(channels_.size());
  for (auto& [name, channel] : channels_) {
    Prune(channel, now_us);
    ChannelSnapshot row;
    row.channel = name;
    row.type_name = channel.type_name;
    if (span_s > 0) {
      row.rate_hz = static_cast<double>(channel.window.size()) / span_s;
      row.kilobytes_per_s = static_cast<double>(channel.window_bytes) / 1000.0 / span_s;
    }
    row.age_s = static_cast<double>(now_us - channel.last_us) * 1e-6;
    row.total_messages = channel.total;
    rows.push_back(std::move(row));
  }
  return rows;
}

void ProcessTable::Update(ProcessStatus status) {
  auto key = std::make_pair(status.process, status.host);
  processes_[std::move(key)] = std::move(status);
}

std::vector<ProcessStatus> ProcessTable::Rows() const {
  std::vector<ProcessStatus> rows;
  for (const auto& [key, status] : processes_) rows.push_back(status);
  return rows;
}

std::string StateName(int state) {
  switch (state) {
    case 0:
      return "STARTING";
    case 1:
      return "RUNNING";
    case 2:
      return "DEGRADED";
    case 3:
      return "FAULT";
    case 4:
      return "STOPPING";
    default:
      return "STATE" + std::to_string(state);
  }
}

namespace {

constexpr char kRed[] = "\x1b[31m";
constexpr char kYellow[] = "\x1b[33m";
constexpr char kBold[] = "\x1b[1m";
constexpr char kReset[] = "\x1b[0m";

std::string Format(const char* format, auto... values) {
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer), format, values...);
  return buffer;
}

std::string Clip(const std::string& text, size_t width) {
  if (text.size() <= width) return text;
  return text.substr(0, width - 3) + "...";
}

std::string Age(double age_s) {
  return age_s < 10.0 ? Format("%.2fs", age_s) : Format("%.0fs", age_s);
}

}  // namespace

std::string RenderTables(const std::vector<ChannelSnapshot>& channels,
                         const std::vector<ProcessStatus>& processes, int64_t now_us,
                         int64_t undecodable_heartbeats, const RenderOptions& options) {
  const auto paint = [&](const char* code, const std::string& text) {
    return options.color ? std::string(code) + text + kReset : text;
  };
  size_t channel_width = 7;
  size_t type_width = 4;
  for (const ChannelSnapshot& row : channels) {
    channel_width = std::max(channel_width, row.channel.size());
    type_width = std::max(type_width, row.type_name.size());
  }
  const int cw = static_cast<int>(channel_width);
  const int tw = static_cast<int>(type_width);
  std::string out = paint(kBold, Format("%-*s %-*s %10s %10s %8s %10s", cw, "CHANNEL", tw, "TYPE",
                                        "HZ", "KB/S", "AGE", "MSGS")) +
                    "\n";
  for (const ChannelSnapshot& row : channels) {
    std::string age = Format("%8s", Age(row.age_s).c_str());
    if (row.age_s > options.stale_after_s) age = paint(kRed, age);
    out += Format("%-*s %-*s %10.1f %10.2f ", cw, row.channel.c_str(), tw, row.type_name.c_str(),
                  row.rate_hz, row.kilobytes_per_s) +
           age + Format(" %10lld\n", static_cast<long long>(row.total_messages));
  }
  if (channels.empty()) out += "(no messages yet)\n";

  out += "\n";
  size_t process_width = 7;
  for (const ProcessStatus& p : processes)
    process_width = std::max(process_width, p.process.size());
  const int pw = static_cast<int>(process_width);
  out += paint(kBold, Format("%-*s %7s %-8s %7s %19s %26s %8s  %s", pw, "PROCESS", "PID", "STATE",
                             "AGE", "PERIOD us mean/max", "COMPUTE us mean/p99/max", "OVERRUNS",
                             "COUNTERS / DETAIL")) +
         "\n";
  for (const ProcessStatus& p : processes) {
    const double age_s = static_cast<double>(now_us - p.received_us) * 1e-6;
    std::string state = Format("%-8s", StateName(p.state).c_str());
    if (p.state == 2) state = paint(kYellow, state);
    if (p.state == 3) state = paint(kRed, state);
    std::string age = Format("%7s", Age(age_s).c_str());
    if (age_s > options.stale_after_s) age = paint(kRed, age);
    std::string counters;
    for (const auto& [name, value] : p.counters) {
      counters += (counters.empty() ? "" : " ") + name + "=" + std::to_string(value);
    }
    std::string notes = Clip(counters, 60);
    if (!p.detail.empty()) notes += (notes.empty() ? "" : " | ") + Clip(p.detail, 60);
    out += Format("%-*s %7d ", pw, p.process.c_str(), p.pid) + state + " " + age +
           Format(" %9.0f/%9.0f %8.0f/%8.0f/%8.0f %8lld  ", p.period_mean_us, p.period_max_us,
                  p.compute_mean_us, p.compute_p99_us, p.compute_max_us,
                  static_cast<long long>(p.overruns)) +
           notes + "\n";
  }
  if (processes.empty()) out += "(no HEARTBEAT yet)\n";
  if (undecodable_heartbeats > 0) {
    out += Format("%lld heartbeats could not be decoded\n",
                  static_cast<long long>(undecodable_heartbeats));
  }
  return out;
}

}  // namespace quadsag::top
