#include "batch_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

namespace fs = std::filesystem;

namespace quadsag::run {
namespace {

// fork + exec argv with stdout/stderr redirected; the child's pid, or -1.
pid_t Spawn(const std::vector<std::string>& argv_in, const std::string& out_file,
            const std::string& err_file) {
  std::vector<std::string> args = argv_in;
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err =
        err_file == out_file ? out : open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) dup2(out, STDOUT_FILENO);
    if (err >= 0) dup2(err, STDERR_FILENO);
    ExecOrExit(args);
  }
  return pid;
}

}  // namespace

std::string DescribeWaitStatus(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return "killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  return "status " + std::to_string(status);
}

std::string TailLines(const std::string& file, int n) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  std::string out;
  for (std::size_t i = lines.size() > static_cast<std::size_t>(n) ? lines.size() - n : 0;
       i < lines.size(); ++i)
    out += (out.empty() ? "" : " | ") + lines[i];
  return out;
}

std::vector<RunRecord> RunJobs(const std::vector<RunJob>& jobs, const RunnerOptions& opt,
                               const std::function<void(std::size_t, RunRecord*)>& on_done) {
  auto interrupted = [&] { return opt.interrupted && opt.interrupted->load(); };
  auto label = [&](std::size_t i) {
    return jobs[i].label.empty() ? fs::path(jobs[i].file).stem().string() : jobs[i].label;
  };
  const int slots = std::max(1, opt.jobs);
  std::vector<RunRecord> records(jobs.size());
  std::map<pid_t, std::size_t> running;
  std::vector<int> slot_of(jobs.size(), 0);
  std::vector<bool> slot_busy(slots, false);
  std::size_t next = 0, done = 0;
  std::error_code ec;
  while (done < jobs.size()) {
    while (!interrupted() && next < jobs.size() && static_cast<int>(running.size()) < slots) {
      const std::size_t i = next++;
      int slot = 0;
      while (slot_busy[slot]) ++slot;
      slot_busy[slot] = true;
      slot_of[i] = slot;
      const std::string& dir = jobs[i].dir;
      fs::create_directories(dir, ec);
      // A port per slot: where no namespace can be made, parallel runs still get their own bus.
      const std::string url =
          "udpm://239.255.76.67:" + std::to_string(7700 + slot) + "?ttl=0&recv_buf_size=4194304";
      std::vector<std::string> args = {opt.self, "run",       jobs[i].file, "--log",
                                       dir,      "--lcm-url", url};
      if (jobs[i].seed) args.insert(args.end(), {"--seed", std::to_string(*jobs[i].seed)});
      if (opt.realtime) args.push_back("--realtime");
      if (opt.wall_timeout_s) {
        args.insert(args.end(), {"--wall-timeout", std::to_string(*opt.wall_timeout_s)});
      }
      const pid_t pid = Spawn(args, dir + "/run.json", dir + "/run.err");
      if (pid < 0) {
        records[i].scenario = label(i);
        records[i].file = jobs[i].file;
        records[i].seed = jobs[i].seed;
        records[i].result = "error";
        records[i].reason = std::string("fork: ") + std::strerror(errno);
        slot_busy[slot] = false;
        ++done;
        if (on_done) on_done(i, &records[i]);
        continue;
      }
      running[pid] = i;
    }
    if (running.empty()) break;  // interrupted with nothing left running
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) {
        if (interrupted())
          for (const auto& [p, i] : running) kill(p, SIGINT);  // each run stops its graph
        continue;
      }
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    slot_busy[slot_of[i]] = false;
    ++done;
    const std::string& dir = jobs[i].dir;
    std::ifstream in(dir + "/run.json");
    std::string line, last;
    while (std::getline(in, line))
      if (!line.empty()) last = line;
    RunRecord r;
    if (!FromJson(last, &r)) {
      r.scenario = label(i);
      r.file = jobs[i].file;
      r.seed = jobs[i].seed;
      r.result = "error";
      r.closes_known = false;  // nothing was counted
      r.reason = "the run printed no result (" + DescribeWaitStatus(status) +
                 "): " + TailLines(dir + "/run.err", 2);
    }
    records[i] = r;
    if (on_done) on_done(i, &records[i]);
    std::fprintf(stderr, "[%zu/%zu] %s%s: %s (%.0f s wall) %s\n", done, jobs.size(),
                 r.scenario.c_str(), r.seed ? ("@" + std::to_string(*r.seed)).c_str() : "",
                 r.result.c_str(), r.wall_time, r.reason.c_str());
  }
  records.resize(std::min(records.size(), next));
  return records;
}

std::vector<int> RunCommands(const std::vector<std::vector<std::string>>& argvs,
                             const std::vector<std::string>& logs, int jobs) {
  std::vector<int> status(argvs.size(), -1);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  while (next < argvs.size() || !running.empty()) {
    while (next < argvs.size() && static_cast<int>(running.size()) < std::max(1, jobs)) {
      const std::size_t i = next++;
      const pid_t pid = Spawn(argvs[i], logs[i], logs[i]);
      if (pid > 0) running[pid] = i;
    }
    if (running.empty()) continue;
    int st = 0;
    const pid_t pid = waitpid(-1, &st, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    status[it->second] = st;
    running.erase(it);
  }
  return status;
}

}  // namespace quadsag::run
