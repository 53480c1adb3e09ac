// The in-memory model of LCM type definitions (.lcm files), as lcm-gen sees them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace quadsag::lcmreflect {

enum class ScalarKind {
  kInt8,
  kInt16,
  kInt32,
  kInt64,
  kFloat,
  kDouble,
  kBoolean,
  kByte,
  kString,
  kStruct,  // a nested user type, named by StructRef
};

// The LCM spelling of a primitive kind ("int32_t", "boolean", ...); "" for kStruct.
const char* ScalarKindName(ScalarKind kind);
// True for int8_t..int64_t (the kinds that may size a variable array).
bool IsIntegerKind(ScalarKind kind);
// Bytes one value of a fixed-size primitive takes on the wire; 0 for kString and kStruct (their
// size depends on the data).
size_t PrimitiveWireBytes(ScalarKind kind);

struct TypeRef {
  ScalarKind kind = ScalarKind::kInt32;
  std::string struct_name;  // fully qualified ("quadsag.grasp_t") when kind == kStruct
};

struct Dimension {
  bool is_variable = false;
  int64_t fixed_size = 0;  // when !is_variable
  std::string size_text;   // the token as written: "3", or the sizing member's name
};

struct Member {
  std::string name;
  TypeRef type;
  std::vector<Dimension> dimensions;  // empty for a scalar; outermost first
  int line = 0;
};

struct Constant {
  std::string name;
  ScalarKind kind = ScalarKind::kInt32;
  std::string value_text;
  int line = 0;
};

struct StructDef {
  std::string package;    // may be empty
  std::string name;       // short name, "grasp_t"
  std::string full_name;  // "quadsag.grasp_t" (== name without a package)
  std::vector<Member> members;
  std::vector<Constant> constants;
  std::string source;  // file (or label) it was parsed from
  int line = 0;
};

}  // namespace quadsag::lcmreflect
