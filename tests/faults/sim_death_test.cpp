// The simulator's own death in a full lockstep run (tools/sag run --inject kill:sim@T): the run
// ends as `error` with a reason naming the simulator, the graph is stopped once, and bus.lcmlog
// ends cleanly (lcm-logger got SIGINT, never SIGKILL): every byte of the log belongs to a whole
// event, so the log reads to its end with no cut-off.
#include <gtest/gtest.h>
#include <lcm/eventlog.h>
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "run_support.hpp"

namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SimDeath, IsAClearErrorAndTheLogEndsCleanly) {
  const std::string dir = QUADSAG_FAULTS_DIR "/sim_death";
  std::system(("rm -rf '" + dir + "'; mkdir -p '" QUADSAG_FAULTS_DIR "'").c_str());
  const std::string cmd = std::string("'") + QUADSAG_RUN +
                          "' run '" QUADSAG_SOURCE_DIR
                          "/configs/scenarios/thesis/grasp_bottle_ground.yaml' --log '" +
                          dir + "' --inject kill:sim@2 >'" + dir + ".out' 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_NE(status, 0);  // not grasped
  std::string line = ReadText(dir + "/result.json");
  while (!line.empty() && line.back() == '\n') line.pop_back();
  std::map<std::string, std::optional<std::string>> r;
  ASSERT_TRUE(quadsag::run::ParseFlatJson(line, &r)) << line << "\n" << ReadText(dir + ".out");
  EXPECT_EQ(r["result"], "error") << line;
  ASSERT_TRUE(r["reason"].has_value());
  EXPECT_NE(r["reason"]->find("the simulator (process 'sim') died (killed by signal 9"),
            std::string::npos)
      << *r["reason"];
  ASSERT_TRUE(r["injected"].has_value()) << line;
  EXPECT_EQ(r["injected"]->rfind("kill:sim@2 (SIGKILL at ", 0), 0u) << *r["injected"];

  // One stop: the logger was asked to stop (SIGINT) and never killed.
  const std::string events = ReadText(dir + "/events.log");
  EXPECT_NE(events.find(" sigint lcm-logger"), std::string::npos) << events;
  EXPECT_EQ(events.find(" sigkill lcm-logger"), std::string::npos) << events;

  // The log reads to its very end: no partial event after the last whole one.
  const std::string log = dir + "/bus.lcmlog";
  struct stat st {};
  ASSERT_EQ(stat(log.c_str(), &st), 0) << log;
  lcm_eventlog_t* in = lcm_eventlog_create(log.c_str(), "r");
  ASSERT_NE(in, nullptr);
  int64_t events_read = 0;
  long end_of_last = 0;
  while (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(in)) {
    ++events_read;
    end_of_last = ftell(in->f);
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(in);
  EXPECT_GT(events_read, 100);
  EXPECT_EQ(end_of_last, static_cast<long>(st.st_size))
      << "the log ends inside an event: " << st.st_size - end_of_last << " bytes cut off";
  if (!::testing::Test::HasFailure())
    std::system(("rm -rf '" + dir + "' '" + dir + ".out'").c_str());
}

}  // namespace
