#include "log_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <memory>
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
  // LCM allocates whatever lengths an event header claims before it reads them: a 569-byte file
  // claiming 2 GB of data cost a 2 GB allocation (found by tests/fuzz fuzz_log). The next header
  // (where LCM will find it: the next magic from here) is peeked first; one that claims more
  // than the file holds ends the read as corrupt.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> peek(std::fopen(path.c_str(), "rb"), std::fclose);
  const auto claims_too_much = [&] {
    // Where LCM is, not `consumed`: LCM skips garbage between events.
    const long here = std::ftell(log.getFilePtr());
    if (peek == nullptr || here < 0 || std::fseek(peek.get(), here, SEEK_SET) != 0) return false;
    uint32_t window = 0;
    int64_t at = here;
    for (int c; window != 0xEDA1DA01u && (c = std::fgetc(peek.get())) != EOF; ++at)
      window = (window << 8) | static_cast<uint32_t>(c);
    uint8_t h[24];
    if (window != 0xEDA1DA01u || std::fread(h, 1, sizeof h, peek.get()) != sizeof h)
      return false;  // no further event: LCM reports the end or the cut itself
    const auto be32 = [&](int i) {
      return static_cast<int32_t>((uint32_t{h[i]} << 24) | (uint32_t{h[i + 1]} << 16) |
                                  (uint32_t{h[i + 2]} << 8) | uint32_t{h[i + 3]});
    };
    // After the magic: event number (8), timestamp (8), channel and data lengths.
    const int64_t channel = be32(16), data = be32(20);
    return channel < 0 || data < 0 || 24 + channel + data > file_size - at;
  };
  while (!claims_too_much()) {
    const lcm::LogEvent* e = log.readNextEvent();
    if (e == nullptr) break;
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
