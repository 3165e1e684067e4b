#include "security/keystore.h"

namespace ehs::security {

const char* protection_name(config::RigSecurity::Protection p) {
  switch (p) {
    case config::RigSecurity::NONE: return "none";
    case config::RigSecurity::SIGN: return "sign";
    case config::RigSecurity::ENCRYPT: return "encrypt";
  }
  return "encrypt";
}

IdentityFiles identity_files(const std::string& keystore, const std::string& identity,
                             config::RigSecurity::Protection protection) {
  IdentityFiles f;
  f.ca = keystore + "/ca/ca.pem";
  f.certificate = keystore + "/identities/" + identity + "/cert.pem";
  f.private_key = keystore + "/identities/" + identity + "/key.pem";
  f.governance = keystore + "/governance/" + protection_name(protection) + ".p7s";
  f.permissions = keystore + "/permissions.p7s";
  return f;
}

std::string default_identity(const std::string& participant_name) {
  if (participant_name == "ehs-rig") return "launcher";
  if (participant_name == "ehsctl") return "operator";
  const std::string prefix = "ehs-";
  if (participant_name.rfind(prefix, 0) == 0) return participant_name.substr(prefix.size());
  return participant_name;
}

std::string identity_of(const config::RigConfig& rig, const std::string& participant_name) {
  return rig.security().identity().empty() ? default_identity(participant_name)
                                           : rig.security().identity();
}

}  // namespace ehs::security
