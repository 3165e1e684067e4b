#pragma once
// The names of the participants this one discovered, by GUID prefix: what
// makes a writer's GUID (SampleInfo) an identity a consumer can pair with
// (services/timing/writer_pairing.h). It is the participant's listener; only
// discovery and authentication callbacks are taken (status mask none), so the
// readers' own listeners still get their data. Under DDS-Security it also
// knows which discovered participants never authenticated: a pair that never
// does matches none of its endpoints (docs/security.md, "Known limits").

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/rtps/common/Token.h>

#include "services/pubsub/handshake_watch.h"
#include "services/timing/sample_origin.h"
#include "services/timing/wall_clock.h"

namespace ehs::services {

class ParticipantNames : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const Prefix p = prefix_of(info.info.m_guid.guidPrefix);
    std::lock_guard<std::mutex> lock(mu_);
    if (info.status == Status::DISCOVERED_PARTICIPANT ||
        info.status == Status::CHANGED_QOS_PARTICIPANT) {
      const std::string name = info.info.m_participantName.to_string();
      names_[p] = name;
      // PKI-DH identity tokens carry the certificate's subject (DDS-Security 1.1, 9.3.2.1).
      const std::string* subject = eprosima::fastrtps::rtps::DataHolderHelper::find_property_value(
          info.info.identity_token_, kSubjectProperty);
      if (subject != nullptr) subjects_[p] = *subject;
      // A secure participant announces an identity token; only those take
      // part in a DDS-Security handshake.
      handshakes_.discovered(p, name, !info.info.identity_token_.is_nil(), wall_clock_ns());
    }
    // Removed or dropped participants keep their name: a late sample still
    // reports who sent it.
  }

  void onParticipantAuthentication(
      eprosima::fastdds::dds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    const Prefix p = prefix_of(info.guid.guidPrefix);
    std::lock_guard<std::mutex> lock(mu_);
    if (info.status == Info::AUTHORIZED_PARTICIPANT) {
      handshakes_.authorized(p);
    } else {
      handshakes_.refused(p);
    }
  }

  // handshake_watch.h, under this listener's lock.
  std::vector<std::string> stalled_handshakes(std::int64_t now_ns, std::int64_t min_age_ns,
                                              const std::set<std::string>& names) const {
    std::lock_guard<std::mutex> lock(mu_);
    return handshakes_.stalled(now_ns, min_age_ns, names);
  }
  std::string unauthenticated() const {
    std::lock_guard<std::mutex> lock(mu_);
    return handshakes_.unauthenticated();
  }

  // The origin of a sample: its writer's GUID and, when discovered, its name.
  SampleOrigin origin(const eprosima::fastdds::dds::SampleInfo& info) const {
    return origin(info.publication_handle);
  }
  // The same for a writer known by its handle (a liveliness change).
  SampleOrigin origin(const eprosima::fastdds::dds::InstanceHandle_t& writer) const {
    SampleOrigin o;
    o.known = true;
    o.writer = id_of(writer);
    Prefix p;
    std::copy(o.writer.begin(), o.writer.begin() + p.size(), p.begin());
    std::lock_guard<std::mutex> lock(mu_);
    const auto it = names_.find(p);
    if (it != names_.end()) o.participant = it->second;
    const auto sub = subjects_.find(p);
    if (sub != subjects_.end()) o.identity = sub->second;
    return o;
  }

  static WriterId id_of(const eprosima::fastdds::dds::InstanceHandle_t& h) {
    WriterId w{};
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = h.value[i];
    return w;
  }

 private:
  using Prefix = HandshakeWatch::Prefix;
  static Prefix prefix_of(const eprosima::fastrtps::rtps::GuidPrefix_t& g) {
    Prefix p;
    std::copy(std::begin(g.value), std::end(g.value), p.begin());
    return p;
  }
  static constexpr const char* kSubjectProperty = "dds.cert.sn";
  mutable std::mutex mu_;
  std::map<Prefix, std::string> names_;
  std::map<Prefix, std::string> subjects_;  // secure participants: certificate subject
  HandshakeWatch handshakes_;
};

}  // namespace ehs::services
