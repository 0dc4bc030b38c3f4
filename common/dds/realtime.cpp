#include "dds/realtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace kite::dds {

std::string set_realtime_priority(int priority) {
  if (priority == 0) return {};
  if (priority < 1 || priority > 99) {
    return "rt_priority = " + std::to_string(priority) + ": allowed range 0 (off) or 1..99";
  }
  sched_param p{};
  p.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (rc != 0) {
    return "SCHED_FIFO priority " + std::to_string(priority) + " refused: " + std::strerror(rc) +
           " (needs CAP_SYS_NICE or an rtprio limit)";
  }
  return {};
}

}  // namespace kite::dds
