// The behavior-tree XML parser (libs/behavior/src/xml.cpp) and the factory building the SAG
// tree from it, as the supervisor loads configs/trees/*.xml; a tree that loads is ticked a few
// times with no inputs (what the supervisor does before its first message).
#include <cstdint>
#include <string>
#include <string_view>

#include "quadsag/behavior/sag/sag_supervisor.hpp"
#include "quadsag/behavior/xml.hpp"

namespace bh = quadsag::behavior;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string error;
  if (bh::ParseXml(text, "fuzz.xml", &error) == nullptr) {
    if (error.empty()) __builtin_trap();
    return 0;
  }
  error.clear();
  auto sag =
      bh::sag::SagSupervisor::CreateFromText(bh::sag::SagOptions{}, text, "fuzz.xml", &error);
  if (sag == nullptr) {
    if (error.empty()) __builtin_trap();
    return 0;
  }
  for (int tick = 0; tick < 3; ++tick) sag->Step(bh::sag::SagInputs{}, 1000 + tick * 10000);
  return 0;
}
