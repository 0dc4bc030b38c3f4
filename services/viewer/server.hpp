// kite-viewer's HTTP + WebSocket server (Boost.Beast over Boost.Asio, one thread: the
// service thread runs the io_context in step()).
//
// Data path, never blocking a DDS callback:
//   DDS callback thread(s) --Hub::push (bounded, drops the newest when full, short lock)-->
//   server thread, every kDrainPeriod: Hub::drain -> for each subscribed client, its
//   ClientQueue (bounded; decimates the oldest 100 Hz samples) -> one async write at a time.
// A client whose write has not completed for stall_timeout_s is closed; so is one whose
// undroppable messages overflow its queue.
//
// HTTP: GET/HEAD of the operator page's files below www_dir (viewer::resolve_asset);
// WebSocket upgrade on "/" with the subprotocol foxglove.websocket.v1 (viewer/foxglove.hpp).
#pragma once

#include "mcap/cdr.hpp"
#include "replay/topic_io.hpp"
#include "viewer/client_queue.hpp"
#include "viewer/foxglove.hpp"
#include "viewer/viewer_settings.hpp"

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace spdlog {
class logger;
}  // namespace spdlog

namespace kite::viewer {

// The hand-over from DDS callbacks to the server thread. Fixed capacity; the slots keep
// their buffers, so steady state does not allocate.
class Hub {
 public:
  struct Item {
    uint16_t topic = 0;     // index into the server's topic list
    uint64_t stamp_ns = 0;  // header.stamp_ns (reception if 0)
    std::string data;       // serialized CDR incl. the encapsulation header
  };
  explicit Hub(size_t capacity);
  void push(uint16_t topic, const replay::SampleView& v);
  // Calls fn for every item pushed since the last drain, in push order, outside the lock.
  template <class Fn>
  size_t drain(Fn&& fn) {
    size_t n = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      n = n_pending_;
      pending_.swap(draining_);
      n_pending_ = 0;
    }
    for (size_t i = 0; i < n; ++i) fn(draining_[i]);
    return n;
  }
  uint64_t dropped() const;
  uint64_t pushed() const;

 private:
  mutable std::mutex mutex_;
  std::vector<Item> pending_;
  std::vector<Item> draining_;
  size_t n_pending_ = 0;
  uint64_t dropped_ = 0;
  uint64_t pushed_ = 0;
};

// One project topic as the server offers it: a cdr channel and its json twin.
struct TopicChannels {
  Channel cdr;
  Channel json;
  bool periodic = true;  // 100 Hz topic: decimated; else latched and never dropped
  mcap::ChannelDecoder decoder;
};

struct ServerStats {
  uint64_t clients_total = 0;
  uint64_t clients_closed_stalled = 0;
  uint64_t clients_closed_overflow = 0;
  uint64_t messages_sent = 0;
  uint64_t messages_dropped = 0;  // decimated in client queues
  uint64_t hub_dropped = 0;
};

class Server {
 public:
  static constexpr std::chrono::milliseconds kDrainPeriod{5};

  Server(const ViewerSettings& settings, std::string www_dir, std::vector<TopicChannels> topics,
         std::shared_ptr<spdlog::logger> log);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds and listens; "" or the reason (address in use, not permitted, ...).
  std::string start();
  // Runs the server's handlers for at most `d` (the service's step()).
  void run_for(std::chrono::milliseconds d);
  void stop();
  Hub& hub();
  ServerStats stats() const;
  int clients() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace kite::viewer
