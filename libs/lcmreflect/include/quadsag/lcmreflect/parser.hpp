// Parser for LCM type definition text (the .lcm language lcm-gen reads).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "quadsag/lcmreflect/types.hpp"

namespace quadsag::lcmreflect {

// A syntax or semantic error in .lcm text; what() reads "<source>:<line>: <message>".
class ParseError : public std::runtime_error {
 public:
  ParseError(std::string source, int line, const std::string& message);
  const std::string& source() const { return source_; }
  int line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string source_;
  int line_;
  std::string message_;
};

// Parses every struct of one .lcm text. Checks what can be checked inside one file (duplicate
// names, variable array sizes that name an earlier integer member, constant values); nested
// type names are resolved later, by TypeRegistry. `source` names the text in error messages.
// Throws ParseError.
std::vector<StructDef> ParseLcm(std::string_view text, const std::string& source);

}  // namespace quadsag::lcmreflect
