#pragma once
// A few protobuf wire-format helpers to write tiny ONNX models in tests, since no model can be
// downloaded and no ONNX tooling is installed. Field numbers are from onnx.proto (ModelProto,
// GraphProto, NodeProto, TensorProto, ValueInfoProto, TypeProto, TensorShapeProto).
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace quadsag::perception::testing::onnx {

using Bytes = std::string;

inline Bytes Varint(uint64_t v) {
  Bytes out;
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
  return out;
}
inline Bytes Int(int field, int64_t v) {
  return Varint(static_cast<uint64_t>(field) << 3) + Varint(static_cast<uint64_t>(v));
}
inline Bytes Len(int field, const Bytes& payload) {
  return Varint((static_cast<uint64_t>(field) << 3) | 2) + Varint(payload.size()) + payload;
}

constexpr int kFloat = 1;
constexpr int kInt64 = 7;

inline Bytes FloatTensor(const std::string& name, const std::vector<int64_t>& dims,
                         const std::vector<float>& values) {
  Bytes t;
  for (int64_t d : dims) t += Int(1, d);
  t += Int(2, kFloat) + Len(8, name);
  Bytes raw(values.size() * 4, '\0');
  std::memcpy(raw.data(), values.data(), raw.size());  // little-endian host
  return t + Len(9, raw);
}

inline Bytes Int64Tensor(const std::string& name, const std::vector<int64_t>& values) {
  Bytes t = Int(1, static_cast<int64_t>(values.size())) + Int(2, kInt64) + Len(8, name);
  Bytes raw(values.size() * 8, '\0');
  std::memcpy(raw.data(), values.data(), raw.size());
  return t + Len(9, raw);
}

inline Bytes ValueInfo(const std::string& name, const std::vector<int64_t>& dims) {
  Bytes shape;
  for (int64_t d : dims) shape += Len(1, Int(1, d));
  const Bytes tensor_type = Int(1, kFloat) + Len(2, shape);
  return Len(1, name) + Len(2, Len(1, tensor_type));
}

inline Bytes Node(const std::string& op, const std::vector<std::string>& inputs,
                  const std::string& output) {
  Bytes n;
  for (const auto& i : inputs) n += Len(1, i);
  return n + Len(2, output) + Len(3, op + "_" + output) + Len(4, op);
}

// graph: nodes, initializers, one input, one output.
inline Bytes Model(const std::vector<Bytes>& nodes, const std::vector<Bytes>& initializers,
                   const Bytes& input, const Bytes& output, int opset = 11) {
  Bytes g;
  for (const auto& n : nodes) g += Len(1, n);
  g += Len(2, "quadsag_test");
  for (const auto& t : initializers) g += Len(5, t);
  g += Len(11, input) + Len(12, output);
  const Bytes opset_id = Len(1, "") + Int(2, opset);
  return Int(1, 7) + Len(2, "quadsag_test") + Len(7, g) + Len(8, opset_id);
}

}  // namespace quadsag::perception::testing::onnx
