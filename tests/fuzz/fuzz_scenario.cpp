// The scenario loader (sim/scenario) on arbitrary YAML text: what `sag run`, the simulator and
// the batch tools read. Bad text is an error string, never a crash or an exception.
#include <cstdint>
#include <string>

#include "quadsag/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  quadsag::scenario::Scenario scenario;
  std::string error;
  if (!quadsag::scenario::LoadScenarioString(text, "fuzz.yaml", &scenario, &error) && error.empty())
    __builtin_trap();
  return 0;
}
