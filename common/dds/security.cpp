#include "dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <regex>

namespace kite::dds {

namespace {

template <class T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "unknown OpenSSL error";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

// Empty when `path` can be opened for reading.
std::string readable(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return path + ": cannot read (" + std::strerror(errno) + ")";
  std::fclose(f);
  return {};
}

std::string asn1_time_text(const ASN1_TIME* t) {
  BioPtr b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string load_cert(const std::string& path, X509Ptr* out) {
  if (std::string e = readable(path); !e.empty()) return e;
  BioPtr b(BIO_new_file(path.c_str(), "r"));
  out->reset(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!*out) return path + ": not a PEM certificate (" + openssl_error() + ")";
  return {};
}

std::string check_dates(const std::string& path, X509* c) {
  if (X509_cmp_current_time(X509_get0_notBefore(c)) >= 0) {
    return path + ": certificate not yet valid (notBefore " +
           asn1_time_text(X509_get0_notBefore(c)) + ")";
  }
  if (X509_cmp_current_time(X509_get0_notAfter(c)) <= 0) {
    return path + ": certificate expired (notAfter " + asn1_time_text(X509_get0_notAfter(c)) + ")";
  }
  return {};
}

// The subject in RFC 2253 form, as kite-keystore writes it in permissions and Fast DDS
// compares it: "O=kite,CN=name" for /CN=name/O=kite.
std::string subject_text(X509* c) {
  BioPtr b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), X509_get_subject_name(c), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// Verifies an S/MIME document against the permissions CA; on success *content holds the
// signed text.
std::string verify_smime(const std::string& path, X509* ca, std::string* content) {
  if (std::string e = readable(path); !e.empty()) return e;
  BioPtr in(BIO_new_file(path.c_str(), "r"));
  BIO* detached = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &detached));
  BioPtr detached_owner(detached);
  if (!p7) return path + ": not an S/MIME signed document (" + openssl_error() + ")";
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  X509_STORE_set_purpose(store.get(), X509_PURPOSE_ANY);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), detached, out.get(), PKCS7_TEXT) != 1) {
    return path + ": S/MIME signature does not verify against the permissions CA (" +
           openssl_error() + ")";
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  content->assign(data, static_cast<std::size_t>(n));
  return {};
}

// "YYYY-MM-DDTHH:MM:SS" (UTC) -> time_t; false when malformed.
bool parse_xml_time(const std::string& s, std::time_t* t) {
  std::tm tm{};
  if (std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
                  &tm.tm_min, &tm.tm_sec) != 6) {
    return false;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  *t = timegm(&tm);
  return true;
}

std::string tag(const std::string& xml, const char* name) {
  const std::regex re(std::string("<") + name + ">\\s*([^<]*?)\\s*</" + name + ">");
  std::smatch m;
  return std::regex_search(xml, m, re) ? m[1].str() : std::string();
}

}  // namespace

std::string security_identity(const SecuritySettings& s, const std::string& participant_name) {
  return s.identity.empty() ? participant_name : s.identity;
}

SecurityFiles security_files(const SecuritySettings& s, const std::string& identity) {
  const std::string pub = s.keystore + "/public/";
  const std::string id = s.keystore + "/identities/" + identity + "/";
  return {pub + "identity_ca.cert.pem",
          pub + "permissions_ca.cert.pem",
          pub + "governance.p7s",
          id + "cert.pem",
          id + "key.pem",
          id + "permissions.p7s"};
}

std::string check_security_files(const SecurityFiles& f, const std::string& identity) {
  ERR_clear_error();
  X509Ptr id_ca;
  X509Ptr perm_ca;
  X509Ptr cert;
  if (std::string e = load_cert(f.identity_ca, &id_ca); !e.empty()) return e;
  if (std::string e = check_dates(f.identity_ca, id_ca.get()); !e.empty()) return e;
  if (std::string e = load_cert(f.permissions_ca, &perm_ca); !e.empty()) return e;
  if (std::string e = check_dates(f.permissions_ca, perm_ca.get()); !e.empty()) return e;
  if (std::string e = load_cert(f.certificate, &cert); !e.empty()) {
    return e + " (identity '" + identity + "')";
  }
  if (std::string e = check_dates(f.certificate, cert.get()); !e.empty()) return e;
  {
    StorePtr store(X509_STORE_new());
    X509_STORE_add_cert(store.get(), id_ca.get());
    StoreCtxPtr ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    if (X509_verify_cert(ctx.get()) != 1) {
      return f.certificate + ": not issued by the identity CA " + f.identity_ca + " (" +
             X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")";
    }
  }
  if (std::string e = readable(f.private_key); !e.empty()) return e;
  {
    BioPtr b(BIO_new_file(f.private_key.c_str(), "r"));
    KeyPtr key(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
    if (!key) return f.private_key + ": not a PEM private key (" + openssl_error() + ")";
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      return f.private_key + ": does not belong to the certificate " + f.certificate;
    }
  }
  std::string governance;
  if (std::string e = verify_smime(f.governance, perm_ca.get(), &governance); !e.empty()) return e;
  if (governance.find("<domain_access_rules>") == std::string::npos) {
    return f.governance + ": no <domain_access_rules> (not a governance document)";
  }
  std::string perms;
  if (std::string e = verify_smime(f.permissions, perm_ca.get(), &perms); !e.empty()) return e;
  const std::string subject = tag(perms, "subject_name");
  if (subject.empty()) return f.permissions + ": no <subject_name>";
  if (subject != subject_text(cert.get())) {
    return f.permissions + ": grant for '" + subject + "', but the certificate " + f.certificate +
           " is '" + subject_text(cert.get()) + "' (mismatched identity)";
  }
  std::time_t not_before = 0;
  std::time_t not_after = 0;
  if (!parse_xml_time(tag(perms, "not_before"), &not_before) ||
      !parse_xml_time(tag(perms, "not_after"), &not_after)) {
    return f.permissions + ": no valid <validity> (not_before / not_after, YYYY-MM-DDTHH:MM:SS)";
  }
  const std::time_t now = std::time(nullptr);
  if (now < not_before) {
    return f.permissions + ": permissions not yet valid (not_before " + tag(perms, "not_before") +
           ")";
  }
  if (now > not_after) {
    return f.permissions + ": permissions expired (not_after " + tag(perms, "not_after") + ")";
  }
  return {};
}

}  // namespace kite::dds
