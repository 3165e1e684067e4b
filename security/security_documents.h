#pragma once
// The DDS-Security governance and permissions documents (OMG DDS-Security
// 1.1, as Fast DDS 2.9's builtin.Access-Permissions reads them), generated
// from the role table; ehs-pki signs them. Pure text, no files.
//
// Governance, at every protection level: unauthenticated participants
// refused, join access control on, discovery and liveliness encrypted, read
// and write access control on every topic; one rule per topic of the table
// (a topic without a rule cannot be created), its payload protection the
// level's. Permissions: one grant per identity, its role's topics, default
// DENY, valid as long as its certificate.

#include <string>
#include <vector>

#include "idl/ehs_rig.pb.h"
#include "security/key_material.h"
#include "security/role_table.h"

namespace ehs::security {

// Every domain id a rig may use (idl/ehs_rig.proto, RigConfig.domain_id).
inline constexpr int kMinDomain = 0;
inline constexpr int kMaxDomain = 232;

std::string governance_xml(const RoleTable& table, config::RigSecurity::Protection protection);

// identities: the certificates issued (their role is the OU). Throws
// config::ConfigError for an identity whose role the table does not have.
std::string permissions_xml(const RoleTable& table, const std::vector<CertificateInfo>& identities);

}  // namespace ehs::security
