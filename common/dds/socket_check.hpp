// Which UDP sockets does this process hold, bound to which local address? Reads
// /proc/self/fd (socket inodes) and /proc/self/net/udp, udp6 (the sockets of the network
// namespace). Used by tests and by services at start-up to prove DDS binds only the
// allowed addresses.
#pragma once

#include "dds/result.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace kite::dds {

struct UdpSocket {
  std::string local_address;  // dotted quad, or IPv6 text for udp6 sockets
  uint16_t local_port = 0;
  bool ipv6 = false;
};

// UDP sockets owned by this process.
Result<std::vector<UdpSocket>> udp_sockets_of_this_process();

// Pure: parses the text of /proc/net/udp or udp6 into (inode -> socket) entries.
struct ProcUdpEntry {
  uint64_t inode = 0;
  UdpSocket socket;
};
std::vector<ProcUdpEntry> parse_proc_net_udp(const std::string& text, bool ipv6);

// Empty when every UDP socket of the process is bound to an address of `allowed`;
// otherwise names the first offending socket.
std::string check_udp_sockets(const std::vector<std::string>& allowed);

}  // namespace kite::dds
