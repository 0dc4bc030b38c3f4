// Test program: publishes kite/measurement at a fixed rate over the project profile.
//
//   dds_test_writer --domain D --count N [--period-ms 10] [--skip K] [--wait-match-ms 5000]
//                   [--rt-priority P] [--start-file PATH] [--allowed A,B,...]
//                   [--discovery-server [ADDR:]PORT]
//
// Waits for a matched reader (and, with --start-file, until PATH exists: matching is not
// symmetric in time, so the test creates PATH once the READER reports writer_matched and
// no sample is sent before the reader can receive it), then writes samples seq = 0..N-1 every
// period on an absolute CLOCK_MONOTONIC schedule; sample K (if given) is deliberately not written.
// stamp_ns = publish_stamp_ns = now_ns() at write. Prints key=value lines, among them
// late_writes: writes that came more than the deadline after the previous one because
// this process was descheduled (the reader's deadline then fires rightly).
#include "dds/messages.hpp"
#include "dds/realtime.hpp"
#include "dds/socket_check.hpp"
#include "net_args.hpp"

#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

long arg_long(int argc, char** argv, const char* name, long def) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], name) == 0) return std::strtol(argv[i + 1], nullptr, 10);
  }
  return def;
}

void add_ns(timespec& t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
}

}  // namespace

int main(int argc, char** argv) {
  kite::dds::DdsSettings s;
  s.domain_id = static_cast<uint32_t>(arg_long(argc, argv, "--domain", 0));
  kite::testprog::apply_network_args(argc, argv, s);
  const long count = arg_long(argc, argv, "--count", 1000);
  const long period_ms = arg_long(argc, argv, "--period-ms", 10);
  const long skip = arg_long(argc, argv, "--skip", -1);
  const long wait_match_ms = arg_long(argc, argv, "--wait-match-ms", 5000);

  // Before the participant, so that the Fast DDS threads inherit it.
  const std::string rt =
      kite::dds::set_realtime_priority(static_cast<int>(arg_long(argc, argv, "--rt-priority", 0)));
  std::printf("rt=%s\n", rt.empty() ? "ok" : rt.c_str());
  auto p = kite::dds::Participant::create(s, "dds_test_writer");
  if (!p) {
    std::fprintf(stderr, "writer: %s\n", p.error().c_str());
    return 1;
  }
  auto w = kite::dds::MeasurementWriter::create(**p, kite::dds::kMeasurement);
  if (!w) {
    std::fprintf(stderr, "writer: %s\n", w.error().c_str());
    return 1;
  }
  for (long i = 0; i < wait_match_ms && (*w)->matched_readers() == 0; ++i) {
    timespec d{0, 1000000L};
    nanosleep(&d, nullptr);
  }
  if ((*w)->matched_readers() == 0) {
    std::fprintf(stderr, "writer: no reader matched within %ld ms\n", wait_match_ms);
    return 3;
  }
  std::printf("matched=1\n");
  std::fflush(stdout);
  // Matching is not symmetric in time: wait for the go of the test (the reader matched
  // too), or without --start-file give the reader side a moment.
  if (const char* go = kite::testprog::arg_str(argc, argv, "--start-file")) {
    long waited = 0;
    for (; waited < wait_match_ms && access(go, F_OK) != 0; ++waited) {
      timespec d{0, 1000000L};
      nanosleep(&d, nullptr);
    }
    if (access(go, F_OK) != 0) {
      std::fprintf(stderr, "writer: no start file %s within %ld ms\n", go, wait_match_ms);
      return 3;
    }
  } else {
    timespec settle{0, 200000000L};
    nanosleep(&settle, nullptr);
  }

  kite_msgs::Measurement m;
  m.theta_valid(true);
  m.phi_valid(true);
  m.r_valid(true);
  m.line_force_valid(true);
  m.reel_speed_valid(true);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  long written = 0, late_writes = 0;
  timespec last_write{};
  const long deadline_ns = static_cast<long>(s.deadline_ms()) * 1000000L;
  for (long i = 0; i < count; ++i) {
    add_ns(next, period_ms * 1000000L);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    if (i == skip) continue;
    m.header().seq(static_cast<uint64_t>(i));
    m.header().stamp_ns(kite::dds::now_ns());
    m.frame_seq(static_cast<uint32_t>(i));
    m.theta(0.5 + 1e-4 * static_cast<double>(i % 1000));
    m.phi(0.1);
    m.r(150.0);
    m.line_force(3000.0);
    m.reel_speed(0.2);
    if ((*w)->write(m)) ++written;
    // Was this write later than the deadline after the previous one (the writer itself
    // descheduled)? Then the reader's deadline rightly fires.
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const long gap =
        (now.tv_sec - last_write.tv_sec) * 1000000000L + (now.tv_nsec - last_write.tv_nsec);
    if (written > 1 && i != skip + 1 && gap > deadline_ns) ++late_writes;
    last_write = now;
  }
  // Keep the participant a moment after the last write: a best-effort writer destroyed
  // right after write() can take its last sample with it (seen in dds_two_process: 999 of
  // 1000 received, only the last one missing). Over UDP the participant's removal and the
  // last datagram reach the reader on different sockets and threads; unmatched first, the
  // reader drops the sample (the same in kite-replay, docs/replay.md).
  timespec linger{0, 100000000L};
  nanosleep(&linger, nullptr);
  std::printf("written=%ld\nlate_writes=%ld\nwriter_missed_deadlines=%llu\n", written, late_writes,
              static_cast<unsigned long long>((*w)->missed_deadlines()));
  const std::string sc = kite::dds::check_udp_sockets(s.allowed_addresses);
  std::printf("socket_check=%s\n", sc.empty() ? "ok" : sc.c_str());
  std::fflush(stdout);
  return 0;
}
