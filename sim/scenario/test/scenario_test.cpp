#include "quadsag/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

namespace quadsag::scenario {
namespace {
const std::string kDir = std::string(QUADSAG_SOURCE_DIR) + "/configs/scenarios";
TEST(Dump, Bad) {
  for (const auto& e : std::filesystem::directory_iterator(kDir + "/bad")) {
    Scenario s;
    std::string error;
    const bool ok = LoadScenario(e.path().string(), &s, &error);
    std::cout << e.path().filename() << " ok=" << ok << " " << error << "\n";
  }
}
}  // namespace
}  // namespace quadsag::scenario
