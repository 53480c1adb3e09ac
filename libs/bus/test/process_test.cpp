#include "quadsag/bus/process.hpp"

#include <gtest/gtest.h>

#include <csignal>

namespace quadsag::bus {
namespace {

int Parse(const CommandLine& cl, std::vector<std::string> args) {
  std::vector<char*> argv;
  static std::string program = "prog";
  argv.push_back(program.data());
  for (auto& a : args) argv.push_back(a.data());
  int code = -1;
  return cl.Parse(static_cast<int>(argv.size()), argv.data(), &code) ? -1 : code;
}

TEST(CommandLine, OptionsDefaultsHelpAndErrors) {
  std::string config = "configs/x.yaml", url;
  CommandLine cl("quadsag_x", "Does x.");
  cl.Option("--config", &config, "config file").Option("--lcm-url", &url, "LCM URL");
  EXPECT_EQ(Parse(cl, {}), -1);
  EXPECT_EQ(config, "configs/x.yaml");
  EXPECT_EQ(Parse(cl, {"--config", "other.yaml", "--lcm-url", "memq://"}), -1);
  EXPECT_EQ(config, "other.yaml");
  EXPECT_EQ(url, "memq://");
  testing::internal::CaptureStdout();
  EXPECT_EQ(Parse(cl, {"--help"}), 0);
  const std::string usage = testing::internal::GetCapturedStdout();
  EXPECT_NE(usage.find("usage: quadsag_x [options]\nDoes x.\n  --config VALUE"), std::string::npos)
      << usage;
  EXPECT_NE(usage.find("(default other.yaml)"), std::string::npos);
  testing::internal::CaptureStderr();
  EXPECT_EQ(Parse(cl, {"--bogus", "1"}), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("quadsag_x: unknown argument '--bogus'"),
            std::string::npos);
  testing::internal::CaptureStderr();
  EXPECT_EQ(Parse(cl, {"--config"}), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("missing value for '--config'"),
            std::string::npos);
}

TEST(StopHandlers, SigtermRequestsAStop) {
  InstallStopHandlers();
  EXPECT_FALSE(StopRequested());
  std::raise(SIGTERM);
  EXPECT_TRUE(StopRequested());
}

}  // namespace
}  // namespace quadsag::bus
