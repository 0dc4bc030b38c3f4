// Test program: reads kite/measurement with the project wrappers (ReaderMode::kWait and
// DataWaiter), measures one-way latency from the header stamps and watches deadlines.
//
//   dds_test_reader --domain D [--timeout-ms 20000] [--linger-ms 300] [--rt-priority P]
//                   [--watch-seq K] [--allowed A,B,...] [--discovery-server [ADDR:]PORT]
//
// Runs until `linger-ms` after the last sample (once one arrived) or `timeout-ms`.
// Prints key=value lines: ready (entities exist), writer_matched (printed once, when this
// reader has matched a writer: the test's go for the writer), then at the end
//   received, first_seq / last_seq, seq_gaps (missing sequence numbers),
//   missed_deadlines_while_streaming (deadline misses between the first and the last sample),
//   missed_deadlines_total, jitter_events (upper bound of the misses that late samples explain: per
//   sample, the number of effective deadlines in [previous publish stamp, this arrival]; 0 means
//   every sample came within the deadline of its predecessor's publication),
//   notice_after_last_ms (from the last sample to the first deadline miss after it, -1
//   if none), latency_p50_us / p99 / max (now_ns() at take - header.publish_stamp_ns),
//   socket_check (ok or the offending socket), udp_sockets (address:port list),
//   missed_across_watch (with --watch-seq K: deadline misses between the last sample
//   before seq K and the first after it).
#include "dds/data_waiter.hpp"
#include "dds/messages.hpp"
#include "dds/realtime.hpp"
#include "dds/socket_check.hpp"
#include "net_args.hpp"
#include "stats/percentile.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

long arg_long(int argc, char** argv, const char* name, long def) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], name) == 0) return std::strtol(argv[i + 1], nullptr, 10);
  }
  return def;
}

double percentile_us(const std::vector<int64_t>& v, double q) {
  if (v.empty()) return -1.0;
  return static_cast<double>(kite::stats::percentile(v, q)) * 1e-3;
}

}  // namespace

