// Settings of the DDS layer: the network confinement, discovery and deadline timing.
// Plain struct with defaults (the project profile, see docs/dds.md) and validate().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace kite::dds {

// Optional discovery-server client mode (fast-discovery-server / `fastdds discovery`).
struct DiscoveryServerSettings {
  bool enabled = false;               // false: simple discovery over unicast initial peers
  std::string address = "127.0.0.1";  // IPv4 address of the server; must be an allowed address
  uint16_t port = 11811;              // [-] UDP port of the server, 1024..65535
  uint32_t server_id = 0;             // [-] server id of `fastdds discovery -i <id>`, 0..255
  bool super_client = false;          // true: SUPER_CLIENT (sees every topic, e.g. the recorder)
};

// DDS Security (docs/security.md): PKI-DH authentication, Access-Permissions access control
// with the signed governance and per-identity permissions, AES-GCM-GMAC cryptography. The
// keystore is a directory written by deploy/security/kite-keystore: public/ (the two CA
// certificates, governance.p7s) and identities/<identity>/ (cert.pem, key.pem,
// permissions.p7s). Off here (a plain struct default); deploy/kite-run and the systemd units
// turn it on; running without it is an explicit choice (kite-run --insecure).
struct SecuritySettings {
  bool enabled = false;  // authenticate, check permissions, sign/encrypt per governance
  std::string keystore;  // keystore directory (kite-keystore init DIR, or DIR/hosts/HOST)
  // The identity of the participant (identities/<identity>/ of the keystore). Empty: the
  // participant's name, which is the service name (tracking_loop, monitor, ...).
  std::string identity;
};

struct DdsSettings {
  uint32_t domain_id = 0;  // [-] DDS domain, 0..232 (RTPS port formula must stay < 65536)
  // IPv4 addresses DDS may bind to and talk to: the UDP whitelist, the metatraffic
  // unicast locators and the initial peers. 127.0.0.1 on a single host; add the
  // addresses of the network namespaces / hosts of a multi-host deployment.
  std::vector<std::string> allowed_addresses{"127.0.0.1"};
  // Unicast discovery peers (simple discovery): a subset of allowed_addresses; empty means
  // all of them. E.g. a host that should only announce itself to the hosts it talks to.
  std::vector<std::string> initial_peers;
  // Shared memory between processes: the SHM transport, and data-sharing delivery (Fast DDS
  // AUTO: between endpoints of one host when the type is bounded and unkeyed, as all 100 Hz
  // types are) for the periodic topics. Both off by default: in Fast DDS 2.9 either one lets
  // a SIGKILLed or crashed process leave an interprocess mutex locked, and the processes it
  // talked to then stall or abort ("Interprocess mutex timeout when locking"; measured with
  // tests/dds/kill_survival_test.sh, docs/dds.md). UDP on loopback shares nothing.
  bool shared_memory = false;  // add the SHM transport (same host only)
  bool data_sharing = false;   // data-sharing for the periodic topics
  uint32_t max_initial_peers_range =
      32;  // [-] participants per host reachable by unicast discovery, 1..120
  double lease_duration_s =
      3.0;  // [s] participant lease: a dead peer is dropped after this, 0.5..60
  double announcement_period_s = 1.0;  // [s] participant announcement period, < lease_duration_s
  // Periodic (100 Hz) topics: nominal period and the DEADLINE requested by readers and
  // offered by writers, rounded to whole milliseconds. Fast DDS 2.9 re-arms its deadline
  // timer with the remaining time truncated to whole ms, so a requested D ms fires after
  // (D-1, D] ms: 16 ms requested is 15 ms effective, midway between one period (normal
  // jitter up to 5 ms must not fire) and two periods (one missing sample must fire).
  // Allowed: period < D - 1 ms and D < 2 period.
  double period_s = 0.01;     // [s] 0.001..1
  double deadline_s = 0.016;  // [s] see above
  // Periodic topics sent RELIABLE (keep-last 1, writer heartbeat every period) instead of
  // best effort, by name (only periodic topics of dds/topics.hpp). Every participant must
  // agree (a reliable reader does not match a best-effort writer). Checked against the
  // registry by check_reliable_topics (dds/topics.hpp) when a participant is created.
  // Measured: docs/dds.md.
  std::vector<std::string> reliable_topics;
  DiscoveryServerSettings discovery_server;
  SecuritySettings security;
  // [-] ownership strength of this participant's writers of the EXCLUSIVE topics
  // (TopicSpec::exclusive). Not a dds.* key: SystemConfig::dds_settings() copies it from
  // service.ownership_strength (InstanceSettings), --strength overrides it.
  uint32_t ownership_strength = 0;

  // Empty when fine; otherwise names the field, its value and the allowed range.
  std::string validate() const;
  // The initial peers actually used: initial_peers, or allowed_addresses when empty.
  const std::vector<std::string>& peers() const {
    return initial_peers.empty() ? allowed_addresses : initial_peers;
  }
  // deadline_s rounded to whole milliseconds (what the QoS carries).
  uint32_t deadline_ms() const;
};

// Which instance of a service a process is, when several run on the same topics (issue 14,
// docs/services.md "Standby and swap"). Config section `service`; --instance / --strength
// override it (svc_common/runtime.hpp).
struct InstanceSettings {
  // [-] instance name: "" = the sole instance; otherwise 1..32 characters of [A-Za-z0-9_-]
  // (kite-run names its instances "a" and "b"). Reported on system/health.
  std::string instance;
  // [-] DDS ownership strength of the instance's output writers, 0..kMaxOwnershipStrength:
  // readers of an EXCLUSIVE topic take the strongest live writer (equal strengths: the
  // writer with the higher GUID, an arbitrary but stable choice).
  int ownership_strength = 0;
  static constexpr int kMaxOwnershipStrength = 1000000;
  // Empty when fine; otherwise names the key (service.instance) and what is allowed.
  std::string validate() const;
};

// Empty if `name` is a valid instance name (see InstanceSettings::instance), else why not.
std::string check_instance_name(const std::string& name);

// True if `a` is a dotted-quad IPv4 unicast address usable for binding (not 0.0.0.0,
// not multicast, not broadcast).
bool is_bindable_ipv4(const std::string& a);

}  // namespace kite::dds
