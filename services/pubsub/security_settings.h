#pragma once
// What the rig config's security block and localhost_only do to a Fast DDS
// participant (idl/ehs_rig.proto, docs/security.md), apart from the
// participant itself (dds_participant.h): the DDS-Security plugin properties
// for this process's identity, after checking its material, and the
// loopback-only interface whitelist.

#include <string>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "idl/ehs_rig.pb.h"
#include "security/key_material.h"
#include "security/keystore.h"

namespace ehs::services {

// The builtin PKI-DH / Access-Permissions / AES-GCM-GMAC properties for these
// files ("file://" + absolute path, as Fast DDS needs).
std::vector<std::pair<std::string, std::string>> security_properties(
    const security::IdentityFiles& files);

// The files of participant_name's identity (RigSecurity.identity or its
// default) in the rig's keystore, checked now: throws security::MaterialError
// naming the file and the reason. Only when rig.security().enabled().
security::CertificateInfo check_security_material(const config::RigConfig& rig,
                                                  const std::string& participant_name);

// Both steps on a participant QoS; nothing when security is off.
void apply_security(const config::RigConfig& rig, const std::string& participant_name,
                    eprosima::fastdds::dds::DomainParticipantQos& qos);

// localhost_only: shared memory and UDPv4 on 127.0.0.1 only (interface
// whitelist), whatever transports the QoS had; nothing otherwise.
void apply_localhost_only(const config::RigConfig& rig,
                          eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace ehs::services
