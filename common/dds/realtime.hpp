// Real-time scheduling for service shells. Call it in main() BEFORE creating the
// participant: the Fast DDS threads (receive, event/deadline timers) inherit the policy
// of the thread that creates them. On a shared machine this is what keeps the 10 ms
// cycle and the 15 ms deadline apart from scheduling noise (docs/dds.md).
//
//   if (auto e = kite::dds::set_realtime_priority(cfg.rt_priority); !e.empty())
//     spdlog::warn("{}", e);   // runs without RT: deadlines may fire under load
#pragma once

#include <string>

namespace kite::dds {

// SCHED_FIFO with `priority` (1..99) for the calling thread and the threads it creates
// afterwards; 0 leaves the default policy. Empty string when done, else why not.
std::string set_realtime_priority(int priority);

}  // namespace kite::dds
