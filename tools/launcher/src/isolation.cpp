#include <fcntl.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "quadsag/launcher/launcher.hpp"

namespace quadsag::launcher {
namespace {

bool WriteFile(const std::string& path, const std::string& text, std::string* error) {
  const int fd = open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    *error = "cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  const bool ok = write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  if (!ok) *error = "cannot write " + path + ": " + std::strerror(errno);
  close(fd);
  return ok;
}

// Runs a short command (ip) and waits at most timeout_s for it.
bool RunCommand(const std::vector<std::string>& argv, double timeout_s, std::string* error) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    *error = std::string("fork: ") + std::strerror(errno);
    return false;
  }
  if (pid == 0) {
    execvp(args[0], args.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      *error = "'" + argv[0] + "' did not finish within " + std::to_string(timeout_s) + " s";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string cmd;
    for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
    *error = "'" + cmd + "' failed" +
             (WIFEXITED(status) && WEXITSTATUS(status) == 127 ? " (command not found)" : "");
    return false;
  }
  return true;
}

}  // namespace

Isolation EnterPrivateNetwork(std::string* error) {
  const uid_t uid = geteuid();
  const gid_t gid = getegid();
  if (uid == 0) {
    if (unshare(CLONE_NEWNET) != 0) {
      *error = std::string("unshare(CLONE_NEWNET): ") + std::strerror(errno);
      return Isolation::kUnavailable;
    }
  } else {
    // Unprivileged: a user namespace grants the capabilities the network namespace needs;
    // mapping ourselves to root inside it lets the exec'd `ip` keep them.
    if (unshare(CLONE_NEWUSER | CLONE_NEWNET) != 0) {
      *error = std::string("unshare(CLONE_NEWUSER | CLONE_NEWNET): ") + std::strerror(errno);
      return Isolation::kUnavailable;
    }
    if (!WriteFile("/proc/self/setgroups", "deny", error) ||
        !WriteFile("/proc/self/uid_map", "0 " + std::to_string(uid) + " 1", error) ||
        !WriteFile("/proc/self/gid_map", "0 " + std::to_string(gid) + " 1", error)) {
      return Isolation::kBroken;
    }
  }
  // From here on we are in the new namespace: these commands cannot touch the host.
  if (!RunCommand({"ip", "link", "set", "lo", "up", "multicast", "on"}, 5.0, error) ||
      !RunCommand({"ip", "route", "add", "224.0.0.0/4", "dev", "lo"}, 5.0, error)) {
    return Isolation::kBroken;
  }
  return Isolation::kIsolated;
}

}  // namespace quadsag::launcher
