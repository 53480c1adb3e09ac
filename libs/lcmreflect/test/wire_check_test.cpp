// WireChecker: malformed bytes (negative or huge counts, bad string lengths, truncation, wrong
// fingerprints, deep nesting) are refused before a decoder sees them, and whatever it accepts
// decodes with lcm-gen's decoder without an exception.
#include "quadsag/lcmreflect/wire_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "lcmreflect_test/node_t.hpp"
#include "lcmreflect_test/tricky_t.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/heartbeat_t.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/testing/allocation_counter.hpp"

namespace quadsag::lcmreflect {
namespace {

TypeRegistry LoadTypes() {
  TypeRegistry registry;
  registry.AddDirectory(LCMREFLECT_TEST_LCM_DIR);
  registry.AddDirectory(std::string(QUADSAG_SOURCE_DIR) + "/lcmtypes");
  registry.Finalize();
  return registry;
}

template <class Msg>
std::vector<uint8_t> Encode(const Msg& m) {
  std::vector<uint8_t> out(static_cast<size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(out.data(), 0, static_cast<int>(out.size())), static_cast<int>(out.size()));
  return out;
}

void PutInt32(std::vector<uint8_t>& bytes, size_t offset, int32_t value) {
  const auto u = static_cast<uint32_t>(value);
  for (int i = 0; i < 4; ++i) bytes.at(offset + i) = static_cast<uint8_t>(u >> (24 - 8 * i));
}

lcmreflect_test::tricky_t Tricky(int rows, int cols) {
  lcmreflect_test::tricky_t m{};
  m.text = "ab";
  m.rows = rows;
  m.cols = static_cast<int16_t>(cols);
  m.m.assign(rows, std::vector<double>(cols, 1.5));
  m.mixed.assign(rows, std::vector<int64_t>(2, 7));
  m.names.assign(cols, "name");
  m.blob.assign(rows, std::vector<uint8_t>(cols, 9));
  m.dyn_leaves.resize(rows);
  m.small_count = 2;
  m.empty_ok = {1, 2};
  return m;
}
// Offsets in an encoded Tricky(): fingerprint 8, i8 1, i16 2, i32 4, i64 8, f 4, d 8, flag 1,
// one_byte 1, text 4 + 3 ("ab" and its NUL), then rows (int32) and cols (int16).
constexpr size_t kTextLength = 37;
constexpr size_t kRows = 44;

quadsag::detections_t Detections(int n) {
  quadsag::detections_t m{};
  m.target_class = "bottle";
  m.num_detections = n;
  m.detections.resize(static_cast<size_t>(n));
  for (auto& d : m.detections) d.class_name = "bottle";
  return m;
}
// fingerprint 8, utime 8, frame_id 8, image_width 4, image_height 4, target_class 4 + 7.
constexpr size_t kNumDetections = 43;

class WireCheckTest : public ::testing::Test {
 protected:
  WireCheckTest() : registry_(LoadTypes()), checker_(registry_, Limits()) {}
  static WireLimits Limits() {
    WireLimits limits;
    limits.array_elements["quadsag.detections_t.detections"] = 1024;
    limits.string_bytes["quadsag.detection_t.class_name"] = 256;
    return limits;
  }
  int Type(const char* name) {
    const int index = checker_.FindType(name);
    EXPECT_GE(index, 0) << name;
    return index;
  }
  std::string Why(const char* type, const std::vector<uint8_t>& bytes) {
    std::string why;
    EXPECT_FALSE(checker_.Check(Type(type), bytes.data(), bytes.size(), &why));
    return why;
  }
  TypeRegistry registry_;
  WireChecker checker_;
};

TEST_F(WireCheckTest, GoodMessagesPassWithoutAllocating) {
  const auto tricky = Encode(Tricky(3, 2));
  const auto empty = Encode(Tricky(0, 0));
  const auto detections = Encode(Detections(5));
  const auto state = Encode(quadsag::robot_state_t{});
  const int t = Type("lcmreflect_test.tricky_t");
  const int d = Type("quadsag.detections_t");
  const int r = Type("quadsag.robot_state_t");
  const int64_t before = quadsag::testing::AllocationCount();
  std::string why;
  EXPECT_TRUE(checker_.Check(t, tricky.data(), tricky.size(), &why)) << why;
  EXPECT_TRUE(checker_.Check(t, empty.data(), empty.size(), &why)) << why;
  EXPECT_TRUE(checker_.Check(d, detections.data(), detections.size(), &why)) << why;
  EXPECT_TRUE(checker_.Check(r, state.data(), state.size(), &why)) << why;
  EXPECT_EQ(quadsag::testing::AllocationCount() - before, 0);
  // LCM tolerates trailing bytes; so does the check.
  auto longer = tricky;
  longer.resize(longer.size() + 10);
  EXPECT_TRUE(checker_.Check(t, longer.data(), longer.size(), &why)) << why;
}

TEST_F(WireCheckTest, EveryTruncationFails) {
  const auto bytes = Encode(Tricky(3, 2));
  const int t = Type("lcmreflect_test.tricky_t");
  for (size_t n = 0; n < bytes.size(); ++n) {
    std::string why;
    EXPECT_FALSE(checker_.Check(t, bytes.data(), n, &why)) << n;
    EXPECT_TRUE(why.find("truncated") != std::string::npos ||
                why.find("shorter than the 8-byte fingerprint") != std::string::npos ||
                why.find("bytes left") != std::string::npos)
        << n << ": " << why;
  }
  EXPECT_EQ(
      Why("lcmreflect_test.tricky_t", std::vector<uint8_t>(bytes.begin(), bytes.begin() + 41)),
      "truncated: lcmreflect_test.tricky_t.text needs 3 bytes at offset 41, 0 left");
}

TEST_F(WireCheckTest, WrongFingerprintNamesWhatItIs) {
  const auto state = Encode(quadsag::robot_state_t{});
  EXPECT_EQ(Why("quadsag.detections_t", state).substr(0, 12), "fingerprint ");
  EXPECT_NE(Why("quadsag.detections_t", state).find(": a quadsag.robot_state_t"),
            std::string::npos);
}

TEST_F(WireCheckTest, CountsNegativeOverTheLimitOrBeyondTheBytesFail) {
  auto bytes = Encode(Tricky(3, 2));
  PutInt32(bytes, kRows, -1);
  EXPECT_EQ(Why("lcmreflect_test.tricky_t", bytes),
            "lcmreflect_test.tricky_t.m: count -1 is negative");
  PutInt32(bytes, kRows, 1 << 20);  // 1 Mi rows of 2 columns: over the default limit of 64 Ki
  EXPECT_EQ(Why("lcmreflect_test.tricky_t", bytes),
            "lcmreflect_test.tricky_t.m: count 1048576 exceeds the limit 65536");
  PutInt32(bytes, kRows, 1000);  // within the limit, but 16 kB of doubles are not there
  EXPECT_NE(Why("lcmreflect_test.tricky_t", bytes)
                .find("lcmreflect_test.tricky_t.m: count 2000 needs at least 8 bytes each, only "),
            std::string::npos);

  // The DETECTIONS claiming 20,000,000 detections: refused by the type's limit, and a
  // count under the limit by the bytes the datagram holds (61 at least per detection).
  auto det = Encode(Detections(2));
  PutInt32(det, kNumDetections, 20000000);
  EXPECT_EQ(Why("quadsag.detections_t", det),
            "quadsag.detections_t.detections: count 20000000 exceeds the limit 1024");
  PutInt32(det, kNumDetections, 1000);
  EXPECT_NE(Why("quadsag.detections_t", det).find("count 1000 needs at least 61 bytes each"),
            std::string::npos);
  // A count of zero with leftover data is fine (trailing bytes).
  PutInt32(det, kNumDetections, 0);
  std::string why;
  EXPECT_TRUE(checker_.Check(Type("quadsag.detections_t"), det.data(), det.size(), &why)) << why;
  // No allocation to refuse it, without a message.
  PutInt32(det, kNumDetections, 20000000);
  const int type = Type("quadsag.detections_t");
  const int64_t before = quadsag::testing::AllocationCount();
  EXPECT_FALSE(checker_.Check(type, det.data(), det.size(), nullptr));
  EXPECT_EQ(quadsag::testing::AllocationCount() - before, 0);
}

TEST_F(WireCheckTest, OuterDimensionOfAnEmptyInnerOneIsStillBounded) {
  // m[rows][cols] with cols = 0 holds no bytes, but a decoder still makes `rows` vectors.
  auto bytes = Encode(Tricky(0, 0));
  PutInt32(bytes, kRows, 2000000000);
  EXPECT_EQ(Why("lcmreflect_test.tricky_t", bytes),
            "lcmreflect_test.tricky_t.m: count 2000000000 exceeds the limit 65536");
}

TEST_F(WireCheckTest, StringLengthsOutsideOneToTheLimitFail) {
  auto bytes = Encode(Tricky(1, 1));
  for (const int32_t length : {-5, 0, 1 << 30}) {
    PutInt32(bytes, kTextLength, length);
    EXPECT_EQ(Why("lcmreflect_test.tricky_t", bytes),
              "lcmreflect_test.tricky_t.text: string length " + std::to_string(length) +
                  " is outside 1..65536 (it counts the terminating NUL)");
  }
  PutInt32(bytes, kTextLength, 40000);  // within the limit, beyond the buffer
  EXPECT_NE(Why("lcmreflect_test.tricky_t", bytes).find("truncated: lcmreflect_test.tricky_t.text"),
            std::string::npos);
  // A member's own limit.
  quadsag::detections_t det = Detections(1);
  det.detections[0].class_name = std::string(300, 'x');
  EXPECT_EQ(Why("quadsag.detections_t", Encode(det)),
            "quadsag.detection_t.class_name: string length 301 is outside 1..256 (it counts the "
            "terminating NUL)");
}

// Found by tests/fuzz (fuzz_messages, corpus/messages/crash-heartbeat-nul-in-string): a heartbeat
// whose process name held a NUL passed the check and decoded, but lcm-gen's encoder writes only
// up to the first NUL, so the message could not be encoded again (Publisher: "encode failed").
TEST_F(WireCheckTest, StringsWithANulInsideOrNoneAtTheEndFail) {
  auto bytes = Encode(Tricky(1, 1));  // text "ab": length 3 at kTextLength, bytes 'a' 'b' NUL
  ASSERT_TRUE(
      checker_.Check(Type("lcmreflect_test.tricky_t"), bytes.data(), bytes.size(), nullptr));
  auto inside = bytes;
  inside.at(kTextLength + 4) = 0;  // "\0b"
  EXPECT_EQ(Why("lcmreflect_test.tricky_t", inside),
            "lcmreflect_test.tricky_t.text: string of length 3 does not end with its only NUL "
            "(LCM strings hold no NUL byte)");
  auto unterminated = bytes;
  unterminated.at(kTextLength + 6) = 'c';  // "abc" without its NUL
  EXPECT_EQ(Why("lcmreflect_test.tricky_t", unterminated),
            "lcmreflect_test.tricky_t.text: string of length 3 does not end with its only NUL "
            "(LCM strings hold no NUL byte)");
  // The same in a string array, in the fuzzer's own type.
  quadsag::heartbeat_t hb{};
  hb.process = "trunk_controller";
  hb.num_counters = 1;
  hb.counter_names = {"ROBOT_STATE.rejected"};
  hb.counter_values = {2};
  auto hb_bytes = Encode(hb);
  ASSERT_TRUE(
      checker_.Check(Type("quadsag.heartbeat_t"), hb_bytes.data(), hb_bytes.size(), nullptr));
  const auto at = std::search(hb_bytes.begin(), hb_bytes.end(), hb.counter_names[0].begin(),
                              hb.counter_names[0].end());
  ASSERT_NE(at, hb_bytes.end());
  *(at + 5) = 0;  // "ROBOT\0STATE.rejected"
  EXPECT_NE(Why("quadsag.heartbeat_t", hb_bytes).find("quadsag.heartbeat_t.counter_names: string"),
            std::string::npos);
}

TEST_F(WireCheckTest, RecursionDeeperThanTheLimitFails) {
  const auto chain = [](int depth) {
    lcmreflect_test::node_t root{};
    root.label = "n";
    lcmreflect_test::node_t* node = &root;
    for (int i = 0; i < depth; ++i) {
      node->num_children = 1;
      node->children.resize(1);
      node = &node->children[0];
      node->label = "n";
    }
    return root;
  };
  std::string why;
  const auto ok = Encode(chain(20));
  EXPECT_TRUE(checker_.Check(Type("lcmreflect_test.node_t"), ok.data(), ok.size(), &why)) << why;
  EXPECT_EQ(Why("lcmreflect_test.node_t", Encode(chain(40))),
            "lcmreflect_test.node_t.children: nested more than 32 levels deep");
}

TEST_F(WireCheckTest, LimitsMustNameRealMembers) {
  WireLimits limits;
  limits.array_elements["quadsag.detections_t.no_such_member"] = 4;
  EXPECT_THROW(WireChecker(registry_, limits), std::invalid_argument);
  limits = {};
  limits.array_elements["quadsag.detections_t.target_class"] = 4;  // a string, not an array
  EXPECT_THROW(WireChecker(registry_, limits), std::invalid_argument);
  limits = {};
  limits.string_bytes["quadsag.detections_t.num_detections"] = 4;
  EXPECT_THROW(WireChecker(registry_, limits), std::invalid_argument);
}

// What the check accepts, lcm-gen's decoder decodes without throwing: random corruptions of
// counts, lengths and bytes. Rejected inputs never reach the decoder (they could allocate GBs).
template <class Msg>
void FuzzAgainstGeneratedDecoder(const WireChecker& checker, const Msg& sample, int rounds,
                                 uint32_t seed) {
  const int type = checker.FindType(static_cast<uint64_t>(Msg::getHash()));
  ASSERT_GE(type, 0);
  const auto good = Encode(sample);
  std::mt19937 rng(seed);
  const int32_t specials[] = {-1, 0, 1, 2, 255, 1 << 16, 20000000, INT32_MAX, INT32_MIN};
  int accepted = 0, rejected = 0;
  for (int round = 0; round < rounds; ++round) {
    auto bytes = good;
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits; ++e) {
      const size_t at = rng() % bytes.size();
      switch (rng() % 4) {
        case 0:
          bytes[at] = static_cast<uint8_t>(rng());
          break;
        case 1:
          if (at + 4 <= bytes.size()) PutInt32(bytes, at, specials[rng() % std::size(specials)]);
          break;
        case 2:
          bytes.resize(at);
          break;
        default:
          if (at >= 8) bytes[at] ^= static_cast<uint8_t>(1u << (rng() % 8));
          break;
      }
      if (bytes.empty()) break;
    }
    if (!checker.Check(type, bytes.data(), bytes.size(), nullptr)) {
      ++rejected;
      continue;
    }
    ++accepted;
    Msg out{};
    try {
      EXPECT_GE(out.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0) << round;
    } catch (const std::exception& e) {
      ADD_FAILURE() << Msg::getTypeName() << " round " << round << ": the check accepted bytes "
                    << "the decoder throws on: " << e.what();
    }
  }
  EXPECT_GT(accepted, rounds / 20) << Msg::getTypeName();
  EXPECT_GT(rejected, rounds / 20) << Msg::getTypeName();
}

TEST_F(WireCheckTest, WhatPassesDecodesWithoutAnException) {
  FuzzAgainstGeneratedDecoder(checker_, Tricky(3, 2), 20000, 1);
  FuzzAgainstGeneratedDecoder(checker_, Detections(4), 20000, 2);
  quadsag::heartbeat_t hb{};
  hb.process = "proc";
  hb.host = "host";
  hb.detail = "";
  hb.num_counters = 3;
  hb.counter_names = {"A.rejected", "B.decode_errors", "C.messages"};
  hb.counter_values = {1, 2, 3};
  FuzzAgainstGeneratedDecoder(checker_, hb, 20000, 3);
}

}  // namespace
}  // namespace quadsag::lcmreflect
