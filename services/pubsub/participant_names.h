#pragma once
// The names of the participants this one discovered, by GUID prefix: what
// makes a writer's GUID (SampleInfo) an identity a consumer can pair with
// (services/timing/writer_pairing.h). It is the participant's listener; only
// discovery callbacks are taken (status mask none), so the readers' own
// listeners still get their data.

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "services/timing/sample_origin.h"

namespace ehs::services {

class ParticipantNames : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    Prefix p;
    const auto& g = info.info.m_guid.guidPrefix.value;
    std::copy(std::begin(g), std::end(g), p.begin());
    std::lock_guard<std::mutex> lock(mu_);
    if (info.status == Status::DISCOVERED_PARTICIPANT ||
        info.status == Status::CHANGED_QOS_PARTICIPANT) {
      names_[p] = info.info.m_participantName.to_string();
    }
    // Removed or dropped participants keep their name: a late sample still
    // reports who sent it.
  }

  // The origin of a sample: its writer's GUID and, when discovered, its name.
  SampleOrigin origin(const eprosima::fastdds::dds::SampleInfo& info) const {
    SampleOrigin o;
    o.known = true;
    o.writer = id_of(info.publication_handle);
    Prefix p;
    std::copy(o.writer.begin(), o.writer.begin() + 12, p.begin());
    std::lock_guard<std::mutex> lock(mu_);
    const auto it = names_.find(p);
    if (it != names_.end()) o.participant = it->second;
    return o;
  }

  static WriterId id_of(const eprosima::fastdds::dds::InstanceHandle_t& h) {
    WriterId w{};
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = h.value[i];
    return w;
  }

 private:
  using Prefix = std::array<std::uint8_t, 12>;
  mutable std::mutex mu_;
  std::map<Prefix, std::string> names_;
};

}  // namespace ehs::services
