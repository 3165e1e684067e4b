#include "services/pubsub/dds_participant.h"

#include <mutex>
#include <set>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "services/app/rig_config.h"
#include "services/pubsub/locator_preference.h"
#include "services/pubsub/security_settings.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

// GUID prefix of `fast-discovery-server -i 0` (Fast DDS 2.9 convention).
constexpr const char* kServerGuidPrefix = "44.53.00.5f.45.50.52.4f.53.49.4d.41";

Duration_t seconds(double s) { return Duration_t(static_cast<long double>(s)); }

dds::DomainParticipantFactory* factory_with_profiles(const std::string& qos_file) {
  dds::DomainParticipantFactory* f = dds::DomainParticipantFactory::get_instance();
  // Loading the same file twice is harmless; a missing or malformed one is not.
  // Not at the same time, though: Fast DDS's profile manager is not
  // thread-safe, and two threads loading at once (ehs-rig table1 --parallel)
  // make the second fail with "Error adding profile".
  static std::mutex load_mu;
  std::lock_guard<std::mutex> lock(load_mu);
  if (f->load_XML_profiles_file(qos_file) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot load the QoS profile file " + qos_file +
                   " (missing, or not a Fast DDS XML profile file)");
  }
  return f;
}

}  // namespace

DdsParticipant::DdsParticipant(const config::RigConfig& rig, const std::string& qos_file,
                               const std::string& name)
    : rig_(rig), name_(name) {
  dds::DomainParticipantFactory* f = factory_with_profiles(qos_file);
  dds::DomainParticipantQos pqos;
  if (f->get_participant_qos_from_profile(kParticipantProfile, pqos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(qos_file + ": no participant profile named " + kParticipantProfile);
  }
  pqos.name(name);
  auto& disc = pqos.wire_protocol().builtin.discovery_config;
  disc.leaseDuration = seconds(rig.timing().participant_lease_s());
  disc.leaseDuration_announcementperiod = seconds(rig.timing().participant_announcement_s());

  if (rig.transport() == config::RigConfig::UDP) {
    pqos.transport().use_builtin_transports = false;
    pqos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }
  if (rig.discovery().mode() == config::RigDiscovery::SERVER) {
    disc.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    disc.discoveryServer_client_syncperiod = seconds(rig.discovery().client_sync_period_s());
    eprosima::fastrtps::rtps::RemoteServerAttributes server;
    server.ReadguidPrefix(kServerGuidPrefix);
    eprosima::fastrtps::rtps::Locator_t locator;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, rig.discovery().server_address());
    locator.port = rig.discovery().server_port();
    server.metatrafficUnicastLocatorList.push_back(locator);
    disc.m_DiscoveryServers.push_back(server);
  }

  apply_localhost_only(rig, pqos);
  apply_security(rig, name, pqos);  // checks the key material first (MaterialError)
  // The listener takes only discovery (the names of the writers' participants).
  participant_ = f->create_participant(static_cast<dds::DomainId_t>(rig.domain_id()), pqos,
                                       &names_, dds::StatusMask::none());
  if (participant_ == nullptr) {
    throw DdsError("cannot create the DDS participant " + name + " on domain " +
                   std::to_string(rig.domain_id()));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    f->delete_participant(participant_);
    throw DdsError("cannot create the DDS publisher/subscriber of " + name);
  }
}

DdsParticipant::~DdsParticipant() {
  // Handles (writers, readers) are deleted by their owners first.
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::string DdsParticipant::discovery_summary() const {
  std::string out = matches_.describe();
  if (rig_.security().enabled()) {
    const std::string missing = names_.unauthenticated();
    out += "; discovered but not authenticated: " + (missing.empty() ? "none" : missing);
  }
  return out;
}

std::vector<std::string> DdsParticipant::stalled_handshakes(std::int64_t now_ns) const {
  if (!rig_.security().enabled()) return {};
  static const std::set<std::string> kRigProcesses = {
      topics::kServicePlant,      topics::kServiceFilter,   topics::kServiceController,
      topics::kServiceSupervisor, topics::kServiceRecorder, topics::kServiceLauncher};
  return names_.stalled_handshakes(now_ns, to_ns(rig_.security().handshake_timeout_s()),
                                   kRigProcesses);
}

void DdsParticipant::assert_liveliness() { participant_->assert_liveliness(); }

dds::Topic* DdsParticipant::topic(const std::string& name, dds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(topics_mu_);
  const auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  type.register_type(participant_);
  dds::Topic* t = participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError("cannot create topic " + name);
  topics_[name] = t;
  return t;
}

dds::DataWriterQos DdsParticipant::writer_qos(TopicKind kind) const {
  dds::DataWriterQos q;
  if (publisher_->get_datawriter_qos_from_profile(writer_profile(kind), q) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(std::string("the QoS profile file has no data_writer profile ") +
                   writer_profile(kind));
  }
  if (is_loop(kind)) offer_loop_timing(q, rig_);
  // Data-sharing only on the loop topics, and only with transport
  // DATA_SHARING (ehs_rig.proto says why not by default). A state-topic reader (ehs-rig,
  // the recorder) read a stopping service's final report from the writer's
  // shared segment, and when the process left first the sample was gone: 1
  // run in 8 lost the plant's final timing report though the writer had its
  // acknowledgement. Through the transport the reader holds its own copy.
  // Under DDS-Security a signed or encrypted payload must go through the
  // crypto plugin; with protection NONE the payload is in clear either way,
  // and data-sharing delivers it only to readers that the access control
  // matched (docs/security.md).
  if (!data_sharing_allowed(kind)) q.data_sharing().off();
  if (shared_memory_preferred()) q.endpoint().external_unicast_locators = prefer_shared_memory();
  return q;
}

dds::DataReaderQos DdsParticipant::reader_qos(TopicKind kind, ReaderTiming timing) const {
  dds::DataReaderQos q;
  if (subscriber_->get_datareader_qos_from_profile(reader_profile(kind), q) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(std::string("the QoS profile file has no data_reader profile ") +
                   reader_profile(kind));
  }
  if (is_loop(kind)) request_loop_timing(q, rig_, timing);
  if (!data_sharing_allowed(kind)) q.data_sharing().off();
  if (shared_memory_preferred()) q.endpoint().external_unicast_locators = prefer_shared_memory();
  return q;
}

bool DdsParticipant::shared_memory_preferred() const {
  return rig_.transport() != config::RigConfig::UDP;
}

bool DdsParticipant::data_sharing_allowed(TopicKind kind) const {
  const bool payload_protected = rig_.security().enabled() &&
                                 rig_.security().protection() != config::RigSecurity::NONE;
  return rig_.transport() == config::RigConfig::DATA_SHARING && is_loop(kind) && !payload_protected;
}

}  // namespace ehs::services
