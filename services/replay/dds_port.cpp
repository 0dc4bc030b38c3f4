#include "replay/dds_port.hpp"

#include <time.h>

#include <chrono>
#include <thread>

#include "dds/topics.hpp"
#include "service/service.hpp"

namespace kite::replay {

bool registry_lookup(const std::string& topic, TopicInfo* info) {
  const auto* spec = dds::find_topic(topic.c_str());
  if (spec == nullptr) return false;
  info->type_name = spec->type_name;
  info->periodic = spec->kind == dds::TopicKind::kPeriodic;
  info->config = spec->kind == dds::TopicKind::kConfig;
  return true;
}

std::string DdsPort::open(dds::Participant& p) {
  for (const auto& [id, in] : plan_.inputs) {
    const auto* spec = dds::find_topic(in.recorded_topic.c_str());
    auto w = find_type_ops(spec->type_name)->make_writer(p, *spec, in.topic);
    if (!w) return w.error();
    writers_[id] = std::move(*w);
  }
  for (const auto& t : o_.outputs) {
    const auto* spec = dds::find_topic(t.c_str());
    auto r = find_type_ops(spec->type_name)->make_reader(p, *spec, [this, t](const SampleView& v) {
      recorder::QueuedSample s;
      s.sequence = static_cast<uint32_t>(v.seq & 0xffffffffu);
      s.log_time = v.reception_ns;
      s.publish_time = v.publish_ns != 0 ? v.publish_ns : v.reception_ns;
      s.data.assign(v.data, v.data + v.size);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counts_[t];
        samples_.emplace_back(t, std::move(s));
      }
      cv_.notify_all();
    });
    if (!r) return r.error();
    readers_[t] = std::move(*r);
  }
  return {};
}

std::string DdsPort::wait_matched() {
  const uint64_t deadline = now_ns() + static_cast<uint64_t>(o_.wait_match_s * 1e9);
  std::string missing;
  while (!stop_requested()) {
    missing.clear();
    auto add = [&](const std::string& m) { missing += (missing.empty() ? "" : "; ") + m; };
    for (const auto& [id, w] : writers_) {
      if (w->matched_readers() < 1) add("no reader of '" + plan_.inputs.at(id).topic + "'");
    }
    for (const auto& [t, r] : readers_) {
      if (r->matched_writers() < 1) add("no writer of '" + t + "'");
    }
    if (missing.empty() || now_ns() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return missing;
}

void DdsPort::drain() {
  // Best-effort (periodic) inputs have no acknowledgment: linger 100 ms, or a reader can
  // lose the last sample. Over UDP the participant's removal and the last datagram reach
  // the reader on different sockets and threads, and a reader unmatched from the writer
  // first drops the sample (3 of 8 runs of replay_process before this).
  bool periodic = false;
  for (auto& [id, w] : writers_) {
    if (!plan_.inputs.at(id).info.periodic) {
      w->wait_for_acknowledgments(std::chrono::milliseconds(1000));
    } else {
      periodic = true;
    }
  }
  if (!o_.outputs.empty() && !o_.lockstep) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  } else if (periodic) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

DdsPort::Received DdsPort::received() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return samples_;
}

std::string DdsPort::write_out(const std::string& path, const std::string& version,
                               const dds::DdsSettings& settings) const {
  Received samples = received();
  recorder::RecordingFile f;
  mcap::WriterOptions wo;
  wo.library = "kite_mcap 0.1; kite-replay " + version;
  auto s = f.open(path, wo, {{"replay_of", o_.file}, {"lockstep", o_.lockstep ? "1" : "0"}});
  std::map<std::string, uint16_t> ch;
  for (const auto& t : o_.outputs) {
    if (s.ok()) ch[t] = f.add_topic(*dds::find_topic(t.c_str()), t, settings);
    if (s.ok() && ch[t] == 0) s = mcap::Status::error(f.error());
  }
  for (auto& [name, smp] : samples) {
    if (!s.ok()) break;
    smp.channel = ch[name];
    s = f.write(smp);
  }
  if (s.ok()) s = f.close();
  return s.ok() ? std::string() : "--out " + path + ": " + s.message;
}

void DdsPort::close() {
  readers_.clear();
  writers_.clear();
}

WriteStatus DdsPort::write(uint16_t channel, const uint8_t* data, size_t size) {
  SampleWriter& w = *writers_.at(channel);
  if (w.write(data, size)) return WriteStatus::kOk;
  return w.prepare(data, size) ? WriteStatus::kFailed : WriteStatus::kUndecodable;
}

WriteStatus DdsPort::prepare(uint16_t channel, const uint8_t* data, size_t size) {
  return writers_.at(channel)->prepare(data, size) ? WriteStatus::kOk : WriteStatus::kUndecodable;
}

WriteStatus DdsPort::write_prepared(uint16_t channel) {
  return writers_.at(channel)->write_prepared() ? WriteStatus::kOk : WriteStatus::kFailed;
}

std::string DdsPort::error(uint16_t channel) const { return writers_.at(channel)->error(); }

void DdsPort::wait_acknowledged(uint16_t channel) {
  writers_.at(channel)->wait_for_acknowledgments(std::chrono::milliseconds(1000));
}

void DdsPort::pause_us(int us) { std::this_thread::sleep_for(std::chrono::microseconds(us)); }

bool DdsPort::wait_outputs(uint64_t expected) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto timeout = std::chrono::microseconds(static_cast<int64_t>(o_.lockstep_timeout_s * 1e6));
  const bool ok = cv_.wait_for(lock, timeout, [&] {
    for (const auto& t : o_.outputs) {
      if (counts_[t] < expected) return false;
    }
    return true;
  });
  if (!ok) {  // resynchronise: a lost sample must not stall every later step
    for (const auto& t : o_.outputs) {
      if (counts_[t] < expected) counts_[t] = expected;
    }
  }
  return ok;
}

uint64_t DdsPort::now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000000000ULL + static_cast<uint64_t>(ts.tv_nsec);
}

// Sleeps until CLOCK_MONOTONIC reaches `t` [ns], in slices so that a stop is seen.
void DdsPort::sleep_until(uint64_t t) {
  constexpr uint64_t kSlice = 100'000'000;
  while (!stop_requested()) {
    const uint64_t now = now_ns();
    if (now >= t) return;
    const uint64_t until = (t - now > kSlice) ? now + kSlice : t;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(until / 1000000000ULL);
    ts.tv_nsec = static_cast<long>(until % 1000000000ULL);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }
}

bool DdsPort::stop_requested() const { return service::stop_requested(); }

}  // namespace kite::replay
