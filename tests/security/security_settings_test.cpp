// What the rig config's security block and localhost_only do to a
// participant's QoS (services/pubsub/security_settings.h), without creating
// one; and the default identities of the rig's processes.
#include <filesystem>
#include <map>
#include <string>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>

#include "security/keystore.h"
#include "services/pubsub/security_settings.h"

namespace ehs::services {
namespace {

namespace rtps = eprosima::fastdds::rtps;

TEST(SecuritySettings, PropertiesNameTheThreeBuiltinPluginsWithAbsoluteFileUris) {
  const security::IdentityFiles f =
      security::identity_files("ks", "plant", config::RigSecurity::SIGN);
  std::map<std::string, std::string> p;
  for (const auto& [k, v] : security_properties(f)) p[k] = v;
  const std::string ks = "file://" + (std::filesystem::current_path() / "ks").string();
  EXPECT_EQ(p["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(p["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(p["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  EXPECT_EQ(p["dds.sec.auth.builtin.PKI-DH.identity_ca"], ks + "/ca/ca.pem");
  EXPECT_EQ(p["dds.sec.auth.builtin.PKI-DH.identity_certificate"], ks + "/identities/plant/cert.pem");
  EXPECT_EQ(p["dds.sec.auth.builtin.PKI-DH.private_key"], ks + "/identities/plant/key.pem");
  EXPECT_EQ(p["dds.sec.access.builtin.Access-Permissions.permissions_ca"], ks + "/ca/ca.pem");
  EXPECT_EQ(p["dds.sec.access.builtin.Access-Permissions.governance"], ks + "/governance/sign.p7s");
  EXPECT_EQ(p["dds.sec.access.builtin.Access-Permissions.permissions"], ks + "/permissions.p7s");
}

// Any dds.sec.* property set on the QoS.
bool has_security_property(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  for (const auto& p : qos.properties().properties()) {
    if (p.name().rfind("dds.sec.", 0) == 0) return true;
  }
  return false;
}

TEST(SecuritySettings, OffByDefaultAndRefusedWithTheFileWhenMaterialIsMissing) {
  config::RigConfig rig;
  eprosima::fastdds::dds::DomainParticipantQos qos;
  apply_security(rig, "ehs-plant", qos);
  EXPECT_FALSE(has_security_property(qos));
  rig.mutable_security()->set_enabled(true);
  rig.mutable_security()->set_keystore("/nonexistent-keystore");
  try {
    apply_security(rig, "ehs-plant", qos);
    FAIL() << "missing material accepted";
  } catch (const security::MaterialError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-keystore/ca/ca.pem: CA certificate missing"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(has_security_property(qos));
}

TEST(SecuritySettings, DefaultIdentitiesFollowTheProcess) {
  EXPECT_EQ(security::default_identity("ehs-plant"), "plant");
  EXPECT_EQ(security::default_identity("ehs-supervisor"), "supervisor");
  EXPECT_EQ(security::default_identity("ehs-recorder"), "recorder");
  EXPECT_EQ(security::default_identity("ehs-rig"), "launcher");
  EXPECT_EQ(security::default_identity("ehsctl"), "operator");
  config::RigConfig rig;
  rig.mutable_security()->set_identity("alice");
  EXPECT_EQ(security::identity_of(rig, "ehsctl"), "alice");
}

TEST(LocalhostOnly, SharedMemoryPlusUdpOnLoopbackOnly) {
  config::RigConfig rig;
  eprosima::fastdds::dds::DomainParticipantQos qos;
  apply_localhost_only(rig, qos);
  EXPECT_TRUE(qos.transport().use_builtin_transports) << "off by default";
  rig.set_localhost_only(true);
  apply_localhost_only(rig, qos);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  int shm = 0, udp = 0;
  for (const auto& d : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(d)) ++shm;
    if (auto u = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(d)) {
      ++udp;
      EXPECT_EQ(u->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
    }
  }
  EXPECT_EQ(shm, 1);
  EXPECT_EQ(udp, 1);
  // A UDP-only rig keeps its one transport, whitelisted.
  eprosima::fastdds::dds::DomainParticipantQos udp_qos;
  udp_qos.transport().use_builtin_transports = false;
  udp_qos.transport().user_transports.push_back(std::make_shared<rtps::UDPv4TransportDescriptor>());
  apply_localhost_only(rig, udp_qos);
  ASSERT_EQ(udp_qos.transport().user_transports.size(), 1u);
  EXPECT_EQ(std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(
                udp_qos.transport().user_transports[0])->interfaceWhiteList,
            std::vector<std::string>{"127.0.0.1"});
}

}  // namespace
}  // namespace ehs::services
