// replay_test_publisher: a stand-in for sensor_acquisition + estimator outputs in the
// replay tests. Publishes model/parameters once (reliable, transient-local), then
// kite/measurement at 100 Hz with header.seq = 0..N-1 and deterministic values, for
// --count samples, then waits --linger-ms (so late reliable acks complete) and exits.
// Prints "published=N".
//
//   replay_test_publisher --count 300 [--period-ms 10] [--linger-ms 500] [--readers 1]
//                         [--domain 0]
//   (--readers: matched kite/measurement readers to wait for, up to --wait-ms)
#include "../dds/net_args.hpp"
#include "dds/messages.hpp"
#include "dds/participant.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

int main(int argc, char** argv) {
  int count = 300;
  int period_ms = 10;
  int linger_ms = 500;
  int wait_ms = 5000;
  int readers = 1;
  int domain = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const int v = std::atoi(argv[i + 1]);
    if (k == "--count") {
      count = v;
    } else if (k == "--period-ms") {
      period_ms = v;
    } else if (k == "--linger-ms") {
      linger_ms = v;
    } else if (k == "--wait-ms") {
      wait_ms = v;
    } else if (k == "--readers") {
      readers = v;
    } else if (k == "--domain") {
      domain = v;
    }
  }
  kite::dds::DdsSettings s;
  s.domain_id = static_cast<uint32_t>(domain);
  kite::testprog::apply_keystore(s);  // KITE_DDS_KEYSTORE: secured (tests/dds/net_args.hpp)
  auto p = kite::dds::Participant::create(s, "replay_test_publisher");
  if (!p) {
    std::fprintf(stderr, "%s\n", p.error().c_str());
    return 1;
  }
  auto params = kite::dds::ModelParametersWriter::create(**p, kite::dds::kModelParameters);
  auto meas = kite::dds::MeasurementWriter::create(**p, kite::dds::kMeasurement);
  if (!params || !meas) {
    std::fprintf(stderr, "writer creation failed\n");
    return 1;
  }
  // Wait for the recorder (or any reader) so the first samples are not published into the void.
  for (int i = 0; i < wait_ms / 10 && (*meas)->matched_readers() < readers; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kite_msgs::ModelParameters mp;
  mp.params().K(0.1);
  mp.params().t_d(0.25);
  mp.params().v(25.0);
  mp.params().r(124.0);
  (*params)->write(mp);
  // Reliable config first, settled before the stream starts (as the estimator's initial
  // parameters before the first frame in the real system).
  (*params)->raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  auto next = std::chrono::steady_clock::now();
  kite_msgs::Measurement m;
  for (int i = 0; i < count; ++i) {
    m.header().stamp_ns(1'000'000'000ULL + static_cast<uint64_t>(i) * 10'000'000ULL);
    m.header().seq(static_cast<uint64_t>(i));
    m.frame_seq(static_cast<uint32_t>(i));
    const double t = 0.01 * i;
    m.theta(0.6 + 0.2 * std::sin(t));
    m.phi(0.5 * std::sin(0.5 * t));
    m.r(124.0 + 0.3 * t);
    m.line_force(3000.0 + 100.0 * std::cos(t));
    (*meas)->write(m);
    next += std::chrono::milliseconds(period_ms);
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(linger_ms));
  std::printf("published=%d\n", count);
  return 0;
}
