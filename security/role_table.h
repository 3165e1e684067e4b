#pragma once
// The rig's role table (configs/security/roles.pbtxt, idl/ehs_security.proto):
// loaded and checked once, then asked who may publish or subscribe what. The
// governance and permissions documents (security_documents.h) and ehsctl's
// local refusal are both made from it.

#include <set>
#include <string>
#include <vector>

#include "idl/ehs_security.pb.h"

namespace ehs::security {

// The shipped table: configs/security/roles.pbtxt.
inline constexpr const char* kDefaultRoleTable = "security/roles.pbtxt";

class RoleTable {
 public:
  // Checks: every role named once and non-empty, every topic an "ehs/..."
  // name listed at most once per direction. Throws config::ConfigError
  // naming origin, the role and the value.
  RoleTable(config::RoleTable table, const std::string& origin);

  bool has_role(const std::string& role) const;
  bool may_publish(const std::string& role, const std::string& topic) const;
  bool may_subscribe(const std::string& role, const std::string& topic) const;
  // Every topic the table names, sorted (the governance has one rule each).
  std::vector<std::string> topics() const;
  std::vector<std::string> roles() const;
  const config::RoleGrant& grant(const std::string& role) const;  // throws std::out_of_range

 private:
  config::RoleTable table_;
};

// Reads a role table (a path, or a name in configs/). Throws config::ConfigError.
RoleTable load_role_table(const std::string& path);

}  // namespace ehs::security
