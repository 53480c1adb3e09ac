#include "quadsag/behavior/basic_types.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace quadsag::behavior {

const char* ToString(NodeStatus status) {
  switch (status) {
    case NodeStatus::kIdle:
      return "IDLE";
    case NodeStatus::kRunning:
      return "RUNNING";
    case NodeStatus::kSuccess:
      return "SUCCESS";
    case NodeStatus::kFailure:
      return "FAILURE";
    case NodeStatus::kSkipped:
      return "SKIPPED";
  }
  return "?";
}

const char* ToString(PortDirection d) {
  switch (d) {
    case PortDirection::kInput:
      return "input";
    case PortDirection::kOutput:
      return "output";
    case PortDirection::kInOut:
      return "inout";
  }
  return "?";
}

namespace {
template <class I>
bool ParseInteger(std::string_view text, I* out, std::string* error) {
  I value{};
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!text.empty() && text[0] == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    if (error) {
      *error = "'" + std::string(text) + "' is not an integer" +
               (ec == std::errc::result_out_of_range ? " in range" : "");
    }
    return false;
  }
  *out = value;
  return true;
}
}  // namespace

bool Convert<bool>::FromString(std::string_view text, bool* out, std::string* error) {
  if (text == "true" || text == "1") {
    *out = true;
    return true;
  }
  if (text == "false" || text == "0") {
    *out = false;
    return true;
  }
  if (error) *error = "'" + std::string(text) + "' is not a bool (true/false)";
  return false;
}

bool Convert<int>::FromString(std::string_view text, int* out, std::string* error) {
  return ParseInteger(text, out, error);
}

bool Convert<int64_t>::FromString(std::string_view text, int64_t* out, std::string* error) {
  return ParseInteger(text, out, error);
}

bool Convert<double>::FromString(std::string_view text, double* out, std::string* error) {
  const std::string copy(text);  // strtod needs a terminated string (load time only)
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(copy.c_str(), &end);
  if (copy.empty() || end != copy.c_str() + copy.size() || errno == ERANGE || !std::isfinite(v)) {
    if (error) *error = "'" + copy + "' is not a finite number";
    return false;
  }
  *out = v;
  return true;
}

std::string Convert<double>::ToString(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

bool Convert<std::string>::FromString(std::string_view text, std::string* out, std::string* error) {
  if (text.size() > kBlackboardStringCapacity) {
    if (error) *error = "string longer than " + std::to_string(kBlackboardStringCapacity);
    return false;
  }
  out->assign(text.data(), text.size());
  return true;
}

PortInfo AnyTypePort(PortDirection dir, std::string name, std::string description) {
  PortInfo p;
  p.name = std::move(name);
  p.direction = dir;
  p.description = std::move(description);
  return p;
}

}  // namespace quadsag::behavior
