// Every language feature (multi-dimensional and variable arrays, qualified names, recursion,
// constants, comments) against lcm-gen's own output for test/lcm/*.lcm.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lcmreflect_test/leaf_t.hpp"
#include "lcmreflect_test/node_t.hpp"
#include "lcmreflect_test/tricky_t.hpp"
#include "message_filler.hpp"
#include "quadsag/lcmreflect/decoder.hpp"
#include "quadsag/lcmreflect/type_registry.hpp"

namespace lcmreflect_test {
using quadsag::lcmreflect::test_support::Filler;

void Fill(Filler& f, leaf_t& m) {
  f.V(m.id), f.V(m.v);
}

void Fill(Filler& f, tricky_t& m, int rows, int cols, int small_count) {
  f.V(m.i8), f.V(m.i16), f.V(m.i32), f.V(m.i64), f.V(m.f), f.V(m.d), f.Bool(m.flag);
  f.V(m.one_byte), f.V(m.text), f.Count(m.rows, rows), f.Count(m.cols, cols);
  m.m.resize(rows);
  for (auto& row : m.m) f.V(row, cols);
  f.V(m.grid);
  m.mixed.resize(rows);
  for (auto& row : m.mixed) row.resize(2);
  for (auto& row : m.mixed) f.V(row[0]), f.V(row[1]);
  f.V(m.names, cols);
  // A byte array is one blob for the whole member: fill it as one and split it into rows.
  std::vector<uint8_t> blob;
  f.Bytes(blob, static_cast<size_t>(rows * cols));
  m.blob.assign(rows, std::vector<uint8_t>(cols));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) m.blob[r][c] = blob[r * cols + c];
  }
  f.Bools(m.flags), f.V(m.leaves), f.V(m.dyn_leaves, rows), f.V(m.qualified);
  f.Count(m.small_count, small_count), f.V(m.empty_ok, small_count);
}
void Fill(Filler& f, tricky_t& m) {
  Fill(f, m, 3, 2, 2);
}

void Fill(Filler& f, node_t& m, int depth) {
  f.V(m.label);
  const int children = depth > 0 ? 2 : 0;
  f.Count(m.num_children, children);
  m.children.resize(children);
  for (auto& child : m.children) Fill(f, child, depth - 1);
}

}  // namespace lcmreflect_test

