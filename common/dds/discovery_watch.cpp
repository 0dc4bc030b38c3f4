#include "dds/discovery_watch.hpp"

#include "dds/topics.hpp"

#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/log/Log.hpp>

#include <atomic>
#include <cstring>
#include <sstream>

namespace kite::dds {

namespace rtps = eprosima::fastrtps::rtps;
namespace fdds = eprosima::fastdds::dds;

namespace {

std::atomic<DiscoveryWatch*> g_watch{nullptr};

class SecurityLogConsumer : public fdds::LogConsumer {
 public:
  void Consume(const fdds::Log::Entry& e) override {
    if (e.kind != fdds::Log::Kind::Error || e.context.category == nullptr) return;
    if (std::strcmp(e.context.category, "SECURITY") != 0) return;
    if (DiscoveryWatch* w = g_watch.load()) w->add("security-error", e.message);
  }
};

bool word_in(const char* list, const std::string& w) {
  std::istringstream in(list);
  for (std::string x; in >> x;) {
    if (x == w) return true;
  }
  return false;
}

std::string prefix_text(const rtps::GuidPrefix_t& p) {
  std::ostringstream s;
  s << p;
  return s.str();
}

// CN of a certificate subject: the identity token's dds.cert.sn is OpenSSL's one-line
// form "/CN=name/O=kite" (measured, Fast DDS 2.9.1); RFC 2253 "O=kite,CN=name" works too.
std::string common_name(const std::string& subject) {
  const auto at = subject.find("CN=");
  if (at == std::string::npos) return {};
  const auto end = subject.find_first_of(",/", at);
  return subject.substr(at + 3, end == std::string::npos ? std::string::npos : end - at - 3);
}

}  // namespace

std::string check_writer(const std::string& topic, const std::string& type_name,
                         const std::string& identity) {
  const TopicSpec* spec = find_topic(topic.c_str());
  if (spec == nullptr) return "topic '" + topic + "' is not in the topic table";
  if (type_name != spec->type_name) {
    return "type '" + type_name + "' on topic '" + topic + "' (the table says " + spec->type_name +
           ")";
  }
  // An instance identity "estimator.b" (a hot standby, a swap's replacement) has the grant
  // of its service (deploy/security/kite-keystore, docs/services.md "Standby and swap").
  const std::string base = identity.substr(0, identity.find('.'));
  if (word_in(spec->writers, base) || word_in(kAnyTopicWriters, base)) return {};
  return "identity '" + identity + "' writes '" + topic + "' (allowed: " + spec->writers + ")";
}

DiscoveryWatch::DiscoveryWatch() {
  static std::once_flag once;
  std::call_once(once, [] {
    fdds::Log::RegisterConsumer(std::unique_ptr<fdds::LogConsumer>(new SecurityLogConsumer()));
  });
  g_watch.store(this);
}

DiscoveryWatch::~DiscoveryWatch() {
  DiscoveryWatch* self = this;
  g_watch.compare_exchange_strong(self, nullptr);
}

void DiscoveryWatch::add(const std::string& kind, const std::string& text) {
  if (kind == "security-error") ++security_errors_;
  std::lock_guard<std::mutex> lock(mutex_);
  if (events_.size() < 10000) events_.push_back({kind, text});
}

void DiscoveryWatch::on_participant_discovery(fdds::DomainParticipant*,
                                              rtps::ParticipantDiscoveryInfo&& info) {
  if (info.status != rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
  std::string identity;
  for (const auto& p : info.info.identity_token_.properties()) {
    if (p.name() == "dds.cert.sn") identity = common_name(p.value());
  }
  if (identity.empty()) identity = info.info.m_participantName.to_string();
  std::lock_guard<std::mutex> lock(mutex_);
  identities_[prefix_text(info.info.m_guid.guidPrefix)] = identity;
}

void DiscoveryWatch::onParticipantAuthentication(fdds::DomainParticipant*,
                                                 rtps::ParticipantAuthenticationInfo&& info) {
  if (info.status != rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) return;
  std::ostringstream s;
  s << "participant " << info.guid << " failed authentication";
  ++authentication_failures_;
  add("authentication", s.str());
}

void DiscoveryWatch::on_publisher_discovery(fdds::DomainParticipant* self,
                                            rtps::WriterDiscoveryInfo&& info) {
  if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
  // Fast DDS 2.9 also reports the participant's own writers here (measured: every service
  // counted exactly its own writers as "?" identity); they are not discovered, skip them.
  if (self != nullptr && info.info.guid().guidPrefix == self->guid().guidPrefix) return;
  const std::string topic = info.info.topicName().to_string();
  const std::string type = info.info.typeName().to_string();
  std::string identity;
  {
    ++writers_seen_;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = identities_.find(prefix_text(info.info.guid().guidPrefix));
    identity = it != identities_.end() ? it->second : "?";
  }
  const std::string why = check_writer(topic, type, identity);
  if (why.empty()) return;
  std::ostringstream s;
  s << why << ", writer " << info.info.guid();
  const bool unknown = find_topic(topic.c_str()) == nullptr;
  ++(unknown ? unknown_topics_ : unexpected_writers_);
  add(unknown ? "unknown-topic" : "unexpected-writer", s.str());
}

std::vector<SecurityEvent> DiscoveryWatch::take_events() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<SecurityEvent> out;
  out.swap(events_);
  return out;
}

SecurityCounts DiscoveryWatch::counts() const noexcept {
  SecurityCounts c;
  c.writers_seen = writers_seen_.load(std::memory_order_relaxed);
  c.unexpected_writers = unexpected_writers_.load(std::memory_order_relaxed);
  c.unknown_topics = unknown_topics_.load(std::memory_order_relaxed);
  c.authentication_failures = authentication_failures_.load(std::memory_order_relaxed);
  c.security_errors = security_errors_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace kite::dds
