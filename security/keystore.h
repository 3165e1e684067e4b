#pragma once
// Where a rig keystore keeps what (made by scripts/ehs-pki, docs/security.md):
//
//   KEYSTORE/ca/ca.pem              identity CA = permissions CA (public)
//   KEYSTORE/ca/ca.key              its private key (0600; never leaves the CA host)
//   KEYSTORE/governance/P.p7s       governance for protection P (none, sign, encrypt), signed
//   KEYSTORE/permissions.p7s        permissions of every identity issued, signed
//   KEYSTORE/identities/N/cert.pem  identity N's certificate (OU = its role)
//   KEYSTORE/identities/N/key.pem   identity N's private key (0600)
//
// A host needs ca/ca.pem, governance/, permissions.p7s and its own identities.

#include <string>

#include "idl/ehs_rig.pb.h"

namespace ehs::security {

struct IdentityFiles {
  std::string ca;           // identity CA and permissions CA
  std::string certificate;
  std::string private_key;
  std::string governance;   // signed, for the rig's protection level
  std::string permissions;  // signed
};

// "none", "sign", "encrypt".
const char* protection_name(config::RigSecurity::Protection p);

IdentityFiles identity_files(const std::string& keystore, const std::string& identity,
                             config::RigSecurity::Protection protection);

// The identity a process uses by default (idl/ehs_rig.proto, RigSecurity.identity):
// ehs-plant -> plant, ..., ehs-rig -> launcher, ehsctl -> operator.
std::string default_identity(const std::string& participant_name);

// rig.security().identity() when set, else default_identity(participant_name).
std::string identity_of(const config::RigConfig& rig, const std::string& participant_name);

}  // namespace ehs::security
