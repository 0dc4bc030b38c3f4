#include "svc_common/loopback_udp.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace kite::svc {
namespace {

sockaddr_in loopback(int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

}  // namespace

std::string LoopbackUdpSender::open(int port) {
  close();
  fd_ = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) return std::string("socket(): ") + std::strerror(errno);
  const sockaddr_in local = loopback(0);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0) {
    return std::string("bind(127.0.0.1) of the hardware-link socket failed: ") +
           std::strerror(errno);
  }
  dest_ = loopback(port);
  return {};
}

void LoopbackUdpSender::send(const uint8_t* data, size_t n) const {
  if (fd_ < 0) return;
  sendto(fd_, data, n, 0, reinterpret_cast<const sockaddr*>(&dest_), sizeof(dest_));
}

void LoopbackUdpSender::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::string LoopbackUdpReceiver::open(int port) {
  close();
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  if (fd_ < 0) return std::string("socket(): ") + std::strerror(errno);
  const sockaddr_in a = loopback(port);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
    return "cannot bind 127.0.0.1:" + std::to_string(port) + ": " + std::strerror(errno);
  }
  return {};
}

bool LoopbackUdpReceiver::wait(int timeout_ms) const {
  pollfd pfd{fd_, POLLIN, 0};
  return poll(&pfd, 1, timeout_ms) > 0;
}

long LoopbackUdpReceiver::receive(uint8_t* buf, size_t size) const {
  if (fd_ < 0) return -1;
  return static_cast<long>(recv(fd_, buf, size, 0));
}

void LoopbackUdpReceiver::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace kite::svc
