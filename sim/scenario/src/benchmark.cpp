#include "quadsag/scenario/benchmark.hpp"

namespace quadsag::scenario {

// In progress (issue 15): the declarations are final; the loader and the draws land next.

bool LoadBenchmark(const std::string& file, Benchmark* out, std::string* error) {
  *out = Benchmark{};
  out->file = file;
  if (error) *error = file + ": benchmarks are not implemented yet (issue 15, in progress)";
  return false;
}

bool LoadBenchmarkString(const std::string& /*text*/, const std::string& name, Benchmark* out,
                         std::string* error) {
  return LoadBenchmark(name, out, error);
}

std::vector<int> AllocateCategories(const Benchmark& /*benchmark*/, int /*count*/) {
  return {};
}

uint64_t DrawSeed(uint64_t batch_seed, int index) {
  return batch_seed + static_cast<uint64_t>(index);
}

bool DrawBenchmark(const Benchmark& benchmark, int /*count*/, uint64_t /*seed*/,
                   std::vector<DrawnScenario>* out, std::string* error) {
  out->clear();
  if (error)
    *error = benchmark.file + ": benchmarks are not implemented yet (issue 15, in progress)";
  return false;
}

}  // namespace quadsag::scenario
