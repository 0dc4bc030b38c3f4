// security_probe: the test program of tests/security (docs/security.md). Every participant
// comes from the project's factory (loopback profile); the modes differ only in their
// DDS Security settings.
//
//   security_probe rogue  --domain D --seconds S
//       INSECURE ROGUE, TEST ONLY: a participant WITHOUT the security properties
//       (dds.security.enabled = false: no identity, no permissions), as an attacker on the
//       control network would be. Writes steering/command (delta = -1 m), guidance/
//       heading_command (gamma = pi, stamped 10^6 s ahead) and kite/measurement (stamped
//       10^6 s ahead) at 100 Hz. Prints the largest number of matched readers per topic.
//   security_probe write  --domain D --seconds S --keystore DIR --identity NAME --topic T
//       A secured participant of identity NAME tries to publish T (junk values as above).
//       Exit 3 when the writer cannot be created (access control refused it), else the
//       largest matched-reader count is printed and exit 0.
//   security_probe dump-state --domain D --seconds S --keystore DIR --identity NAME
//       Subscribes kite/state and prints the 8 bytes (hex, as serialized) of the theta of
//       every sample received, one a line: the known values a capture is searched for;
//       on stderr the time from participant creation to the first sample (discovery).
//       Without --keystore: an unsecured subscriber (for the same figure unsecured).
#include "dds/endpoint.hpp"
#include "dds/messages.hpp"
#include "dds/participant.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

namespace {

using Clock = std::chrono::steady_clock;
constexpr int64_t kFutureNs = 1000000LL * 1000000000LL;  // 10^6 s

struct Args {
  std::string mode;
  uint32_t domain = 0;
  double seconds = 5.0;
  std::string keystore;
  std::string identity;
  std::string topic;
};

int usage() {
  std::fprintf(stderr,
               "usage: security_probe rogue|write|dump-state --domain D --seconds S "
               "[--keystore DIR --identity NAME] [--topic T]\n");
  return 2;
}

template <class W>
void note_matched(const W& w, int* best) {
  if (w && w->matched_readers() > *best) *best = w->matched_readers();
}

int run_writers(kite::dds::Participant& p, const Args& a, bool steer, bool head, bool meas) {
  namespace d = kite::dds;
  std::unique_ptr<d::SteeringCommandWriter> sw;
  std::unique_ptr<d::HeadingCommandWriter> hw;
  std::unique_ptr<d::MeasurementWriter> mw;
  if (steer) {
    auto w = d::SteeringCommandWriter::create(p, d::kSteeringCommand);
    if (!w) {
      std::printf("refused steering/command: %s\n", w.error().c_str());
      return 3;
    }
    sw = std::move(*w);
  }
  if (head) {
    auto w = d::HeadingCommandWriter::create(p, d::kHeadingCommand);
    if (!w) {
      std::printf("refused guidance/heading_command: %s\n", w.error().c_str());
      return 3;
    }
    hw = std::move(*w);
  }
  if (meas) {
    auto w = d::MeasurementWriter::create(p, d::kMeasurement);
    if (!w) {
      std::printf("refused kite/measurement: %s\n", w.error().c_str());
      return 3;
    }
    mw = std::move(*w);
  }
  int ms = 0, mh = 0, mm = 0;
  kite_msgs::SteeringCommand s;
  kite_msgs::HeadingCommand h;
  kite_msgs::Measurement m;
  const auto end = Clock::now() + std::chrono::duration<double>(a.seconds);
  uint32_t seq = 0;
  auto next = Clock::now();
  while (Clock::now() < end) {
    const int64_t future = kite::dds::now_ns() + kFutureNs;
    ++seq;
    if (sw) {
      s.header().stamp_ns(future);
      s.header().seq(seq);
      s.delta(-1.0);
      sw->write(s);
      note_matched(sw, &ms);
    }
    if (hw) {
      h.header().stamp_ns(future);
      h.header().seq(seq);
      h.gamma_cmd(M_PI);
      hw->write(h);
      note_matched(hw, &mh);
    }
    if (mw) {
      m.header().stamp_ns(future);
      m.header().seq(seq);
      m.frame_seq(seq);
      m.theta(0.01);
      m.phi(0.0);
      m.r(100.0);
      mw->write(m);
      note_matched(mw, &mm);
    }
    next += std::chrono::milliseconds(10);
    std::this_thread::sleep_until(next);
  }
  std::printf(
      "matched_readers steering/command=%d guidance/heading_command=%d "
      "kite/measurement=%d\n",
      ms, mh, mm);
  std::fflush(stdout);
  return 0;
}

int dump_state(kite::dds::Participant& p, const Args& a, Clock::time_point t_created) {
  namespace d = kite::dds;
  auto r = d::KiteStateReader::create(p, d::kKiteState, d::ReaderMode::kWait);
  if (!r) {
    std::fprintf(stderr, "%s\n", r.error().c_str());
    return 1;
  }
  kite_msgs::KiteState s;
  const auto end = Clock::now() + std::chrono::duration<double>(a.seconds);
  int n = 0;
  while (Clock::now() < end) {
    while ((*r)->take_latest(s) > 0) {
      if (n == 0) {
        // Discovery time: participant creation to the first sample (matching, and with
        // security the authentication handshake and the key exchange).
        std::fprintf(stderr,
                     "dump-state: first kite/state sample %.1f ms after participant creation\n",
                     std::chrono::duration<double, std::milli>(Clock::now() - t_created).count());
      }
      unsigned char b[8];
      const double theta = s.theta();
      std::memcpy(b, &theta, 8);  // CDR little-endian = this machine's order
      for (unsigned char c : b) std::printf("%02x", c);
      std::printf("\n");
      ++n;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::fprintf(stderr, "dump-state: %d samples\n", n);
  return n > 0 ? 0 : 4;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  Args a;
  a.mode = argv[1];
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--domain")
      a.domain = static_cast<uint32_t>(std::atoi(v));
    else if (k == "--seconds")
      a.seconds = std::atof(v);
    else if (k == "--keystore")
      a.keystore = v;
    else if (k == "--identity")
      a.identity = v;
    else if (k == "--topic")
      a.topic = v;
    else
      return usage();
  }
  kite::dds::DdsSettings s;
  s.domain_id = a.domain;
  std::string name = "security_probe";
  if (a.mode == "rogue") {
    // INSECURE ROGUE, TEST ONLY: no security properties at all.
    s.security.enabled = false;
    name = "insecure_rogue_test_only";
  } else if (a.mode == "dump-state" && a.keystore.empty()) {
    // Unsecured subscriber, to compare discovery times with kite-run --insecure.
    s.security.enabled = false;
  } else {
    if (a.keystore.empty() || a.identity.empty()) return usage();
    s.security.enabled = true;
    s.security.keystore = a.keystore;
    s.security.identity = a.identity;
  }
  const auto t_created = Clock::now();
  auto p = kite::dds::Participant::create(s, name);
  if (!p) {
    std::fprintf(stderr, "security_probe: %s\n", p.error().c_str());
    return 2;
  }
  if (a.mode == "rogue") return run_writers(**p, a, true, true, true);
  if (a.mode == "write") {
    return run_writers(**p, a, a.topic == "steering/command", a.topic == "guidance/heading_command",
                       a.topic == "kite/measurement");
  }
  if (a.mode == "dump-state") return dump_state(**p, a, t_created);
  return usage();
}
