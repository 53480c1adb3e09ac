// Every thesis experiment and suite scenario loads with the seeds a batch uses, names a tree the
// supervisor accepts, and puts its target where the robot can get at it.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "quadsag/behavior/sag/sag_supervisor.hpp"
#include "quadsag/scenario/scenario.hpp"

namespace fs = std::filesystem;
using quadsag::scenario::LoadScenario;
using quadsag::scenario::Scenario;

namespace {

std::vector<fs::path> Files(const std::string& folder) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(QUADSAG_SOURCE_DIR) / folder))
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Scenarios, ThesisExperimentsLoadAndTheirTreesToo) {
  const auto files = Files("configs/scenarios/thesis");
  std::set<std::string> names;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    Scenario s;
    std::string error;
    ASSERT_TRUE(LoadScenario(f.string(), &s, &error)) << error;
    EXPECT_EQ(s.name, f.stem().string());
    names.insert(s.name);
    if (s.mission.tree.empty()) continue;
    quadsag::behavior::sag::SagOptions options;
    options.target_class = s.target.object_class;
    const auto sag = quadsag::behavior::sag::SagSupervisor::CreateFromFile(
        options, std::string(QUADSAG_SOURCE_DIR) + "/" + s.mission.tree, &error);
    EXPECT_TRUE(sag) << error;
    EXPECT_EQ(s.mission.expect, "done");
  }
  for (const char* n :
       {"servo_base_standing", "servo_base_trotting", "search_no_object", "align_inside_limits",
        "align_outside_limits", "approach_steady", "approach_moving", "grasp_bottle_ground"})
    EXPECT_TRUE(names.count(n)) << n;
}

TEST(Scenarios, TheSuiteLoadsWithEverySeedABatchUses) {
  const auto files = Files("configs/scenarios/suite");
  EXPECT_GE(files.size(), 15u);
  std::set<std::string> classes;
  for (const auto& f : files) {
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      SCOPED_TRACE(f.string() + " seed " + std::to_string(seed));
      Scenario s;
      std::string error;
      ASSERT_TRUE(LoadScenario(f.string(), &s, &error, seed)) << error;
      EXPECT_FALSE(s.randomize.empty()) << "suite scenarios are randomised";
      EXPECT_EQ(s.mission.expect, "grasped");
      const int t = s.TargetIndex();
      ASSERT_GE(t, 0);
      const auto& target = s.objects[t];
      classes.insert(target.object_class);
      // Within reach of a search from the start: 1-4.5 m from the base, at most table height.
      const double d = target.pose.xyz.head<2>().norm();
      EXPECT_GT(d, 1.0);
      EXPECT_LT(d, 4.5);
      EXPECT_LT(target.pose.xyz.z(), 0.6);
      // A distractor of the same class is farther away than the target.
      for (std::size_t i = 0; i < s.objects.size(); ++i) {
        if (static_cast<int>(i) == t || s.objects[i].object_class != target.object_class) continue;
        EXPECT_GT(s.objects[i].pose.xyz.head<2>().norm(), d + 1.0) << s.objects[i].name;
      }
    }
  }
  EXPECT_EQ(classes, (std::set<std::string>{"ball", "bottle", "box"}));
}

}  // namespace
