#pragma once
// Error-message helpers shared by the render sources (only used on failure paths).
#include <cstdio>
#include <string>

namespace quadsag::render::internal {

// Shortest readable form of a number for messages ("0.5", "nan", "-1e-07").
inline std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", value);
  return buffer;
}

// Sets *error (if given) and returns false, so checks read `return Fail(error, "...")`.
inline bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

}  // namespace quadsag::render::internal
