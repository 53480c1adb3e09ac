#include "quadsag/scenario/benchmark.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>

#include "distribution_yaml.hpp"
#include "quadsag/config/yaml_reader.hpp"

namespace quadsag::scenario {
namespace {

using internal::DistributionYaml;
using internal::ObjectClassYaml;

struct CategoryYaml {
  std::string name;
  double share = 0.0;
  DistributionYaml dist;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->Visit("share", &share);
    dist.Serialize(a);  // the distribution's keys sit beside name and share
  }
};

struct BenchmarkYaml {
  std::string name;
  std::optional<std::string> gripper, detector;
  double stroke_margin = kDefaultStrokeMargin;
  std::optional<std::map<std::string, ObjectClassYaml>> objects;
  std::vector<CategoryYaml> categories;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->Visit("gripper", &gripper);
    a->Visit("detector", &detector);
    a->VisitOptional("stroke_margin", &stroke_margin, config::Bounds{0.0, 0.05});
    a->Visit("objects", &objects);
    a->Visit("categories", &categories);
  }
};

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

bool IsIdentifier(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

bool LoadFromNode(const YAML::Node& root, const std::string& file, Benchmark* out,
                  std::string* error) {
  try {
    BenchmarkYaml y;
    config::YamlReader reader(root, file, "");
    reader.Read(root, "", &y);
    *out = Benchmark{};
    out->file = file;
    if (y.name.empty()) reader.Fail("name", "must not be empty", root["name"]);
    if (y.name.find('/') != std::string::npos)
      reader.Fail("name", "'" + y.name + "' must not contain '/'", root["name"]);
    out->name = y.name;
    out->limits =
        internal::LoadLimitsFor(reader, root, file, y.gripper, y.detector, y.stroke_margin);
    std::vector<ObjectClassRanges> defaults;
    if (y.objects)
      defaults = internal::ConvertObjectClasses(reader, out->limits, *y.objects, "objects",
                                                root["objects"]);
    const YAML::Node cats = root["categories"];
    if (y.categories.empty()) reader.Fail("categories", "must list at least one category", cats);
    std::set<std::string> names;
    double total = 0.0;
    for (std::size_t i = 0; i < y.categories.size(); ++i) {
      const CategoryYaml& c = y.categories[i];
      const std::string p = "categories[" + std::to_string(i) + "]";
      const YAML::Node n = cats[i];
      if (!IsIdentifier(c.name))
        reader.Fail(p + ".name", "'" + c.name + "' must be non-empty and use only a-z, 0-9, _",
                    n["name"]);
      if (!names.insert(c.name).second)
        reader.Fail(p + ".name", "duplicate category name '" + c.name + "'", n["name"]);
      if (!(c.share > 0.0 && c.share <= 1.0))
        reader.Fail(p + ".share", Num(c.share) + " is out of range (0, 1]", n["share"]);
      BenchmarkCategory cat;
      cat.name = c.name;
      cat.share = c.share;
      cat.line = n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
      cat.distribution = internal::ConvertDistribution(reader, out->limits, c.dist, p, n,
                                                       y.objects ? &defaults : nullptr);
      out->categories.push_back(std::move(cat));
      total += c.share;
    }
    if (std::abs(total - 1.0) > 1e-6)
      reader.Fail("categories", "the shares sum to " + Num(total) + ", not 1 (within 1e-6)", cats);
  } catch (const config::ConfigError& e) {
    if (error) *error = e.what();
    return false;
  } catch (const YAML::Exception& e) {
    if (error) *error = file + ": " + e.what();
    return false;
  }
  return true;
}

}  // namespace

bool LoadBenchmark(const std::string& file, Benchmark* out, std::string* error) {
  YAML::Node root;
  if (!config::ParseYamlFile(file, &root, error)) return false;
  return LoadFromNode(root, file, out, error);
}

