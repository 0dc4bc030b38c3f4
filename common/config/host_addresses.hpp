// Which IPv4 addresses are on this host (this network namespace), for the rule that
// dds.allowed_addresses must let the participant bind something here (docs/deployment.md,
// "Addresses and whitelisting rules"). Fast DDS binds only the whitelisted addresses that
// are assigned to a local interface and takes the others as peers: a list with no local
// address gives a participant that starts and hears nothing, and an address that is
// neither local nor on a network attached to this host can only be a mistake (8.8.8.8).
#pragma once

#include "config/config_reader.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace kite::config {

// One IPv4 address of an interface, host byte order.
struct InterfaceAddress {
  std::uint32_t address = 0;
  std::uint32_t netmask = 0;
  std::string interface;  // "lo", "vethA"
};

// The IPv4 addresses of this network namespace (getifaddrs); empty if it fails.
std::vector<InterfaceAddress> local_interface_addresses();

// Checks the list under `key` (e.g. "dds.allowed_addresses", elements already well-formed
// unicast IPv4): each must be in 127.0.0.0/8, assigned to an interface in `local`, or on the
// network of a local non-loopback interface (the other hosts of the union whitelist, which
// share the station network); and at least one must be local (loopback or assigned).
// Errors name the element ("dds.allowed_addresses[1]"), the address and the local ones.
void check_host_addresses(ConfigReader& r, const std::string& key,
                          const std::vector<std::string>& addresses,
                          const std::vector<InterfaceAddress>& local);

}  // namespace kite::config
