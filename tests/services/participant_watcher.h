#pragma once
// A bare participant that counts the others appearing on a domain: how the
// integration tests see that a refused configuration never joined it.

#include <atomic>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

namespace ehs::services::testing_support {

// Counts the participants other than itself that appear on a domain.
class ParticipantWatcher : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit ParticipantWatcher(int domain) {
    namespace dds = eprosima::fastdds::dds;
    participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<dds::DomainId_t>(domain), dds::PARTICIPANT_QOS_DEFAULT, this);
  }
  ~ParticipantWatcher() override {
    eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->delete_participant(
        participant_);
  }
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
      ++seen_;
    }
  }
  int seen() const { return seen_.load(); }
  bool ok() const { return participant_ != nullptr; }

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::atomic<int> seen_{0};
};

}  // namespace ehs::services::testing_support
