#pragma once
// Numbers as they appear in the scenario library's messages (private to sim/scenario).
#include <cstdio>
#include <string>

namespace quadsag::scenario::internal {

// Short form ("%g") for ranges and limits in error messages.
inline std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// Millimetre precision for positions and sizes in error messages.
inline std::string Fixed3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

}  // namespace quadsag::scenario::internal
