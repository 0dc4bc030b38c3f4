// Result<T>: a value or an error message naming the culprit. Setup functions of the DDS
// layer return it instead of throwing, so a service can print the message and exit
// non-zero before it runs.
//
//   kite::dds::Result<int> parse(...) { if (bad) return kite::dds::Error{"x: must be > 0"}; return 3; }
//   auto r = parse(...);
//   if (!r) { spdlog::error("{}", r.error()); return 1; }
//   use(*r);
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace kite::dds {

struct Error {
  std::string message;
};

template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}     // NOLINT(google-explicit-constructor)
  Result(Error e) : error_(std::move(e.message)) {  // NOLINT(google-explicit-constructor)
    assert(!error_.empty() && "an Error must say what went wrong");
  }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  // Calling value() on an error is a bug (asserts).
  T& value() {
    assert(ok());
    return *value_;
  }
  const T& value() const {
    assert(ok());
    return *value_;
  }
  T& operator*() { return value(); }
  const T& operator*() const { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  // Empty when ok().
  const std::string& error() const { return error_; }

 private:
  std::optional<T> value_;
  std::string error_;
};

}  // namespace kite::dds
