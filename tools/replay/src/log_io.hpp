// Reading and writing lcm-logger logs for replay: whole-file checks that turn LCM's silent
// end-of-file on garbage into a specific error.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace quadsag::replay {

// One log event, owned.
struct LogMessage {
  int64_t timestamp = 0;  // the logger's receive time, us
  int64_t event_number = 0;
  std::string channel;
  std::vector<uint8_t> data;
};

// Calls `visit` for every event of the log, in order. Returns false with *error when the file
// is missing, is no LCM log, or ends in the middle of an event (the events before are visited).
// `visit` returns false to stop early (not an error).
bool ForEachLogEvent(
    const std::string& path,
    const std::function<bool(int64_t timestamp, int64_t event_number, const std::string& channel,
                             const uint8_t* data, int32_t size)>& visit,
    std::string* error);

// Writes `messages` as a new log at `path` (replaced atomically: written next to it, renamed).
bool WriteLog(const std::string& path, const std::vector<LogMessage>& messages, std::string* error);

// The utime of an encoded message whose first field is `int64_t utime` (every QuadSAG type);
// false if shorter than fingerprint + utime.
bool PeekUtime(const uint8_t* data, std::size_t size, int64_t* utime);

}  // namespace quadsag::replay