namespace quadsag::lcmreflect {
using test_support::Filler;
namespace {

TypeRegistry LoadTestTypes() {
  TypeRegistry registry;
  EXPECT_EQ(registry.AddDirectory(LCMREFLECT_TEST_LCM_DIR), 3);
  registry.Finalize();
  return registry;
}

TEST(TrickyTypesTest, FingerprintsMatchLcmGen) {
  const TypeRegistry registry = LoadTestTypes();
  const auto fingerprint = [&](const char* name) {
    const StructDef* type = registry.FindByName(name);
    EXPECT_NE(type, nullptr) << name;
    return type == nullptr ? 0 : registry.Fingerprint(*type);
  };
  EXPECT_EQ(fingerprint("lcmreflect_test.leaf_t"),
            static_cast<uint64_t>(lcmreflect_test::leaf_t::getHash()));
  EXPECT_EQ(fingerprint("lcmreflect_test.tricky_t"),
            static_cast<uint64_t>(lcmreflect_test::tricky_t::getHash()));
  EXPECT_EQ(fingerprint("lcmreflect_test.node_t"),
            static_cast<uint64_t>(lcmreflect_test::node_t::getHash()));
  const StructDef* tricky = registry.FindByName("lcmreflect_test.tricky_t");
  ASSERT_NE(tricky, nullptr);
  EXPECT_EQ(tricky->constants.size(), 4u);
}

template <typename Message>
std::vector<uint8_t> Encode(const Message& message) {
  std::vector<uint8_t> buffer(static_cast<size_t>(message.getEncodedSize()));
  EXPECT_EQ(message.encode(buffer.data(), 0, static_cast<int>(buffer.size())),
            static_cast<int>(buffer.size()));
  return buffer;
}

void ExpectMatches(const DecodedMessage& decoded, const Filler& filler) {
  const auto& expected = filler.expected();
  ASSERT_EQ(decoded.fields.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const Field& field = decoded.fields[i];
    ASSERT_EQ(field.kind, expected[i].kind) << field.name;
    EXPECT_EQ(field.integer, expected[i].integer) << field.name;
    EXPECT_EQ(field.real, expected[i].real) << field.name;
    EXPECT_EQ(field.text, expected[i].text) << field.name;
  }
}

std::vector<std::string> Names(const DecodedMessage& decoded) {
  std::vector<std::string> names;
  for (const Field& field : decoded.fields) names.push_back(field.name);
  return names;
}

TEST(TrickyTypesTest, MultiDimensionalAndVariableArraysRoundTrip) {
  const TypeRegistry registry = LoadTestTypes();
  for (const auto& [rows, cols, small] : {std::tuple{3, 2, 2}, {0, 4, 0}, {1, 0, 1}}) {
    lcmreflect_test::tricky_t message{};
    Filler filler;
    Fill(filler, message, rows, cols, small);
    const std::vector<uint8_t> bytes = Encode(message);
    const DecodedMessage decoded = Decode(registry, bytes.data(), bytes.size());
    EXPECT_EQ(decoded.type->full_name, "lcmreflect_test.tricky_t");
    EXPECT_EQ(decoded.bytes_used, bytes.size());
    ExpectMatches(decoded, filler);
  }
  lcmreflect_test::tricky_t message{};
  Filler filler;
  Fill(filler, message, 3, 2, 2);
  const std::vector<uint8_t> bytes = Encode(message);
  const std::vector<std::string> names = Names(Decode(registry, bytes.data(), bytes.size()));
  const auto has = [&](const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  EXPECT_TRUE(has("m[2][1]"));
  EXPECT_FALSE(has("m[1][2]"));
  EXPECT_TRUE(has("grid[1][2]"));
  EXPECT_TRUE(has("mixed[2][1]"));
  EXPECT_TRUE(has("names[1]"));
  EXPECT_TRUE(has("blob"));
  EXPECT_TRUE(has("leaves[1].v[1]"));
  EXPECT_TRUE(has("dyn_leaves[2].id"));
  EXPECT_TRUE(has("qualified.v[0]"));
  EXPECT_TRUE(has("empty_ok[1]"));
  // Row-major: m[0][1] comes right after m[0][0].
  const auto at = [&](const std::string& name) {
    return std::find(names.begin(), names.end(), name) - names.begin();
  };
  EXPECT_EQ(at("m[0][1]"), at("m[0][0]") + 1);
  EXPECT_EQ(at("m[1][0]"), at("m[0][1]") + 1);
}

TEST(TrickyTypesTest, RecursiveTypeDecodesAndDepthIsBounded) {
  const TypeRegistry registry = LoadTestTypes();
  lcmreflect_test::node_t tree{};
  Filler filler;
  Fill(filler, tree, 3);
  const std::vector<uint8_t> bytes = Encode(tree);
  const DecodedMessage decoded = Decode(registry, bytes.data(), bytes.size());
  ExpectMatches(decoded, filler);
  EXPECT_EQ(decoded.fields.back().name, "children[1].children[1].children[1].num_children");

  DecodeOptions shallow;
  shallow.max_depth = 2;
  try {
    Decode(registry, bytes.data(), bytes.size(), shallow);
    ADD_FAILURE() << "depth limit not applied";
  } catch (const DecodeError& error) {
    EXPECT_EQ(error.reason(), DecodeError::Reason::kTooDeep);
  }
}

TEST(TrickyTypesTest, NegativeStringLengthIsAnError) {
  const TypeRegistry registry = LoadTestTypes();
  lcmreflect_test::node_t node{};
  node.label = "x";
  std::vector<uint8_t> bytes = Encode(node);
  bytes[8] = 0xff;  // the label's length becomes negative
  try {
    Decode(registry, bytes.data(), bytes.size());
    ADD_FAILURE() << "no error";
  } catch (const DecodeError& error) {
    EXPECT_EQ(error.reason(), DecodeError::Reason::kBadString) << error.what();
  }
}

}  // namespace
}  // namespace quadsag::lcmreflect
