#include "viewer/viewer_settings.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

namespace kite::viewer {

bool is_unicast_ipv4(const std::string& a) {
  in_addr addr{};
  if (inet_pton(AF_INET, a.c_str(), &addr) != 1) return false;
  const uint32_t h = ntohl(addr.s_addr);
  if (h == 0 || h == 0xffffffffu) return false;  // any, broadcast
  if ((h >> 28) == 0xe) return false;            // multicast 224/4
  return true;
}

bool is_local_address(const std::string& a) {
  in_addr want{};
  if (inet_pton(AF_INET, a.c_str(), &want) != 1) return false;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return false;
  bool found = false;
  for (ifaddrs* i = list; i != nullptr && !found; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    const auto* sin = reinterpret_cast<const sockaddr_in*>(i->ifa_addr);
    found = sin->sin_addr.s_addr == want.s_addr;
  }
  freeifaddrs(list);
  return found;
}

std::string ViewerSettings::validate() const {
  using L = ViewerLimits;
  auto range = [](const char* key, const std::string& v, const std::string& lo,
                  const std::string& hi) {
    return std::string("viewer.") + key + " = " + v + ": out of range, allowed [" + lo + ", " + hi +
           "]";
  };
  if (!is_unicast_ipv4(address)) {
    return "viewer.address = " + address + ": not a unicast IPv4 address";
  }
  if (port < L::kPortMin) {
    return range("port", std::to_string(port), std::to_string(L::kPortMin),
                 std::to_string(L::kPortMax));
  }
  if (max_clients < L::kClientsMin || max_clients > L::kClientsMax) {
    return range("max_clients", std::to_string(max_clients), std::to_string(L::kClientsMin),
                 std::to_string(L::kClientsMax));
  }
  if (queue_messages < L::kQueueMessagesMin || queue_messages > L::kQueueMessagesMax) {
    return range("queue_messages", std::to_string(queue_messages),
                 std::to_string(L::kQueueMessagesMin), std::to_string(L::kQueueMessagesMax));
  }
  if (queue_bytes < L::kQueueBytesMin || queue_bytes > L::kQueueBytesMax) {
    return range("queue_bytes", std::to_string(queue_bytes), std::to_string(L::kQueueBytesMin),
                 std::to_string(L::kQueueBytesMax));
  }
  if (!(stall_timeout_s >= L::kStallMin && stall_timeout_s <= L::kStallMax)) {
    return range("stall_timeout_s", std::to_string(stall_timeout_s), "0.5", "600");
  }
  if (max_request_bytes < L::kRequestMin || max_request_bytes > L::kRequestMax) {
    return range("max_request_bytes", std::to_string(max_request_bytes),
                 std::to_string(L::kRequestMin), std::to_string(L::kRequestMax));
  }
  if (!(json_rate_hz >= L::kJsonRateMin && json_rate_hz <= L::kJsonRateMax)) {
    return range("json_rate_hz", std::to_string(json_rate_hz), "1", "1000");
  }
  return {};
}

}  // namespace kite::viewer
