#include "dds/socket_check.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace kite::dds {

namespace {

std::string read_file(const char* path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// /proc/net/udp prints each 32-bit word of the address in host byte order as hex.
bool decode_address(const std::string& hex, bool ipv6, std::string& out) {
  const size_t words = ipv6 ? 4 : 1;
  if (hex.size() != words * 8) return false;
  uint32_t w[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < words; ++i) {
    w[i] = static_cast<uint32_t>(std::stoul(hex.substr(i * 8, 8), nullptr, 16));
  }
  char buf[INET6_ADDRSTRLEN] = {0};
  if (!ipv6) {
    in_addr a{};
    a.s_addr = w[0];
    if (inet_ntop(AF_INET, &a, buf, sizeof buf) == nullptr) return false;
  } else {
    in6_addr a{};
    std::memcpy(&a, w, sizeof a);
    if (inet_ntop(AF_INET6, &a, buf, sizeof buf) == nullptr) return false;
  }
  out = buf;
  return true;
}

}  // namespace

std::vector<ProcUdpEntry> parse_proc_net_udp(const std::string& text, bool ipv6) {
  std::vector<ProcUdpEntry> out;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // column titles
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string sl, local, remote, st, queues, tr, retr, uid, timeout, inode;
    if (!(ls >> sl >> local >> remote >> st >> queues >> tr >> retr >> uid >> timeout >> inode)) {
      continue;
    }
    const auto colon = local.find(':');
    if (colon == std::string::npos) continue;
    ProcUdpEntry e;
    e.socket.ipv6 = ipv6;
    if (!decode_address(local.substr(0, colon), ipv6, e.socket.local_address)) continue;
    e.socket.local_port = static_cast<uint16_t>(std::stoul(local.substr(colon + 1), nullptr, 16));
    e.inode = std::stoull(inode);
    out.push_back(e);
  }
  return out;
}

Result<std::vector<UdpSocket>> udp_sockets_of_this_process() {
  std::set<uint64_t> inodes;
  DIR* d = opendir("/proc/self/fd");
  if (d == nullptr) return Error{"cannot open /proc/self/fd"};
  while (dirent* ent = readdir(d)) {
    const std::string path = std::string("/proc/self/fd/") + ent->d_name;
    char target[256] = {0};
    const ssize_t n = readlink(path.c_str(), target, sizeof target - 1);
    if (n <= 0) continue;
    unsigned long long ino = 0;
    if (std::sscanf(target, "socket:[%llu]", &ino) == 1) inodes.insert(ino);
  }
  closedir(d);
  std::vector<UdpSocket> out;
  for (bool v6 : {false, true}) {
    for (const auto& e :
         parse_proc_net_udp(read_file(v6 ? "/proc/self/net/udp6" : "/proc/self/net/udp"), v6)) {
      if (inodes.count(e.inode) != 0) out.push_back(e.socket);
    }
  }
  return out;
}

std::string check_udp_sockets(const std::vector<std::string>& allowed) {
  auto s = udp_sockets_of_this_process();
  if (!s) return s.error();
  for (const UdpSocket& u : *s) {
    if (u.ipv6 || std::find(allowed.begin(), allowed.end(), u.local_address) == allowed.end()) {
      std::ostringstream e;
      e << "UDP socket bound to " << (u.ipv6 ? "[" : "") << u.local_address << (u.ipv6 ? "]" : "")
        << ":" << u.local_port << " is outside the allowed addresses";
      return e.str();
    }
  }
  return {};
}

}  // namespace kite::dds
