#pragma once
// The shell every QuadSAG process shares: "--flag value" options with --help, stop on SIGINT or
// SIGTERM, best-effort real-time set-up. Keeps the processes' main() down to wiring.
#include <string>
#include <vector>

namespace quadsag::bus {

class CommandLine {
 public:
  // `program` names the process in messages; `summary` opens the usage text.
  CommandLine(std::string program, std::string summary);

  // A "--flag VALUE" option whose current value is the default.
  CommandLine& Option(const std::string& flag, std::string* value, const std::string& help);
  // Returns false when the process should exit now with *exit_code: 0 after --help (usage on
  // stdout), 2 for an unknown flag or a missing value (message and usage on stderr).
  bool Parse(int argc, char** argv, int* exit_code) const;
  std::string Usage() const;
  const std::string& program() const { return program_; }

 private:
  struct Flag {
    std::string name;
    std::string* value;
    std::string help;
  };
  std::string program_;
  std::string summary_;
  std::vector<Flag> flags_;
};

// SIGINT and SIGTERM make StopRequested() true (and interrupt a blocking Bus::Handle).
void InstallStopHandlers();
bool StopRequested();

// mlockall and SCHED_FIFO at `priority`; without privileges it warns on stderr and goes on.
void TryRealtime(const std::string& program, int priority);

}  // namespace quadsag::bus
