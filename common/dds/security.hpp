// DDS Security files of one participant identity: where they are in a kite-keystore
// directory and their validation before any DDS entity exists (docs/security.md).
//
// check_security_files() verifies with the OpenSSL library (libcrypto, Debian's libssl):
//  - every file exists and is readable;
//  - the identity CA and permissions CA certificates are PEM and within their dates;
//  - the identity certificate chains to the identity CA and is within its dates
//    (expired / not yet valid / signed by another CA are named as such);
//  - the private key is readable and belongs to the certificate;
//  - governance.p7s and permissions.p7s are S/MIME documents signed by the permissions CA;
//  - the permissions document has a grant whose subject_name is the certificate's subject
//    and whose validity covers now.
// Fast DDS would find most of these only when a remote participant tries to match (or fail
// with a generic message); this names the file and the reason, so a service exits 2 before
// it exists on the network.
#pragma once

#include "dds/settings.hpp"

#include <string>

namespace kite::dds {

struct SecurityFiles {
  std::string identity_ca;     // public/identity_ca.cert.pem
  std::string permissions_ca;  // public/permissions_ca.cert.pem
  std::string governance;      // public/governance.p7s
  std::string certificate;     // identities/<identity>/cert.pem
  std::string private_key;     // identities/<identity>/key.pem
  std::string permissions;     // identities/<identity>/permissions.p7s
};

// The identity actually used: s.identity, or the participant name when empty.
std::string security_identity(const SecuritySettings& s, const std::string& participant_name);

SecurityFiles security_files(const SecuritySettings& s, const std::string& identity);

// Empty when every file is valid now; otherwise "FILE: reason" (the first problem found).
std::string check_security_files(const SecurityFiles& f, const std::string& identity);

}  // namespace kite::dds
