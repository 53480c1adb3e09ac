#include "quadsag/bus/process.hpp"

#include <csignal>
#include <cstdio>

#include "quadsag/bus/realtime.hpp"

namespace quadsag::bus {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnStopSignal(int) { g_stop = 1; }

}  // namespace

CommandLine::CommandLine(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

CommandLine& CommandLine::Option(const std::string& flag, std::string* value,
                                 const std::string& help) {
  flags_.push_back({flag, value, help});
  return *this;
}

std::string CommandLine::Usage() const {
  std::string u = "usage: " + program_ + " [options]\n" + summary_ + "\n";
  for (const auto& f : flags_) {
    std::string left = "  " + f.name + " VALUE";
    left.resize(std::max<std::size_t>(left.size() + 2, 24), ' ');
    u += left + f.help;
    if (!f.value->empty()) u += " (default " + *f.value + ")";
    u += "\n";
  }
  return u;
}

bool CommandLine::Parse(int argc, char** argv, int* exit_code) const {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(Usage().c_str(), stdout);
      *exit_code = 0;
      return false;
    }
    const Flag* flag = nullptr;
    for (const auto& f : flags_)
      if (f.name == arg) flag = &f;
    if (flag == nullptr || i + 1 >= argc) {
      std::fprintf(stderr, "%s: %s '%s'\n%s", program_.c_str(),
                   flag == nullptr ? "unknown argument" : "missing value for", arg.c_str(),
                   Usage().c_str());
      *exit_code = 2;
      return false;
    }
    *flag->value = argv[++i];
  }
  return true;
}

void InstallStopHandlers() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

bool StopRequested() { return g_stop != 0; }

void TryRealtime(const std::string& program, int priority) {
  std::string error;
  if (!LockMemory(&error)) std::fprintf(stderr, "%s: warning: %s\n", program.c_str(), error.c_str());
  if (!SetRealtimePriority(priority, &error))
    std::fprintf(stderr, "%s: warning: %s\n", program.c_str(), error.c_str());
}

}  // namespace quadsag::bus
