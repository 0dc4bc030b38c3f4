// replay_bench_traffic: the traffic of the running system without the system, for the
// recorder cost and missed-deadline figures (bench/replay/bench.sh, docs/replay.md).
//
//   replay_bench_traffic pub SECONDS [PRIO [CPU]]
//                                      every periodic topic at 100 Hz (heading command
//                                      with H = 30 sequences), model/parameters at 2 Hz,
//                                      reference path (400 points) and limits once,
//                                      health at 1 Hz; prints published=N and the time
//                                      each write() took (write_us_p50/p99/max,
//                                      writes_over_1ms / 5ms): does a matched recorder
//                                      make the writers slower? PRIO: SCHED_FIFO of the
//                                      publisher (as a service), CPU: its affinity
//   replay_bench_traffic sub SECONDS   readers of every periodic topic with the registry
//                                      deadline; prints received=N missed_deadlines=M
#include "dds/messages.hpp"
#include "dds/participant.hpp"
#include "stats/percentile.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace {

// Each write() timed [us] into a preallocated vector.
struct WriteTimes {
  std::vector<uint32_t> us;
  template <class F>
  void time(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto dt = std::chrono::steady_clock::now() - t0;
    us.push_back(
        static_cast<uint32_t>(std::chrono::duration_cast<std::chrono::microseconds>(dt).count()));
  }
  void print() {
    if (us.empty()) return;
    std::sort(us.begin(), us.end());
    const auto q = [&](double p) { return kite::stats::percentile_of_sorted(us, p); };
    const auto over = [&](uint32_t t) {
      return static_cast<long>(us.end() - std::upper_bound(us.begin(), us.end(), t));
    };
    std::printf(
        "writes=%zu\nwrite_us_p50=%u\nwrite_us_p99=%u\nwrite_us_max=%u\n"
        "writes_over_1ms=%ld\nwrites_over_5ms=%ld\n",
        us.size(), q(0.5), q(0.99), us.back(), over(1000), over(5000));
  }
};

int pub(kite::dds::Participant& p, double seconds) {
  using namespace kite::dds;  // NOLINT(google-build-using-namespace)
  auto meas = MeasurementWriter::create(p, kMeasurement);
  auto state = KiteStateWriter::create(p, kKiteState);
  auto head = HeadingCommandWriter::create(p, kHeadingCommand);
  auto steer = SteeringCommandWriter::create(p, kSteeringCommand);
  auto truth = SimTruthWriter::create(p, kSimTruth);
  auto params = ModelParametersWriter::create(p, kModelParameters);
  auto path = ReferencePathWriter::create(p, kReferencePath);
  auto limits = TrackingLimitsWriter::create(p, kTrackingLimits);
  auto health = HealthWriter::create(p, kHealth);
  if (!meas || !state || !head || !steer || !truth || !params || !path || !limits || !health) {
    std::fprintf(stderr, "writer creation failed\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  kite_msgs::ReferencePath rp;
  rp.points().resize(400);
  (*path)->write(rp);
  kite_msgs::TrackingLimits tl;
  (*limits)->write(tl);
  kite_msgs::Measurement m;
  kite_msgs::KiteState s;
  kite_msgs::HeadingCommand h;
  h.delay_prediction().resize(25);
  h.predicted_trajectory().resize(30);
  h.u_opt().resize(30);
  h.du_opt().resize(30);
  kite_msgs::SteeringCommand sc;
  kite_msgs::SimTruth st;
  kite_msgs::ModelParameters mp;
  kite_msgs::Health hl;
  hl.service("bench");
  const long n = static_cast<long>(seconds * 100.0);
  WriteTimes wt;
  wt.us.reserve(static_cast<size_t>(n) * 5 + 16);
  uint64_t published = 2;
  auto next = std::chrono::steady_clock::now();
  for (long i = 0; i < n; ++i) {
    const uint64_t seq = static_cast<uint64_t>(i);
    m.header().seq(seq);
    m.theta(0.001 * static_cast<double>(i));
    wt.time([&] { (*meas)->write(m); });
    s.header().seq(seq);
    wt.time([&] { (*state)->write(s); });
    h.header().seq(seq);
    wt.time([&] { (*head)->write(h); });
    sc.header().seq(seq);
    wt.time([&] { (*steer)->write(sc); });
    st.header().seq(seq);
    wt.time([&] { (*truth)->write(st); });
    published += 5;
    if (i % 50 == 0) {
      mp.header().seq(seq);
      (*params)->write(mp);
      ++published;
    }
    if (i % 100 == 0) {
      hl.header().seq(seq);
      (*health)->write(hl);
      ++published;
    }
    next += std::chrono::milliseconds(10);
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::printf("published=%" PRIu64 "\n", published);
  wt.print();
  return 0;
}

int sub(kite::dds::Participant& p, double seconds) {
  using namespace kite::dds;  // NOLINT(google-build-using-namespace)
  auto meas = MeasurementReader::create(p, kMeasurement);
  auto state = KiteStateReader::create(p, kKiteState);
  auto head = HeadingCommandReader::create(p, kHeadingCommand);
  auto steer = SteeringCommandReader::create(p, kSteeringCommand);
  auto truth = SimTruthReader::create(p, kSimTruth);
  if (!meas || !state || !head || !steer || !truth) {
    std::fprintf(stderr, "reader creation failed\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const ReaderBase* all[] = {meas->get(), state->get(), head->get(), steer->get(), truth->get()};
  uint64_t received = 0;
  uint64_t missed = 0;
  for (const ReaderBase* r : all) {
    received += r->received();
    missed += r->missed_deadlines();
  }
  std::printf("received=%" PRIu64 "\nmissed_deadlines=%" PRIu64 "\n", received, missed);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 5) {
    std::fprintf(stderr, "usage: replay_bench_traffic pub|sub SECONDS [PRIO [CPU]]\n");
    return 2;
  }
  const std::string role = argv[1];
  const double seconds = std::atof(argv[2]);
  // Before the participant: the DDS threads inherit policy and affinity.
  if (argc >= 5) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(std::atoi(argv[4]), &set);
    if (sched_setaffinity(0, sizeof(set), &set) != 0) std::fprintf(stderr, "affinity refused\n");
  }
  if (argc >= 4 && std::atoi(argv[3]) > 0) {
    sched_param sp{};
    sp.sched_priority = std::atoi(argv[3]);
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0) {
      std::fprintf(stderr, "SCHED_FIFO refused\n");
    }
  }
  kite::dds::DdsSettings settings;
  auto p = kite::dds::Participant::create(settings, "replay_bench_" + role);
  if (!p) {
    std::fprintf(stderr, "%s\n", p.error().c_str());
    return 1;
  }
  return role == "pub" ? pub(**p, seconds) : sub(**p, seconds);
}
