#include "quadsag/bus/wire.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <utility>

#include "lcm_schema.hpp"
#include "quadsag/bus/validate.hpp"
#include "quadsag/lcmreflect/type_registry.hpp"
#include "quadsag/lcmreflect/wire_check.hpp"

namespace quadsag::bus {

namespace {

// The limits every datagram is held to: the validators' limits (validate.hpp), so what a
// publisher may send, a subscriber accepts.
lcmreflect::WireLimits WireLimitsForQuadsag() {
  lcmreflect::WireLimits limits;
  limits.max_array_elements = kMaxArrayElements;
  limits.max_string_bytes = kMaxStringBytes + 1;
  limits.array_elements["quadsag.detections_t.detections"] = kMaxDetections;
  limits.array_elements["quadsag.grasp_candidates_t.grasps"] = kMaxGrasps;
  limits.array_elements["quadsag.bt_status_t.transitions"] = kMaxTransitions;
  limits.array_elements["quadsag.heartbeat_t.counter_names"] = kMaxCounters;
  limits.array_elements["quadsag.heartbeat_t.counter_values"] = kMaxCounters;
  limits.array_elements["quadsag.sim_truth_t.objects"] = kMaxObjects;
  limits.array_elements["quadsag.camera_frame_t.color"] =
      int64_t{kMaxImageSide} * kMaxImageSide * 3;
  limits.array_elements["quadsag.camera_frame_t.depth"] =
      int64_t{kMaxImageSide} * kMaxImageSide * 2;
  return limits;
}

struct Schema {
  lcmreflect::TypeRegistry registry;
  lcmreflect::WireChecker checker;
  explicit Schema(lcmreflect::TypeRegistry r)
      : registry(std::move(r)), checker(registry, WireLimitsForQuadsag()) {}
};

lcmreflect::TypeRegistry ParseBuiltIn() {
  lcmreflect::TypeRegistry registry;
  for (std::size_t i = 0; i < detail::kLcmSourceCount; ++i)
    registry.AddText(detail::kLcmSources[i].text, detail::kLcmSources[i].name);
  registry.Finalize();
  return registry;
}

const Schema& BuiltInSchema() {
  // Parsed once per process (thread-safe static). The text is compiled in from lcmtypes/*.lcm:
  // a failure here is a build defect, not an input error.
  static const Schema* schema = [] {
    try {
      return new Schema(ParseBuiltIn());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "quadsag::bus: the built-in message schema is broken: %s\n", e.what());
      std::abort();
    }
  }();
  return *schema;
}

}  // namespace

int WireTypeIndex(int64_t hash) {
  return BuiltInSchema().checker.FindType(static_cast<uint64_t>(hash));
}

bool CheckWire(int type_index, const void* data, std::size_t size, std::string* why) {
  return BuiltInSchema().checker.Check(type_index, data, size, why);
}

}  // namespace quadsag::bus
