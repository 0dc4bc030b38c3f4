// DataWaiter: the data-driven wait of a service loop. A WaitSet on the data-available
// StatusCondition of one or more readers created in ReaderMode::kWait, with a timeout and
// a wake-up for shutdown (signal handler thread -> wake()). One waiting thread only
// (a Fast DDS WaitSet refuses a second concurrent waiter).
//
//   kite::dds::DataWaiter waiter;
//   if (auto e = waiter.add(*reader); !e.empty()) { ...; return 1; }
//   switch (waiter.wait(std::chrono::milliseconds(15))) {
//     case kite::dds::WaitResult::kData: reader->take_latest(sample); break;
//     case kite::dds::WaitResult::kTimeout: /* fallback */ break;
//     case kite::dds::WaitResult::kWoken: /* stop requested */ break;
//   }
#pragma once

#include "dds/endpoint.hpp"

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>

#include <chrono>
#include <string>

namespace kite::dds {

enum class WaitResult { kData, kTimeout, kWoken };

class DataWaiter {
 public:
  DataWaiter();
  ~DataWaiter();
  DataWaiter(const DataWaiter&) = delete;
  DataWaiter& operator=(const DataWaiter&) = delete;

  // Attaches the reader's data-available condition. Setup only. Empty string when fine;
  // refuses kLatestBox readers (their callback consumes the data-available status).
  std::string add(ReaderBase& reader);
  // Blocks until an attached reader has data, wake() was called, or `timeout` passed.
  // A pending wake() is consumed (returns kWoken once).
  WaitResult wait(std::chrono::nanoseconds timeout);
  // Any thread: makes the current or next wait() return kWoken.
  void wake();

 private:
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::GuardCondition guard_;
  eprosima::fastdds::dds::ConditionSeq active_;
  std::vector<ReaderBase*> readers_;
};

}  // namespace kite::dds
