#include "log_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <system_error>

namespace quadsag::replay {

bool ForEachLogEvent(
    const std::string& path,
    const std::function<bool(int64_t, int64_t, const std::string&, const uint8_t*, int32_t)>& visit,
    std::string* error) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    *error = path + ": no such file";
    return false;
  }
  if (std::filesystem::is_directory(path, ec)) {
    *error = path + ": is a folder, not a log file";
    return false;
  }
  const auto file_size = static_cast<int64_t>(std::filesystem::file_size(path, ec));
  lcm::LogFile log(path, "r");
  if (!log.good()) {
    *error = path + ": cannot open the log: " + std::strerror(errno);
    return false;
  }
  int64_t events = 0;
  // Bytes of the events read: magic, event number, timestamp, two lengths, channel, data.
  int64_t consumed = 0;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    ++events;
    consumed += 28 + static_cast<int64_t>(e->channel.size()) + e->datalen;
    if (e->datalen < 0) {
      *error = path + ": event " + std::to_string(events) + " has a negative length";
      return false;
    }
    if (!visit(e->timestamp, e->eventnum, e->channel, static_cast<const uint8_t*>(e->data),
               e->datalen)) {
      return true;
    }
  }
  // LCM stops silently at a cut-off event and skips garbage: compare with the file size.
  if (events == 0 && file_size > 0) {
    *error = path + ": not an LCM log (no event could be read from " + std::to_string(file_size) +
             " bytes)";
    return false;
  }
  if (consumed != file_size) {
    *error = path + ": the log is cut off or corrupt after event " + std::to_string(events) + " (" +
             std::to_string(file_size - consumed) + " of " + std::to_string(file_size) +
             " bytes unreadable)";
    return false;
  }
  return true;
}

bool WriteLog(const std::string& path, const std::vector<LogMessage>& messages,
              std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    lcm::LogFile out(tmp, "w");
    if (!out.good()) {
      *error = tmp + ": cannot write: " + std::strerror(errno);
      return false;
    }
    int64_t number = 0;
    for (const LogMessage& m : messages) {
      lcm::LogEvent e{};
      e.eventnum = number++;
      e.timestamp = m.timestamp;
      e.channel = m.channel;
      e.datalen = static_cast<int32_t>(m.data.size());
      e.data = const_cast<uint8_t*>(m.data.data());  // LCM's API is not const-correct
      if (out.writeEvent(&e) != 0) {
        *error = tmp + ": write failed: " + std::strerror(errno);
        return false;
      }
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    *error = path + ": cannot replace: " + ec.message();
    return false;
  }
  return true;
}

bool PeekUtime(const uint8_t* data, std::size_t size, int64_t* utime) {
  if (size < 16) return false;
  uint64_t v = 0;
  for (int i = 8; i < 16; ++i) v = (v << 8) | data[i];  // LCM is big-endian
  *utime = static_cast<int64_t>(v);
  return true;
}

}  // namespace quadsag::replay
