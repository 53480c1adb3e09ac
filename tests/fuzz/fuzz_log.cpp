// The LCM log reader of replay and the log tools (tools/replay/src/log_io.cpp over lcm's
// LogFile) on arbitrary bytes: the input is written to a file, as the reader only takes a path.
// Every event read is judged as the bus would (the schema check of its type, if known).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "log_io.hpp"
#include "quadsag/bus/wire.hpp"

namespace {

// One file per fuzzing process, removed at exit.
struct TempLog {
  std::string path;
  TempLog() {
    const char* dir = std::getenv("TMPDIR");
    path = std::string(dir != nullptr ? dir : "/tmp") + "/quadsag_fuzz_log_" +
           std::to_string(getpid()) + ".lcmlog";
  }
  ~TempLog() { std::remove(path.c_str()); }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const TempLog file;
  FILE* f = std::fopen(file.path.c_str(), "wb");
  if (f == nullptr) return 0;
  const bool written = std::fwrite(data, 1, size, f) == size;
  std::fclose(f);
  if (!written) return 0;
  std::string error;
  const bool ok = quadsag::replay::ForEachLogEvent(
      file.path,
      [](int64_t, int64_t, const std::string&, const uint8_t* bytes, int32_t n) {
        int64_t utime = 0;
        quadsag::replay::PeekUtime(bytes, static_cast<size_t>(n), &utime);
        uint64_t hash = 0;
        for (int i = 0; i < 8 && i < n; ++i) hash = (hash << 8) | bytes[i];
        const int type = quadsag::bus::WireTypeIndex(static_cast<int64_t>(hash));
        std::string why;
        if (type >= 0) quadsag::bus::CheckWire(type, bytes, static_cast<size_t>(n), &why);
        return true;
      },
      &error);
  if (!ok && error.empty()) __builtin_trap();
  return 0;
}
