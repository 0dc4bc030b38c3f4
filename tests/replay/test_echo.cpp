// replay_test_echo: a small data-driven "service under test" for the lockstep tests.
// For every kite/measurement it publishes one kite/state with the measurement's header
// (derive_header) and values that depend on ALL previous inputs and on model/parameters
// (a running filter), so a lost, reordered or extra input changes every later output.
// --bias X adds X to theta: the "deliberate change to a core" of the tests.
// Runs until SIGTERM/SIGINT or --max N outputs.
//
//   replay_test_echo [--bias 0.0] [--max 0]
#include "../dds/net_args.hpp"
#include "dds/messages.hpp"
#include "dds/participant.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  double bias = 0.0;
  long max = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--bias") bias = std::atof(argv[i + 1]);
    if (k == "--max") max = std::atol(argv[i + 1]);
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  kite::dds::DdsSettings s;
  kite::testprog::apply_keystore(s);  // KITE_DDS_KEYSTORE: secured (tests/dds/net_args.hpp)
  auto p = kite::dds::Participant::create(s, "replay_test_echo");
  if (!p) {
    std::fprintf(stderr, "%s\n", p.error().c_str());
    return 1;
  }
  // Its own measurement reader: deep history, no data-sharing, so that a late wake-up on
  // a loaded machine loses no input of the live run (the recording is the reference).
  namespace f = eprosima::fastdds::dds;
  auto topic =
      (*p)->topic(kite::dds::kMeasurement, f::TypeSupport(new kite_msgs::MeasurementPubSubType()));
  if (!topic) {
    std::fprintf(stderr, "%s\n", topic.error().c_str());
    return 1;
  }
  f::DataReaderQos q = kite::dds::reader_qos(kite::dds::kMeasurement, (*p)->settings());
  q.history().depth = 100;
  q.data_sharing().off();
  f::DataReader* meas = (*p)->subscriber(kite::dds::kMeasurement)->create_datareader(*topic, q);
  auto params = kite::dds::ModelParametersReader::create(**p, kite::dds::kModelParameters);
  auto state = kite::dds::KiteStateWriter::create(**p, kite::dds::kKiteState);
  if (meas == nullptr || !params || !state) {
    std::fprintf(stderr, "endpoint creation failed\n");
    return 1;
  }
  kite_msgs::Measurement m;
  kite_msgs::KiteState out;
  double filt = 0.0;
  long n = 0;
  while (g_stop == 0 && (max == 0 || n < max)) {
    std::this_thread::sleep_for(std::chrono::microseconds(300));  // polling: a test stand-in
    kite_msgs::Measurement sample;
    // Every sample, in order: the lockstep replay sends one at a time.
    eprosima::fastdds::dds::SampleInfo info;
    while (meas->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      m = sample;
      const kite_msgs::ModelParameters* mp = (*params)->latest();
      const double k = mp != nullptr ? mp->params().K() : 0.0;
      filt = 0.9 * filt + 0.1 * m.theta();
      kite::dds::derive_header(out.header(), m.header());
      out.theta(filt + bias);
      out.phi(m.phi());
      out.r(m.r());
      out.gamma(k * static_cast<double>(n));
      out.quality(1.0F);
      out.status(1);
      (*state)->write(out);
      ++n;
    }
  }
  std::printf("echoed=%ld\n", n);
  return 0;
}