bool LoadBenchmarkString(const std::string& text, const std::string& name, Benchmark* out,
                         std::string* error) {
  YAML::Node root;
  if (!config::ParseYamlString(text, name, &root, error)) return false;
  return LoadFromNode(root, name, out, error);
}

std::vector<int> AllocateCategories(const Benchmark& benchmark, int count) {
  const int n = static_cast<int>(benchmark.categories.size());
  std::vector<int> order;
  if (n == 0 || count <= 0) return order;
  double total = 0.0;
  for (const auto& c : benchmark.categories) total += c.share;
  // Largest remainder: floor of each quota, the rest to the largest fractions (ties: file order).
  std::vector<int> quota(n);
  std::vector<double> frac(n);
  int given = 0;
  for (int c = 0; c < n; ++c) {
    const double q = benchmark.categories[c].share / total * count;
    quota[c] = static_cast<int>(std::floor(q));
    frac[c] = q - quota[c];
    given += quota[c];
  }
  std::vector<int> by_frac(n);
  std::iota(by_frac.begin(), by_frac.end(), 0);
  std::stable_sort(by_frac.begin(), by_frac.end(), [&](int a, int b) { return frac[a] > frac[b]; });
  for (int k = 0; given < count; ++k, ++given) ++quota[by_frac[k % n]];
  // Interleave: each index goes to the category furthest behind its quota's pace.
  std::vector<int> done(n, 0);
  order.reserve(count);
  for (int i = 0; i < count; ++i) {
    int best = -1;
    double best_deficit = 0.0;
    for (int c = 0; c < n; ++c) {
      if (done[c] >= quota[c]) continue;
      const double deficit = static_cast<double>(quota[c]) * (i + 1) / count - done[c];
      if (best < 0 || deficit > best_deficit + 1e-12) {
        best = c;
        best_deficit = deficit;
      }
    }
    ++done[best];
    order.push_back(best);
  }
  return order;
}

uint64_t DrawSeed(uint64_t batch_seed, int index) {
  // 53 bits: exact in JSON numbers and in the scenario's seed field.
  return SplitMix64(SplitMix64(batch_seed) + static_cast<uint64_t>(index)) >> 11;
}

bool DrawBenchmark(const Benchmark& benchmark, int count, uint64_t seed,
                   std::vector<DrawnScenario>* out, std::string* error) {
  out->clear();
  if (benchmark.categories.empty()) {
    if (error) *error = benchmark.file + ": the benchmark has no categories";
    return false;
  }
  if (count < 1 || count > 100000) {
    if (error) *error = benchmark.file + ": count " + std::to_string(count) + " not in [1, 100000]";
    return false;
  }
  const std::vector<int> order = AllocateCategories(benchmark, count);
  out->reserve(count);
  for (int i = 0; i < count; ++i) {
    const int c = order[i];
    const BenchmarkCategory& cat = benchmark.categories[c];
    DrawnScenario d;
    d.index = i;
    d.category = cat.name;
    d.seed = DrawSeed(seed, i);
    char idx[16];
    std::snprintf(idx, sizeof(idx), "%04d", i);
    const std::string name = benchmark.name + "_" + idx + "_" + cat.name;
    const std::string what = "categories[" + std::to_string(c) + "] '" + cat.name + "' draw " +
                             std::to_string(i) + " (batch seed " + std::to_string(seed) +
                             ", draw seed " + std::to_string(d.seed) + ")";
    if (!DrawScenario(cat.distribution, benchmark.limits, d.seed, name, benchmark.file, what,
                      &d.scenario, error))
      return false;
    d.object_class = d.scenario.target.object_class;
    d.yaml =
        ScenarioToYaml(d.scenario, "Drawn from benchmark '" + benchmark.name + "', category '" +
                                       cat.name + "', batch seed " + std::to_string(seed) +
                                       ", index " + std::to_string(i) + ".");
    out->push_back(std::move(d));
  }
  return true;
}

}  // namespace quadsag::scenario
