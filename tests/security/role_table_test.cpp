// The role table (configs/security/roles.pbtxt) against the topic names of
// services/topics/topic_names.h, the invariants issue 10 states, and the
// documents generated from it.
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "config/config_error.h"
#include "security/role_table.h"
#include "security/security_documents.h"

namespace ehs::security {
namespace {

// Every "ehs/..." literal of the header, so a topic added there and not to
// the table (or the other way round) fails here.
std::set<std::string> header_topics() {
  std::ifstream in(EHS_TOPIC_NAMES_HEADER);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::set<std::string> out;
  const std::regex literal("\"(ehs/[a-z_]+)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), literal); it != std::sregex_iterator();
       ++it) {
    out.insert((*it)[1].str());
  }
  return out;
}

TEST(RoleTable, NamesExactlyTheTopicsOfTopicNamesHeader) {
  const std::set<std::string> header = header_topics();
  ASSERT_GE(header.size(), 9u);
  const RoleTable t = load_role_table(kDefaultRoleTable);
  const std::vector<std::string> table = t.topics();
  EXPECT_EQ(std::set<std::string>(table.begin(), table.end()), header);
}

TEST(RoleTable, HasTheRolesOfTheIssue) {
  const RoleTable t = load_role_table(kDefaultRoleTable);
  for (const char* r : {"plant", "filter", "controller", "supervisor", "recorder", "operator", "observer"}) {
    EXPECT_TRUE(t.has_role(r)) << r;
  }
}

// Each topic's only publisher, as the issue states the invariant.
TEST(RoleTable, OnlyTheOwningRolePublishesEachLoopAndCommandTopic) {
  const RoleTable t = load_role_table(kDefaultRoleTable);
  const std::pair<const char*, const char*> owner[] = {
      {"ehs/sensor_sample", "plant"},         {"ehs/filtered_state", "filter"},
      {"ehs/valve_request", "controller"},    {"ehs/valve_command", "supervisor"},
      {"ehs/supervisor_status", "supervisor"}, {"ehs/mode_ack", "supervisor"},
      {"ehs/mode_command", "operator"}};
  for (const auto& [topic, role] : owner) {
    for (const std::string& r : t.roles()) {
      EXPECT_EQ(t.may_publish(r, topic), r == role) << r << " " << topic;
    }
  }
  for (const std::string& topic : t.topics()) {
    EXPECT_FALSE(t.may_publish("observer", topic)) << topic;
  }
  for (const char* t_ : {"ehs/sensor_sample", "ehs/valve_command", "ehs/mode_command"}) {
    EXPECT_FALSE(t.may_publish("recorder", t_));
  }
}

TEST(RoleTable, BadTablesAreRefusedNamingTheRoleAndValue) {
  config::RoleTable raw;
  auto* g = raw.add_role();
  g->set_role("plant");
  g->add_publish("sensor_sample");
  try {
    RoleTable t(raw, "roles.pbtxt");
    FAIL() << "accepted a topic without the ehs/ prefix";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("role[plant].publish"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sensor_sample"), std::string::npos) << e.what();
  }
  raw.mutable_role(0)->set_publish(0, "ehs/sensor_sample");
  *raw.add_role() = raw.role(0);
  EXPECT_THROW(RoleTable(raw, "roles.pbtxt"), config::ConfigError);  // declared twice
  EXPECT_THROW(RoleTable(config::RoleTable(), "roles.pbtxt"), config::ConfigError);
}

TEST(SecurityDocuments, GovernanceHasOneRulePerTopicAndTheChosenPayloadProtection) {
  const RoleTable t = load_role_table(kDefaultRoleTable);
  for (const auto& [p, kind] : {std::pair{config::RigSecurity::NONE, "NONE"},
                                std::pair{config::RigSecurity::SIGN, "SIGN"},
                                std::pair{config::RigSecurity::ENCRYPT, "ENCRYPT"}}) {
    const std::string x = governance_xml(t, p);
    EXPECT_NE(x.find("<allow_unauthenticated_participants>false<"), std::string::npos);
    EXPECT_NE(x.find("<enable_join_access_control>true<"), std::string::npos);
    EXPECT_NE(x.find("<discovery_protection_kind>ENCRYPT<"), std::string::npos);
    EXPECT_NE(x.find("<liveliness_protection_kind>ENCRYPT<"), std::string::npos);
    for (const std::string& topic : t.topics()) {
      EXPECT_NE(x.find("<topic_expression>" + topic + "</topic_expression>"), std::string::npos);
    }
    std::size_t rules = 0, kinds = 0;
    for (auto at = x.find("<topic_rule>"); at != std::string::npos; at = x.find("<topic_rule>", at + 1)) ++rules;
    const std::string k = std::string("<data_protection_kind>") + kind + "<";
    for (auto at = x.find(k); at != std::string::npos; at = x.find(k, at + 1)) ++kinds;
    EXPECT_EQ(rules, t.topics().size());
    EXPECT_EQ(kinds, rules) << kind;
  }
}

TEST(SecurityDocuments, PermissionsGrantEachIdentityItsRoleOnly) {
  const RoleTable t = load_role_table(kDefaultRoleTable);
  CertificateInfo plant;
  plant.subject = "CN=plant-1,OU=plant,O=EHS Rig";
  plant.common_name = "plant-1";
  plant.role = "plant";
  plant.not_before = 1'700'000'000;
  plant.not_after = 1'800'000'000;
  CertificateInfo watcher = plant;
  watcher.subject = "CN=watcher,OU=observer,O=EHS Rig";
  watcher.common_name = "watcher";
  watcher.role = "observer";
  const std::string x = permissions_xml(t, {plant, watcher});
  EXPECT_NE(x.find("<subject_name>CN=plant-1,OU=plant,O=EHS Rig</subject_name>"), std::string::npos);
  EXPECT_NE(x.find("<not_before>2023-11-14T22:13:20</not_before>"), std::string::npos);
  const std::string plant_grant = x.substr(x.find("<grant name=\"plant-1\">"), x.find("<grant name=\"watcher\">") - x.find("<grant name=\"plant-1\">"));
  const std::string watcher_grant = x.substr(x.find("<grant name=\"watcher\">"));
  EXPECT_NE(plant_grant.find("<publish><topics>\n          <topic>ehs/sensor_sample<"), std::string::npos);
  EXPECT_EQ(watcher_grant.find("<publish>"), std::string::npos);
  EXPECT_NE(watcher_grant.find("<default>DENY</default>"), std::string::npos);
  CertificateInfo rogue = plant;
  rogue.role = "admin";
  EXPECT_THROW(permissions_xml(t, {rogue}), config::ConfigError);
}

}  // namespace
}  // namespace ehs::security
