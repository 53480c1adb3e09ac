#pragma once
// Real-time set-up for control processes: lock memory so page faults cannot stall a tick, and
// ask for a FIFO priority. Both are best effort: without privileges they fail with a message and
// the process runs on (a development machine is not a real-time one).
#include <string>

namespace quadsag::bus {

// mlockall(MCL_CURRENT | MCL_FUTURE). Returns false and sets *error when not permitted.
bool LockMemory(std::string* error);
// SCHED_FIFO at `priority` (1..99) for the calling thread.
bool SetRealtimePriority(int priority, std::string* error);

}  // namespace quadsag::bus
