// The DDS side of kite-replay's engine (common/replay/engine.hpp): one SampleWriter per
// replayed input (registry QoS, possibly remapped), one SampleReader per
// --lockstep-output topic whose samples are kept in arrival order for --out and
// --compare, and the monotonic clock of the timed schedule.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "dds/participant.hpp"
#include "recorder/recording_file.hpp"
#include "replay/engine.hpp"
#include "replay/topic_io.hpp"

namespace kite::replay {

// The registry (common/dds/topics.hpp) as the engine sees it.
bool registry_lookup(const std::string& topic, TopicInfo* info);

class DdsPort : public Port {
 public:
  using Received = std::vector<std::pair<std::string, recorder::QueuedSample>>;

  DdsPort(const ReplayOptions& o, const Plan& plan) : o_(o), plan_(plan) {}
  // Creates the writers and readers on `p`. Empty if fine, else the error.
  std::string open(dds::Participant& p);
  // Waits up to ReplayOptions::wait_match_s for every input to have a reader and every
  // output a writer; empty if they have, else what is missing.
  std::string wait_matched();
  // After the run: acknowledged reliable inputs, a linger for best-effort ones (a reader
  // unmatched before the last datagram arrives drops it) and for late timed outputs.
  void drain();
  // The output samples received so far, in arrival order.
  Received received() const;
  // --out: the received samples into an MCAP recording at `path` (kite-recorder's
  // format, `version` in its library field). Empty if fine, else the error.
  std::string write_out(const std::string& path, const std::string& version,
                        const dds::DdsSettings& settings) const;
  void close();

  WriteStatus write(uint16_t channel, const uint8_t* data, size_t size) override;
  WriteStatus prepare(uint16_t channel, const uint8_t* data, size_t size) override;
  WriteStatus write_prepared(uint16_t channel) override;
  std::string error(uint16_t channel) const override;
  void wait_acknowledged(uint16_t channel) override;
  void pause_us(int us) override;
  bool wait_outputs(uint64_t expected) override;
  uint64_t now_ns() override;
  void sleep_until(uint64_t t_ns) override;
  bool stop_requested() const override;

 private:
  const ReplayOptions& o_;
  const Plan& plan_;
  std::map<uint16_t, std::unique_ptr<SampleWriter>> writers_;
  std::map<std::string, std::unique_ptr<SampleReader>> readers_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, uint64_t> counts_;
  Received samples_;
};

}  // namespace kite::replay
