// Fills generated LCM messages with distinct values, leaf by leaf in declaration (= encoding)
// order, and records what a decoder must give back for each leaf.
#pragma once

#include <concepts>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "quadsag/lcmreflect/decoder.hpp"

namespace quadsag::lcmreflect::test_support {

struct ExpectedLeaf {
  FieldKind kind;
  int64_t integer = 0;
  double real = 0.0;
  std::string text;
};

class Filler {
 public:
  template <std::integral T>
  void V(T& x) {
    x = static_cast<T>(static_cast<int64_t>(Next() * 0x9E3779B97F4A7C15ULL));
    Record(FieldKind::kInteger, static_cast<int64_t>(x));
  }
  void V(double& x) {
    x = static_cast<double>(Next()) * 1.25 + 1.0 / 3.0;
    Record(FieldKind::kDouble, 0, x);
  }
  void V(float& x) {
    x = static_cast<float>(Next()) * 0.5f + 0.1f;
    Record(FieldKind::kFloat, 0, x);
  }
  void V(std::string& x) {
    const uint64_t k = Next();
    // Commas, quotes and a newline: the exporters must quote them.
    x = k % 3 == 0 ? "text " + std::to_string(k) : k % 3 == 1 ? "a,\"b\"" : "line\nbreak";
    Record(FieldKind::kString, 0, 0, x);
  }
  template <typename T, size_t N>
  void V(T (&array)[N]) {
    for (T& element : array) V(element);
  }
  template <typename T>
  void V(std::vector<T>& vector, size_t size) {
    vector.resize(size);
    for (T& element : vector) V(element);
  }
  // A nested struct: the test provides Fill(Filler&, T&) for it.
  template <typename T>
  requires(!std::integral<T> && !std::floating_point<T> && !std::is_array_v<T>) void V(T& message) {
    Fill(*this, message);
  }

  void Bool(int8_t& x) {
    x = Next() % 2 == 0 ? 1 : 0;
    Record(FieldKind::kBoolean, x);
  }
  template <size_t N>
  void Bools(int8_t (&array)[N]) {
    for (int8_t& element : array) Bool(element);
  }
  template <std::integral T>
  void Count(T& x, size_t size) {
    x = static_cast<T>(size);
    Record(FieldKind::kInteger, x);
  }
  void Bytes(std::vector<uint8_t>& bytes, size_t size) {
    const uint64_t k = Next();
    bytes.resize(size);
    std::string text;
    for (size_t i = 0; i < size; ++i) {
      bytes[i] = static_cast<uint8_t>((k + i) * 7);
      text += static_cast<char>(bytes[i]);
    }
    Record(FieldKind::kBytes, static_cast<int64_t>(size), 0, text);
  }

  const std::vector<ExpectedLeaf>& expected() const { return expected_; }

 private:
  uint64_t Next() { return ++counter_; }
  void Record(FieldKind kind, int64_t integer, double real = 0, std::string text = "") {
    expected_.push_back(ExpectedLeaf{kind, integer, real, std::move(text)});
  }

  uint64_t counter_ = 0;
  std::vector<ExpectedLeaf> expected_;
};

}  // namespace quadsag::lcmreflect::test_support
