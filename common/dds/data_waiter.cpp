#include "dds/data_waiter.hpp"

namespace kite::dds {

namespace fdds = eprosima::fastdds::dds;

DataWaiter::DataWaiter() {
  waitset_.attach_condition(guard_);
  active_.reserve(8);
}

DataWaiter::~DataWaiter() {
  for (ReaderBase* r : readers_) waitset_.detach_condition(r->raw()->get_statuscondition());
  waitset_.detach_condition(guard_);
}

std::string DataWaiter::add(ReaderBase& reader) {
  if (reader.mode() != ReaderMode::kWait) {
    return std::string("reader of '") + reader.spec().name +
           "' was created in ReaderMode::kLatestBox; DataWaiter needs ReaderMode::kWait";
  }
  fdds::StatusCondition& c = reader.raw()->get_statuscondition();
  c.set_enabled_statuses(fdds::StatusMask::data_available());
  if (waitset_.attach_condition(c) != ReturnCode_t::RETCODE_OK) {
    return std::string("could not attach the reader of '") + reader.spec().name + "'";
  }
  readers_.push_back(&reader);
  active_.reserve(readers_.size() + 1);
  return {};
}

WaitResult DataWaiter::wait(std::chrono::nanoseconds timeout) {
  const auto ns = timeout.count() < 0 ? 0 : timeout.count();
  const eprosima::fastrtps::Duration_t d(static_cast<int32_t>(ns / 1000000000),
                                         static_cast<uint32_t>(ns % 1000000000));
  active_.clear();
  const ReturnCode_t rc = waitset_.wait(active_, d);
  if (rc != ReturnCode_t::RETCODE_OK) return WaitResult::kTimeout;
  bool woken = false;
  for (const fdds::Condition* c : active_) {
    if (c == &guard_) woken = true;
  }
  if (woken) {
    guard_.set_trigger_value(false);
    return WaitResult::kWoken;
  }
  return WaitResult::kData;
}

void DataWaiter::wake() { guard_.set_trigger_value(true); }

}  // namespace kite::dds
