// Network options of the DDS test programs (dds_test_writer, dds_test_reader), used by the
// two-process test (tests/dds) and the multi-host tests (tests/multihost):
//   --allowed A,B,...                   DdsSettings::allowed_addresses
//   --discovery-server [ADDR:]PORT      DdsSettings::discovery_server (client of server id 0;
//                                       ADDR defaults to the settings' address, 127.0.0.1)
//   --keystore DIR [--identity NAME]    DdsSettings::security: DDS Security on, the keystore of
//                                       deploy/security/kite-keystore (NAME: an identity made
//                                       with --test-identity NAME; default the program's name)
// KITE_DDS_KEYSTORE / KITE_DDS_IDENTITY: the same from the environment (the option wins).
#pragma once

#include "dds/settings.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace kite::testprog {

// Value of option `name`, nullptr when absent.
inline const char* arg_str(int argc, char** argv, const char* name) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], name) == 0) return argv[i + 1];
  }
  return nullptr;
}

// Comma-separated list option (e.g. --allowed 10.231.0.1,10.231.0.2); empty when absent.
inline std::vector<std::string> arg_list(int argc, char** argv, const char* name) {
  std::vector<std::string> out;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], name) != 0) continue;
    std::string s = argv[i + 1];
    std::size_t b = 0;
    while (b <= s.size()) {
      const std::size_t e = std::min(s.find(',', b), s.size());
      if (e > b) out.push_back(s.substr(b, e - b));
      b = e + 1;
    }
  }
  return out;
}

// DDS Security from a keystore: `ks` (--keystore) or else KITE_DDS_KEYSTORE; identity
// `id` (--identity) or else KITE_DDS_IDENTITY (empty: the participant's name). Nothing
// when neither names a keystore. The one rule of every DDS test program, the in-process
// gtests included (apply_keystore(s) reads the environment only).
inline void apply_keystore(kite::dds::DdsSettings& s, const char* ks = nullptr,
                           const char* id = nullptr) {
  if (ks == nullptr) ks = std::getenv("KITE_DDS_KEYSTORE");
  if (ks == nullptr || *ks == '\0') return;
  s.security.enabled = true;
  s.security.keystore = ks;
  if (id == nullptr) id = std::getenv("KITE_DDS_IDENTITY");
  if (id != nullptr) s.security.identity = id;
}

// The same keystore for a service a test starts (kite-recorder, kite-replay, ...): its
// `--set` options (the service's identity is its own name). Empty without
// KITE_DDS_KEYSTORE.
inline std::vector<std::string> keystore_set_args() {
  const char* ks = std::getenv("KITE_DDS_KEYSTORE");
  if (ks == nullptr || *ks == '\0') return {};
  return {"--set", "dds.security.enabled=true", "--set",
          std::string("dds.security.keystore=") + ks};
}

// Applies --allowed LIST, --discovery-server ADDRESS:PORT, --keystore DIR [--identity NAME]
// and the flags --shm (add the SHM transport) and --data-sharing (both off by default,
// DdsSettings) to the settings.
inline void apply_network_args(int argc, char** argv, kite::dds::DdsSettings& s) {
  if (auto a = arg_list(argc, argv, "--allowed"); !a.empty()) s.allowed_addresses = a;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--shm") == 0) s.shared_memory = true;
    if (std::strcmp(argv[i], "--data-sharing") == 0) s.data_sharing = true;
  }
  apply_keystore(s, arg_str(argc, argv, "--keystore"), arg_str(argc, argv, "--identity"));
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--discovery-server") != 0) continue;
    const std::string v = argv[i + 1];
    const std::size_t c = v.find(':');
    s.discovery_server.enabled = true;
    if (c != std::string::npos) s.discovery_server.address = v.substr(0, c);
    const char* port = v.c_str() + (c == std::string::npos ? 0 : c + 1);
    s.discovery_server.port = static_cast<uint16_t>(std::strtol(port, nullptr, 10));
  }
}

}  // namespace kite::testprog
