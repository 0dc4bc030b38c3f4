// type_probe: the test program of the type-consistency test (docs/security.md "Type
// consistency", tests/security/type_consistency_test.sh). Every participant comes from the
// project's factory (loopback profile), unsecured (type consistency is checked by the EDP
// whatever the security settings; TEST ONLY, run inside a network namespace).
//
//   type_probe read  --domain D --seconds S
//       The project's reader of steering/command (registry QoS, generated type). Prints
//       "matched_writers=N samples=M" (N: the largest matched-writer count seen).
//   type_probe write --domain D --seconds S --layout project|other|other-nopartition
//       Writes steering/command at 100 Hz and prints "matched_readers=N":
//       project            the project's generated kite_msgs::SteeringCommand (endpoints
//                          of the registry: Writer::create);
//       other              a type of the same name "kite_msgs::SteeringCommand" and another
//                          layout (uint32 seq, float delta, float gamma), built with Fast
//                          DDS's DynamicTypes, sending its TypeInformation and TypeObject,
//                          in the partition of its own layout (type_partition), as a
//                          service built from another IDL version would be;
//                          Fast DDS 2.9.1's own type check matches it (measured);
//       other-nopartition  the same layout in the default partition (a writer not built
//                          with the project's factory, e.g. another DDS implementation).
#include "dds/endpoint.hpp"
#include "dds/messages.hpp"
#include "dds/participant.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicTypeBuilderFactory.h>
#include <fastrtps/types/DynamicTypeBuilderPtr.h>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>

namespace {

using Clock = std::chrono::steady_clock;

struct Args {
  std::string mode;
  std::string layout = "project";
  uint32_t domain = 0;
  double seconds = 5.0;
};

int usage() {
  std::fprintf(stderr,
               "usage: type_probe read|write --domain D --seconds S "
               "[--layout project|other|other-nopartition]\n");
  return 2;
}

int read_steering(kite::dds::Participant& p, const Args& a) {
  namespace d = kite::dds;
  auto r = d::SteeringCommandReader::create(p, d::kSteeringCommand, d::ReaderMode::kWait);
  if (!r) {
    std::fprintf(stderr, "%s\n", r.error().c_str());
    return 1;
  }
  kite_msgs::SteeringCommand s;
  int best = 0, n = 0;
  const auto end = Clock::now() + std::chrono::duration<double>(a.seconds);
  while (Clock::now() < end) {
    while ((*r)->take_latest(s) > 0) ++n;
    if ((*r)->matched_writers() > best) best = (*r)->matched_writers();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("matched_writers=%d samples=%d\n", best, n);
  std::fflush(stdout);
  return 0;
}

int write_project(kite::dds::Participant& p, const Args& a) {
  namespace d = kite::dds;
  auto w = d::SteeringCommandWriter::create(p, d::kSteeringCommand);
  if (!w) {
    std::fprintf(stderr, "%s\n", w.error().c_str());
    return 1;
  }
  kite_msgs::SteeringCommand s;
  int best = 0;
  uint32_t seq = 0;
  const auto end = Clock::now() + std::chrono::duration<double>(a.seconds);
  auto next = Clock::now();
  while (Clock::now() < end) {
    s.header().seq(++seq);
    s.header().stamp_ns(d::now_ns());
    (*w)->write(s);
    if ((*w)->matched_readers() > best) best = (*w)->matched_readers();
    next += std::chrono::milliseconds(10);
    std::this_thread::sleep_until(next);
  }
  std::printf("matched_readers=%d\n", best);
  std::fflush(stdout);
  return 0;
}

int write_other(kite::dds::Participant& p, const Args& a, bool in_partition) {
  namespace d = kite::dds;
  namespace f = eprosima::fastdds::dds;
  namespace t = eprosima::fastrtps::types;
  t::DynamicTypeBuilderFactory* bf = t::DynamicTypeBuilderFactory::get_instance();
  t::DynamicTypeBuilder_ptr b = bf->create_struct_builder();
  b->set_name(d::kSteeringCommand.type_name);  // the project's type name, another layout
  b->add_member(0, "seq", bf->create_uint32_type());
  b->add_member(1, "delta", bf->create_float32_type());
  b->add_member(2, "gamma", bf->create_float32_type());
  t::DynamicType_ptr type = b->build();
  // As a service built from another IDL version would: its own TypeObject (registered in
  // this process's TypeObjectFactory by register_type, before any kite_msgs type) and
  // TypeInformation, and the partition of its own layout. The participant is the
  // project's (factory, loopback); the endpoints are made here, not by Participant::topic.
  f::TypeSupport ts(new t::DynamicPubSubType(type));
  if (ts.register_type(p.raw()) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "could not register the other-layout type\n");
    return 1;
  }
  f::PublisherQos pq = f::PUBLISHER_QOS_DEFAULT;
  if (in_partition) {
    const std::string part = d::type_partition(d::kSteeringCommand.type_name, false);
    std::fprintf(stderr, "other-layout partition %s\n", part.c_str());
    pq.partition().push_back(part.c_str());
  }
  f::Topic* topic = p.raw()->create_topic(d::kSteeringCommand.name, d::kSteeringCommand.type_name,
                                          d::topic_qos(d::kSteeringCommand));
  f::Publisher* pub = p.raw()->create_publisher(pq);
  f::DataWriter* w =
      (topic == nullptr || pub == nullptr)
          ? nullptr
          : pub->create_datawriter(topic, d::writer_qos(d::kSteeringCommand, p.settings()));
  if (w == nullptr) {
    std::fprintf(stderr, "could not create the other-layout writer\n");
    return 1;
  }
  t::DynamicData* data = t::DynamicDataFactory::get_instance()->create_data(type);
  int best = 0;
  uint32_t seq = 0;
  const auto end = Clock::now() + std::chrono::duration<double>(a.seconds);
  auto next = Clock::now();
  while (Clock::now() < end) {
    data->set_uint32_value(++seq, 0);
    data->set_float32_value(-1.0f, 1);
    data->set_float32_value(3.14f, 2);
    w->write(data);
    f::PublicationMatchedStatus st;
    w->get_publication_matched_status(st);
    if (st.current_count > best) best = st.current_count;
    next += std::chrono::milliseconds(10);
    std::this_thread::sleep_until(next);
  }
  pub->delete_datawriter(w);
  t::DynamicDataFactory::get_instance()->delete_data(data);
  std::printf("matched_readers=%d\n", best);
  std::fflush(stdout);
  return 0;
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
    else if (k == "--layout")
      a.layout = v;
    else
      return usage();
  }
  if (a.mode != "read" && a.mode != "write") return usage();
  if (a.layout != "project" && a.layout != "other" && a.layout != "other-nopartition")
    return usage();
  kite::dds::DdsSettings s;
  s.domain_id = a.domain;
  s.security.enabled = false;  // TEST ONLY, inside a network namespace
  auto p = kite::dds::Participant::create(s, "type_probe");
  if (!p) {
    std::fprintf(stderr, "%s\n", p.error().c_str());
    return 2;
  }
  if (a.mode == "read") return read_steering(**p, a);
  if (a.layout == "project") return write_project(**p, a);
  return write_other(**p, a, a.layout == "other");
}
