// The log reader on hostile files (issue 17, found by tests/fuzz fuzz_log).
#include "log_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace quadsag::replay {
namespace {

std::string TempPath(const char* name) {
  return ::testing::TempDir() + "/log_io_test_" + std::to_string(getpid()) + "_" + name;
}

void Append(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::app);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

// An event header (magic, event number, timestamp, lengths) claiming `data_length` bytes.
std::vector<uint8_t> Header(int32_t channel_length, int32_t data_length) {
  std::vector<uint8_t> h = {0xED, 0xA1, 0xDA, 0x01};
  for (int i = 0; i < 16; ++i) h.push_back(0);
  for (const int32_t v : {channel_length, data_length})
    for (int s = 24; s >= 0; s -= 8)
      h.push_back(static_cast<uint8_t>(static_cast<uint32_t>(v) >> s));
  return h;
}

int Visit(const std::string& path, std::string* error) {
  int events = 0;
  const bool ok = ForEachLogEvent(
      path,
      [&](int64_t, int64_t, const std::string&, const uint8_t*, int32_t) {
        ++events;
        return true;
      },
      error);
  return ok ? events : -1 - events;
}

// An event claiming 2,067,764,609 data bytes in a file of a few hundred: LCM allocated them
// before reading (over 10 s per file under ASan); the claim is now refused from the header,
// after the good events before it.
TEST(LogIo, AnEventClaimingMoreThanTheFileHoldsIsCorruptNotAllocated) {
  const std::string path = TempPath("huge.lcmlog");
  std::remove(path.c_str());
  std::string error;
  ASSERT_TRUE(WriteLog(path, {{1000, 0, "A", {1, 2, 3}}, {2000, 0, "B", {4}}}, &error)) << error;
  ASSERT_EQ(Visit(path, &error), 2) << error;
  std::vector<uint8_t> huge = Header(20, 2067764609);
  huge.resize(huge.size() + 40, 'x');
  Append(path, huge);
  EXPECT_EQ(Visit(path, &error), -1 - 2);
  EXPECT_NE(error.find("cut off or corrupt after event 2"), std::string::npos) << error;
  std::remove(path.c_str());
}

// tests/fuzz/corpus/log/timeout-lcm-claims-2gb.lcmlog (fuzz_log): 569 bytes whose first
// magic, at offset 7 after garbage, claims 2,067,764,609 bytes. Where LCM will look for the
// event (past the garbage) is where the claim is checked.
TEST(LogIo, AClaimBehindGarbageIsCheckedToo) {
  const std::string path = TempPath("garbage_huge.lcmlog");
  std::remove(path.c_str());
  Append(path, {0xED, 0x2A, 0xDA, 0x01, 0x00, 0x00, 0x00});
  std::vector<uint8_t> huge = Header(20, 2067764609);
  huge.resize(huge.size() + 500, 'x');
  Append(path, huge);
  std::string error;
  EXPECT_EQ(Visit(path, &error), -1);
  EXPECT_NE(error.find("not an LCM log"), std::string::npos) << error;
  std::remove(path.c_str());
}

TEST(LogIo, NegativeLengthsInAHeaderAreCorrupt) {
  const std::string path = TempPath("negative.lcmlog");
  std::remove(path.c_str());
  std::vector<uint8_t> bad = Header(-1, 4);
  bad.resize(bad.size() + 16, 'x');
  Append(path, bad);
  std::string error;
  EXPECT_LT(Visit(path, &error), 0);
  EXPECT_FALSE(error.empty());
  std::remove(path.c_str());
}

}  // namespace
}  // namespace quadsag::replay
