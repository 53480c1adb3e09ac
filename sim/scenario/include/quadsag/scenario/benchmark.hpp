#pragma once
// A benchmark: named categories of scenario distributions with shares, drawn reproducibly into
// a batch of concrete scenarios (issue 15; configs/benchmarks/sag.yaml).
//
// Schema (keys not listed are errors):
//
//   name: sag                    required, non-empty, no '/'
//   gripper: ../robot/gripper.yaml        default: configs/robot/gripper.yaml of the first
//   detector: ../perception/detector.yaml  folder that has it from this file's folder up, then
//                                from the current folder up; relative paths from this file's
//                                folder. The stroke and the colour profiles every category is
//                                checked against (also in a scenario file's draw: block).
//   stroke_margin: 0.005         default 0.005 m: closing widths <= stroke - margin
//   objects: {...}               default per-class ranges for every category (distribution.hpp)
//   categories:                  required, at least one
//     - name: bottle_front       required, unique, [a-z0-9_]
//       share: 0.1               required, (0, 1]; the shares sum to 1 (within 1e-6)
//       ...                      the rest of the entry is one distribution (distribution.hpp)
//
// Errors read "<file>: <key.path>: <reason> (line N)".
#include <cstdint>
#include <string>
#include <vector>

#include "quadsag/scenario/distribution.hpp"
#include "quadsag/scenario/scenario.hpp"

namespace quadsag::scenario {

struct BenchmarkCategory {
  std::string name;
  double share = 0.0;
  Distribution distribution;
  int line = 0;
};

struct Benchmark {
  std::string file;  // as passed to the loader
  std::string name;
  std::vector<BenchmarkCategory> categories;
  DrawLimits limits;  // stroke and colour profiles the categories were checked against
};

// Loads and validates a benchmark file. false with *error "<file>: <key>: <reason> (line N)".
bool LoadBenchmark(const std::string& file, Benchmark* out, std::string* error);
// Same from text; `name` stands for the file in messages, and the gripper and detector files
// are looked for from its folder as for a file.
bool LoadBenchmarkString(const std::string& text, const std::string& name, Benchmark* out,
                         std::string* error);

struct DrawnScenario {
  int index = 0;             // 0..count-1
  std::string category;      // the category's name
  std::string object_class;  // the target's class
  uint64_t seed = 0;         // the seed this draw used (derived from the batch seed and index)
  Scenario scenario;         // concrete, validated, no randomize entries; name
                             // "<benchmark>_<index:04d>_<category>"
  std::string yaml;          // the scenario as a scenario file; LoadScenarioString(yaml)
                             // gives back the same values (round trip tested)
};

// Category of each index 0..count-1: largest remainder allocation of share * count (each
// category gets round(share * count) +- 1), interleaved (at every prefix each category is
// within one of its share of the prefix).
std::vector<int> AllocateCategories(const Benchmark& benchmark, int count);

// The seed of draw `index` of a batch with seed `batch_seed` (SplitMix64 of both).
uint64_t DrawSeed(uint64_t batch_seed, int index);

// Draws `count` scenarios with batch seed `seed`. Categories are allocated by share
// deterministically (AllocateCategories); draw i depends only on (benchmark, seed, i) and the
// category allocation - the same on any machine/compiler.
bool DrawBenchmark(const Benchmark& benchmark, int count, uint64_t seed,
                   std::vector<DrawnScenario>* out, std::string* error);

}  // namespace quadsag::scenario
