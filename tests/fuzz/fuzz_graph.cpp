// The launcher's graph loader (tools/launcher) on arbitrary YAML text, validation included.
#include <cstdint>
#include <string>

#include "quadsag/launcher/graph.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  quadsag::launcher::Graph graph;
  std::string error;
  if (!quadsag::launcher::LoadGraphString(text, "fuzz.yaml", &graph, &error) && error.empty())
    __builtin_trap();
  return 0;
}
