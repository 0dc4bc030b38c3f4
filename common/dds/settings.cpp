#include "dds/settings.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace kite::dds {

bool is_bindable_ipv4(const std::string& a) {
  in_addr addr{};
  if (inet_pton(AF_INET, a.c_str(), &addr) != 1) return false;
  const uint32_t h = ntohl(addr.s_addr);
  if (h == 0u) return false;                           // 0.0.0.0: any interface
  if (h == 0xFFFFFFFFu) return false;                  // broadcast
  if ((h & 0xF0000000u) == 0xE0000000u) return false;  // 224.0.0.0/4 multicast
  return true;
}

uint32_t DdsSettings::deadline_ms() const {
  return static_cast<uint32_t>(std::lround(deadline_s * 1000.0));
}

std::string DdsSettings::validate() const {
  std::ostringstream e;
  if (domain_id > 232) {
    e << "dds.domain_id = " << domain_id << ": allowed range 0..232";
    return e.str();
  }
  if (allowed_addresses.empty()) return "dds.allowed_addresses is empty: give at least 127.0.0.1";
  for (const auto& a : allowed_addresses) {
    if (!is_bindable_ipv4(a)) {
      e << "dds.allowed_addresses: '" << a
        << "' is not a unicast IPv4 address (0.0.0.0, multicast and broadcast are refused)";
      return e.str();
    }
  }
  for (const auto& a : initial_peers) {
    if (std::find(allowed_addresses.begin(), allowed_addresses.end(), a) ==
        allowed_addresses.end()) {
      e << "dds.initial_peers: '" << a << "' is not one of dds.allowed_addresses";
      return e.str();
    }
  }
  if (max_initial_peers_range < 1 || max_initial_peers_range > 120) {
    e << "dds.max_initial_peers_range = " << max_initial_peers_range << ": allowed range 1..120";
    return e.str();
  }
  if (!(lease_duration_s >= 0.5 && lease_duration_s <= 60.0)) {
    e << "dds.lease_duration_s = " << lease_duration_s << ": allowed range 0.5..60 s";
    return e.str();
  }
  if (!(announcement_period_s >= 0.05 && announcement_period_s < lease_duration_s)) {
    e << "dds.announcement_period_s = " << announcement_period_s
      << ": allowed range 0.05 s .. lease_duration_s (" << lease_duration_s << " s), exclusive";
    return e.str();
  }
  if (!(period_s >= 0.001 && period_s <= 1.0)) {
    e << "dds.period_s = " << period_s << ": allowed range 0.001..1 s";
    return e.str();
  }
  const double d = deadline_ms() * 1e-3;
  if (!(d - 1e-3 > period_s + 1e-12 && d < 2.0 * period_s - 1e-12)) {
    e << "dds.deadline_s = " << deadline_s << " (applied as " << deadline_ms() << " ms, effective "
      << (deadline_ms() > 0 ? deadline_ms() - 1 : 0) << ".." << deadline_ms()
      << " ms): must satisfy period_s < deadline_s - 1 ms and deadline_s < 2 period_s, i.e. ("
      << (period_s + 1e-3) << ", " << 2.0 * period_s << ") s for the period " << period_s
      << " s (timing.ts_s)";
    return e.str();
  }
  if (security.enabled && security.keystore.empty()) {
    return "dds.security.keystore is empty while dds.security.enabled is true: give the keystore "
           "directory (deploy/security/kite-keystore init DIR)";
  }
  if (discovery_server.enabled) {
    const auto& ds = discovery_server;
    if (std::find(allowed_addresses.begin(), allowed_addresses.end(), ds.address) ==
        allowed_addresses.end()) {
      e << "dds.discovery_server.address = '" << ds.address
        << "': must be one of dds.allowed_addresses";
      return e.str();
    }
    if (ds.port < 1024) {
      e << "dds.discovery_server.port = " << ds.port << ": allowed range 1024..65535";
      return e.str();
    }
    if (ds.server_id > 255) {
      e << "dds.discovery_server.server_id = " << ds.server_id << ": allowed range 0..255";
      return e.str();
    }
  }
  return {};
}

std::string check_instance_name(const std::string& name) {
  if (name.size() > 32) return "longer than 32 characters";
  for (const char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
    if (!ok) return "only letters, digits, '_' and '-' are allowed";
  }
  return {};
}

std::string InstanceSettings::validate() const {
  if (auto e = check_instance_name(instance); !e.empty()) {
    return "service.instance = '" + instance + "': " + e;
  }
  if (ownership_strength < 0 || ownership_strength > kMaxOwnershipStrength) {
    return "service.ownership_strength = " + std::to_string(ownership_strength) +
           ": allowed range 0.." + std::to_string(kMaxOwnershipStrength);
  }
  return {};
}

}  // namespace kite::dds
