#include "config/host_addresses.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

namespace kite::config {

namespace {

bool parse_ipv4(const std::string& text, std::uint32_t* out) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) return false;
  *out = ntohl(a.s_addr);
  return true;
}

std::string format_ipv4(std::uint32_t a) {
  return std::to_string(a >> 24) + "." + std::to_string((a >> 16) & 0xff) + "." +
         std::to_string((a >> 8) & 0xff) + "." + std::to_string(a & 0xff);
}

int prefix_length(std::uint32_t mask) {
  int n = 0;
  while (n < 32 && (mask & (0x80000000u >> n)) != 0) ++n;
  return n;
}

bool is_loopback(std::uint32_t a) { return (a >> 24) == 127; }

std::string describe(const std::vector<InterfaceAddress>& local) {
  std::string s;
  for (const auto& l : local) {
    if (!s.empty()) s += ", ";
    s +=
        format_ipv4(l.address) + "/" + std::to_string(prefix_length(l.netmask)) + " " + l.interface;
  }
  return s.empty() ? "none" : s;
}

}  // namespace

std::vector<InterfaceAddress> local_interface_addresses() {
  std::vector<InterfaceAddress> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (const ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    InterfaceAddress a;
    a.address = ntohl(reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr.s_addr);
    if (i->ifa_netmask != nullptr) {
      a.netmask = ntohl(reinterpret_cast<const sockaddr_in*>(i->ifa_netmask)->sin_addr.s_addr);
    }
    a.interface = i->ifa_name != nullptr ? i->ifa_name : "";
    out.push_back(a);
  }
  freeifaddrs(list);
  return out;
}

void check_host_addresses(ConfigReader& r, const std::string& key,
                          const std::vector<std::string>& addresses,
                          const std::vector<InterfaceAddress>& local) {
  bool any_local = false;
  for (std::size_t i = 0; i < addresses.size(); ++i) {
    std::uint32_t a = 0;
    if (!parse_ipv4(addresses[i], &a)) continue;  // reported by the format check
    bool here = is_loopback(a);
    bool attached = false;
    for (const auto& l : local) {
      if (l.address == a) here = true;
      if (!is_loopback(l.address) && l.netmask != 0xffffffffu &&
          (l.address & l.netmask) == (a & l.netmask)) {
        attached = true;
      }
    }
    any_local = any_local || here;
    if (!here && !attached) {
      r.add_error(key + "[" + std::to_string(i) + "]", addresses[i],
                  "not an address of this host nor on a network attached to it (this network "
                  "namespace has " +
                      describe(local) + ")");
    }
  }
  if (!any_local && !addresses.empty()) {
    r.add_error(key, "",
                "none of these addresses is on this host (loopback 127.0.0.0/8 or an interface: " +
                    describe(local) + "): the participant would bind nothing and hear nothing");
  }
}

}  // namespace kite::config
