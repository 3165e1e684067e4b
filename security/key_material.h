#pragma once
// Checks of a process's DDS-Security material before it joins the domain
// (Fast DDS says only "Cannot create participant due to initialization
// error"): each failure is a MaterialError naming the file and the reason,
// e.g. "keystore/identities/plant/cert.pem: certificate expired on
// 2026-01-01T00:00:00Z". OpenSSL's C API; the time is an argument.

#include <ctime>
#include <string>

#include "config/config_error.h"
#include "security/keystore.h"

namespace ehs::security {

class MaterialError : public config::ConfigError {
 public:
  MaterialError(const std::string& file, const std::string& reason)
      : config::ConfigError(file, 0, "", reason) {}
};

struct CertificateInfo {
  std::string subject;      // RFC 2253 ("CN=plant,OU=plant,O=EHS Rig"), as permissions need it
  std::string common_name;  // CN: the identity's name
  std::string role;         // OU: the identity's role
  std::time_t not_before = 0;
  std::time_t not_after = 0;
};

// Reads a PEM certificate. Throws MaterialError (missing, unreadable, not a certificate).
CertificateInfo read_certificate(const std::string& path);

// "2026-12-17T13:00:00" (UTC), the format of permissions' validity.
std::string iso_time(std::time_t t);

// The certificate is readable, signed by the CA, valid at `now`; the key is
// readable and is the certificate's. Throws MaterialError naming the file.
void check_identity(const std::string& ca, const std::string& certificate,
                    const std::string& private_key, std::time_t now);

// An S/MIME document (openssl smime -sign -text) whose signature verifies
// against the CA. Throws MaterialError naming the file.
void check_signed_document(const std::string& document, const std::string& ca);

// All of the above for one process's files; returns its certificate.
CertificateInfo check_material(const IdentityFiles& f, std::time_t now);

}  // namespace ehs::security
