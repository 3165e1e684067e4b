#include "services/pubsub/security_settings.h"

#include <ctime>
#include <filesystem>
#include <memory>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

namespace ehs::services {
namespace {

constexpr const char* kLoopback = "127.0.0.1";

security::IdentityFiles files_of(const config::RigConfig& rig, const std::string& participant_name) {
  const config::RigSecurity& s = rig.security();
  const std::string keystore = s.keystore().empty() ? "keystore" : s.keystore();
  return security::identity_files(keystore, security::identity_of(rig, participant_name),
                                  s.protection());
}

std::string file_uri(const std::string& path) {
  return "file://" + std::filesystem::absolute(path).lexically_normal().string();
}

}  // namespace

std::vector<std::pair<std::string, std::string>> security_properties(
    const security::IdentityFiles& f) {
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", file_uri(f.ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(f.certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", file_uri(f.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", file_uri(f.ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", file_uri(f.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", file_uri(f.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

security::CertificateInfo check_security_material(const config::RigConfig& rig,
                                                  const std::string& participant_name) {
  return security::check_material(files_of(rig, participant_name), std::time(nullptr));
}

void apply_security(const config::RigConfig& rig, const std::string& participant_name,
                    eprosima::fastdds::dds::DomainParticipantQos& qos) {
  if (!rig.security().enabled()) return;
  check_security_material(rig, participant_name);
  for (const auto& [name, value] : security_properties(files_of(rig, participant_name))) {
    qos.properties().properties().emplace_back(name, value);
  }
}

void apply_localhost_only(const config::RigConfig& rig,
                          eprosima::fastdds::dds::DomainParticipantQos& qos) {
  if (!rig.localhost_only()) return;
  auto& t = qos.transport();
  if (t.use_builtin_transports) {
    // The builtin set is shared memory + UDPv4 on every interface.
    t.use_builtin_transports = false;
    t.user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    t.user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }
  for (auto& d : t.user_transports) {
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(d)) {
      udp->interfaceWhiteList = {kLoopback};
    }
  }
}

}  // namespace ehs::services
