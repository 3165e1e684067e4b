#include "security/role_table.h"

#include <algorithm>
#include <stdexcept>

#include "config/config_error.h"
#include "config/config_loader.h"

namespace ehs::security {
namespace {

void check_topics(const google::protobuf::RepeatedPtrField<std::string>& topics,
                  const std::string& origin, const std::string& field) {
  std::set<std::string> seen;
  for (const std::string& t : topics) {
    if (t.rfind("ehs/", 0) != 0 || t.size() == 4) {
      throw config::ConfigError(origin, 0, field, "\"" + t + "\" is not a rig topic (ehs/...)");
    }
    if (!seen.insert(t).second) {
      throw config::ConfigError(origin, 0, field, "\"" + t + "\" is listed twice");
    }
  }
}

}  // namespace

RoleTable::RoleTable(config::RoleTable table, const std::string& origin)
    : table_(std::move(table)) {
  if (table_.role_size() == 0) throw config::ConfigError(origin, 0, "role", "no role declared");
  std::set<std::string> names;
  for (const config::RoleGrant& g : table_.role()) {
    if (g.role().empty()) throw config::ConfigError(origin, 0, "role.role", "a role without a name");
    if (!names.insert(g.role()).second) {
      throw config::ConfigError(origin, 0, "role.role", "role \"" + g.role() + "\" declared twice");
    }
    check_topics(g.publish(), origin, "role[" + g.role() + "].publish");
    check_topics(g.subscribe(), origin, "role[" + g.role() + "].subscribe");
  }
}

const config::RoleGrant& RoleTable::grant(const std::string& role) const {
  for (const config::RoleGrant& g : table_.role()) {
    if (g.role() == role) return g;
  }
  throw std::out_of_range("no role \"" + role + "\" in the role table");
}

bool RoleTable::has_role(const std::string& role) const {
  const auto& r = table_.role();
  return std::any_of(r.begin(), r.end(), [&](const config::RoleGrant& g) { return g.role() == role; });
}

bool RoleTable::may_publish(const std::string& role, const std::string& topic) const {
  if (!has_role(role)) return false;
  const auto& p = grant(role).publish();
  return std::find(p.begin(), p.end(), topic) != p.end();
}

bool RoleTable::may_subscribe(const std::string& role, const std::string& topic) const {
  if (!has_role(role)) return false;
  const auto& s = grant(role).subscribe();
  return std::find(s.begin(), s.end(), topic) != s.end();
}

std::vector<std::string> RoleTable::topics() const {
  std::set<std::string> all;
  for (const config::RoleGrant& g : table_.role()) {
    all.insert(g.publish().begin(), g.publish().end());
    all.insert(g.subscribe().begin(), g.subscribe().end());
  }
  return {all.begin(), all.end()};
}

std::vector<std::string> RoleTable::roles() const {
  std::vector<std::string> out;
  for (const config::RoleGrant& g : table_.role()) out.push_back(g.role());
  return out;
}

RoleTable load_role_table(const std::string& path) {
  const std::string resolved = config::resolve_config_path(path);
  config::RoleTable t;
  config::load_file(resolved, &t);
  return RoleTable(std::move(t), resolved);
}

}  // namespace ehs::security
