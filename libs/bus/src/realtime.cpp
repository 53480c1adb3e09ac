#include "quadsag/bus/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace quadsag::bus {

bool LockMemory(std::string* error) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return true;
  if (error) *error = std::string("mlockall failed: ") + std::strerror(errno);
  return false;
}

bool SetRealtimePriority(int priority, std::string* error) {
  sched_param param{};
  param.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (rc == 0) return true;
  if (error) *error = std::string("SCHED_FIFO priority ") + std::to_string(priority) +
                      " refused: " + std::strerror(rc);
  return false;
}

}  // namespace quadsag::bus