int main(int argc, char** argv) {
  kite::dds::DdsSettings s;
  s.domain_id = static_cast<uint32_t>(arg_long(argc, argv, "--domain", 0));
  kite::testprog::apply_network_args(argc, argv, s);
  const auto timeout_ns =
      static_cast<uint64_t>(arg_long(argc, argv, "--timeout-ms", 20000)) * 1000000ull;
  const auto linger_ns =
      static_cast<uint64_t>(arg_long(argc, argv, "--linger-ms", 300)) * 1000000ull;
  const long watch_seq = arg_long(argc, argv, "--watch-seq", -1);

  // Before the participant, so that the Fast DDS threads inherit it.
  const std::string rt =
      kite::dds::set_realtime_priority(static_cast<int>(arg_long(argc, argv, "--rt-priority", 0)));
  std::printf("rt=%s\n", rt.empty() ? "ok" : rt.c_str());
  auto p = kite::dds::Participant::create(s, "dds_test_reader");
  if (!p) {
    std::fprintf(stderr, "reader: %s\n", p.error().c_str());
    return 1;
  }
  auto r = kite::dds::MeasurementReader::create(**p, kite::dds::kMeasurement,
                                                kite::dds::ReaderMode::kWait);
  if (!r) {
    std::fprintf(stderr, "reader: %s\n", r.error().c_str());
    return 1;
  }
  kite::dds::DataWaiter waiter;
  if (const std::string e = waiter.add(**r); !e.empty()) {
    std::fprintf(stderr, "reader: %s\n", e.c_str());
    return 1;
  }
  std::printf("ready=1\n");
  std::fflush(stdout);

  std::vector<int64_t> latency_ns;
  latency_ns.reserve(100000);
  kite_msgs::Measurement m;
  const uint64_t start = kite::dds::now_ns();
  uint64_t received = 0, gaps = 0, last_seq = 0, last_sample_ns = 0;
  uint64_t missed_at_first = 0, missed_at_last = 0, last_publish_ns = 0;
  // Deadline misses that late delivery explains (see the header comment).
  uint64_t jitter_events = 0;
  const uint64_t effective_deadline_ns = (s.deadline_ms() - 1) * 1000000ull;
  int64_t notice_ns = -1;
  // Deadline misses between the last sample before and the first sample after seq
  // watch_seq (the one the writer skips): -1 until both were seen.
  long long missed_before_watch = -1, missed_across_watch = -1;
  uint64_t first_seq = 0;
  bool writer_matched = false;
  while (true) {
    const uint64_t now = kite::dds::now_ns();
    if (!writer_matched && (*r)->matched_writers() > 0) {
      writer_matched = true;
      std::printf("writer_matched=1\n");
      std::fflush(stdout);
    }
    if (now - start > timeout_ns) break;
    if (received > 0 && now - last_sample_ns > linger_ns) break;
    if (waiter.wait(std::chrono::milliseconds(1)) == kite::dds::WaitResult::kData) {
      const int n = (*r)->take_latest(m);
      if (n > 0) {
        const uint64_t t = kite::dds::now_ns();
        const uint64_t pub = m.header().publish_stamp_ns();
        latency_ns.push_back(static_cast<int64_t>(t - pub));
        if (received > 0) {
          // Upper bound of the DDS arrival gap of this sample: it arrived at most at t and
          // the previous one at least at its publish stamp. Each effective deadline
          // (requested - 1 ms, see settings.hpp) in it may rightly fire once.
          jitter_events += (t - last_publish_ns) / effective_deadline_ns;
        }
        last_publish_ns = pub;
        if (received == 0) {
          first_seq = m.header().seq();
          missed_at_first = (*r)->missed_deadlines();
        } else if (m.header().seq() > last_seq + 1) {
          gaps += m.header().seq() - last_seq - 1;
          std::fprintf(stderr, "gap: after seq %llu got %llu, %.1f ms after the previous sample\n",
                       static_cast<unsigned long long>(last_seq),
                       static_cast<unsigned long long>(m.header().seq()),
                       static_cast<double>(t - last_sample_ns) * 1e-6);
        } else if (t - last_sample_ns > 15000000ull) {
          std::fprintf(stderr, "slow: seq %llu arrived %.1f ms after the previous sample\n",
                       static_cast<unsigned long long>(m.header().seq()),
                       static_cast<double>(t - last_sample_ns) * 1e-6);
        }
        received += static_cast<uint64_t>(n);
        if (watch_seq >= 0) {
          const auto q = static_cast<long>(m.header().seq());
          if (q < watch_seq) {
            missed_before_watch = static_cast<long long>((*r)->missed_deadlines());
          } else if (q > watch_seq && missed_across_watch < 0 && missed_before_watch >= 0) {
            missed_across_watch =
                static_cast<long long>((*r)->missed_deadlines()) - missed_before_watch;
          }
        }
        last_seq = m.header().seq();
        last_sample_ns = t;
        missed_at_last = (*r)->missed_deadlines();
        notice_ns = -1;
        continue;
      }
    }
    // After the last sample: when did the first deadline miss come?
    if (received > 0 && notice_ns < 0 && (*r)->missed_deadlines() > missed_at_last) {
      notice_ns = static_cast<int64_t>((*r)->last_missed_deadline_ns() - last_sample_ns);
    }
  }
  std::printf("received=%llu\nseq_gaps=%llu\n", static_cast<unsigned long long>(received),
              static_cast<unsigned long long>(gaps));
  if (received > 0) {
    std::printf("first_seq=%llu\nlast_seq=%llu\n", static_cast<unsigned long long>(first_seq),
                static_cast<unsigned long long>(last_seq));
  }
  std::printf("missed_deadlines_while_streaming=%llu\nmissed_deadlines_total=%llu\n",
              static_cast<unsigned long long>(missed_at_last - missed_at_first),
              static_cast<unsigned long long>((*r)->missed_deadlines()));
  std::printf("jitter_events=%llu\n", static_cast<unsigned long long>(jitter_events));
  if (watch_seq >= 0) std::printf("missed_across_watch=%lld\n", missed_across_watch);
  std::printf("notice_after_last_ms=%.3f\n",
              notice_ns < 0 ? -1.0 : static_cast<double>(notice_ns) * 1e-6);
  std::printf("latency_p50_us=%.1f\nlatency_p99_us=%.1f\nlatency_max_us=%.1f\n",
              percentile_us(latency_ns, 0.5), percentile_us(latency_ns, 0.99),
              percentile_us(latency_ns, 1.0));
  const std::string sc = kite::dds::check_udp_sockets(s.allowed_addresses);
  std::printf("socket_check=%s\n", sc.empty() ? "ok" : sc.c_str());
  std::string list;
  if (auto socks = kite::dds::udp_sockets_of_this_process()) {
    for (const auto& u : *socks) list += u.local_address + ":" + std::to_string(u.local_port) + " ";
  }
  std::printf("udp_sockets=%s\n", list.c_str());
  std::fflush(stdout);
  return 0;
}
