// Issue 17: one bad HEARTBEAT killed the launcher and with it the graph. The real quadsag_launch
// runs a graph in its own network namespace with a sender of malformed heartbeats in it
// (quadsag_hostile_sender: negative string lengths, 20,000,000 counters, truncated, wrong
// fingerprint, garbage); the launcher must keep running, still see the good heartbeats that make
// a later process ready, and end the launch normally.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(HostileLauncher, MalformedHeartbeatsDoNotStopTheLauncher) {
  if (std::system("unshare --net true 2>/dev/null") != 0 &&
      std::system("unshare --net --map-root-user true 2>/dev/null") != 0)
    GTEST_SKIP() << "no network namespace can be created here (unshare --net refused)";
  char tmpl[] = "/tmp/quadsag-hostile-launcher-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl, run_dir = dir + "/run", graph = dir + "/graph.yaml";
  std::ofstream(graph) << "name: hostile\nprocesses:\n"
                       << "  - {name: a, command: [" << QUADSAG_HEARTBEAT_NODE
                       << ", --name, a, --rate, \"20\"], ready: heartbeat}\n"
                       << "  - {name: evil, command: [" << QUADSAG_HOSTILE_SENDER
                       << ", --channel, HEARTBEAT, --type, heartbeat_t, --rate, \"1000\"],"
                       << " depends_on: [a], ready: started}\n"
                       << "  - {name: b, command: [" << QUADSAG_HEARTBEAT_NODE
                       << ", --name, b, --rate, \"20\", --delay-s, \"1.0\"], depends_on: [evil],"
                       << " ready: heartbeat}\n";
  const std::string out = dir + "/launcher.out";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(out.c_str(), "a", stderr);
    execl(QUADSAG_LAUNCH, QUADSAG_LAUNCH, graph.c_str(), "--isolated=strict", "--run-dir",
          run_dir.c_str(), "--no-color", "--duration", "4", static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  bool exited = false;
  for (int i = 0; i < 300 && !exited; ++i) {  // 30 s at most
    exited = waitpid(pid, &status, WNOHANG) == pid;
    if (!exited) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!exited) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  const std::string output = ReadText(out), events = ReadText(run_dir + "/events.log");
  EXPECT_TRUE(exited) << output;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "launcher status " << status << "\n"
                                                             << output;
  // b became ready through a good heartbeat that came after a second of malformed ones.
  EXPECT_NE(events.find("ready b"), std::string::npos) << events;
  const std::string evil = ReadText(run_dir + "/evil.log");
  const auto at = evil.find("sent ");
  ASSERT_NE(at, std::string::npos) << evil;
  const long sent = std::atol(evil.c_str() + at + 5);
  EXPECT_GT(sent, 1000) << evil;
  std::printf("measured: the launcher survived %ld malformed heartbeats\n", sent);
  if (!HasFailure()) std::system(("rm -rf " + dir).c_str());
}

}  // namespace
