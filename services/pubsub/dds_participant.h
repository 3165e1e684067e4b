#pragma once
// The Fast DDS implementation of the pub/sub interface (publisher.h): one
// participant per process, configured from the rig config (domain, transport,
// discovery, participant lease) on top of the XML profile file, and typed
// publishers and subscriptions whose QoS is the profile of their TopicKind
// with the rig config's deadline and liveliness applied to loop topics.
// Fast DDS hands out raw pointers to its entities; this class and the handles
// (Writer, Reader) own them and delete them through their factories.

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "idl/ehs_rig.pb.h"
#include "services/pubsub/endpoint_matches.h"
#include "services/pubsub/loop_timing_qos.h"
#include "services/pubsub/participant_names.h"
#include "services/pubsub/publisher.h"
#include "services/pubsub/qos_mismatch.h"
#include "services/pubsub/qos_profiles.h"
#include "services/pubsub/topic_types.h"
#include "services/timing/wall_clock.h"

namespace ehs::services {

// The middleware refused something (participant, profile file, entity).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Keeps a subscription alive; destroying it deletes the reader.
class Subscription {
 public:
  virtual ~Subscription() = default;
  virtual int matched_writers() const = 0;
};

class DdsParticipant {
 public:
  // qos_file: resolved path of the XML profiles. Throws DdsError.
  DdsParticipant(const config::RigConfig& rig, const std::string& qos_file,
                 const std::string& name);
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  template <class T>
  std::unique_ptr<Publisher<T>> publisher(const std::string& topic, TopicKind kind);

  // Asserts the MANUAL_BY_PARTICIPANT liveliness of this process (kLoopRequest
  // writers): the service's own loop calls it, so a hung loop is a dead writer.
  void assert_liveliness();

  // timing: kObserved for a reader that judges no loop timing (loop_timing_qos.h).
  template <class T>
  std::unique_ptr<Subscription> subscribe(const std::string& topic, TopicKind kind,
                                          SampleHandler<T> handler, ReaderEvents events = {},
                                          ReaderTiming timing = ReaderTiming::kJudged);
  // The same, each sample with its writer's identity (GUID, participant name).
  template <class T>
  std::unique_ptr<Subscription> subscribe_from(const std::string& topic, TopicKind kind,
                                               SourcedHandler<T> handler, ReaderEvents events = {},
                                               ReaderTiming timing = ReaderTiming::kJudged);

  // What Fast DDS refused to match for incompatible QoS (each event is also
  // logged on stderr by topic and policy name).
  const QosMismatches& qos_mismatches() const { return mismatches_; }
  // Every writer's and reader's current matched count (endpoint_matches.h).
  const EndpointMatches& endpoint_matches() const { return matches_; }
  // What a start that never delivered should say: every endpoint's matched
  // count and, under DDS-Security, the participants that never authenticated.
  std::string discovery_summary() const;
  // Under DDS-Security: the rig's own processes (topic_names.h) discovered
  // at least handshake_timeout_s ago whose handshake with this participant
  // never ended (handshake_watch.h); empty without security.
  std::vector<std::string> stalled_handshakes(std::int64_t now_ns) const;
  const std::string& name() const { return name_; }

 private:
  template <class T>
  class Writer;
  template <class T>
  class Reader;

  eprosima::fastdds::dds::Topic* topic(const std::string& name,
                                       eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataWriterQos writer_qos(TopicKind kind) const;
  eprosima::fastdds::dds::DataReaderQos reader_qos(TopicKind kind, ReaderTiming timing) const;
  // Data-sharing on this kind of topic: transport DATA_SHARING, loop topics, no payload crypto.
  bool data_sharing_allowed(TopicKind kind) const;
  // Shared memory and UDP both on: endpoints send to a remote endpoint's
  // shared-memory locator alone when it has one (locator_preference.h).
  bool shared_memory_preferred() const;

  config::RigConfig rig_;
  std::string name_;
  QosMismatches mismatches_;
  EndpointMatches matches_;
  ParticipantNames names_;  // the participant's listener: outlives it
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mu_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

// The handles: each deletes its entity through its factory.
template <class T>
class DdsParticipant::Writer final : public Publisher<T>,
                                     public eprosima::fastdds::dds::DataWriterListener {
 public:
  Writer(eprosima::fastdds::dds::Publisher* pub, eprosima::fastdds::dds::Topic* topic,
         const eprosima::fastdds::dds::DataWriterQos& qos, QosMismatches* mismatches,
         EndpointMatches* matches, std::string participant)
      : pub_(pub), topic_(topic->get_name()), mismatches_(mismatches), matches_(matches),
        participant_(std::move(participant)) {
    matches_->matched(EndpointMatches::Side::kWriter, topic_, 0);
    writer_ = pub_->create_datawriter(topic, qos, this);
    if (writer_ == nullptr) throw DdsError("cannot create the writer of " + topic->get_name());
  }
  ~Writer() override {
    // Reliable state topics: give readers a moment to get the last samples.
    writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 200'000'000));
    pub_->delete_datawriter(writer_);
  }
  // Fast DDS 2.9's write() takes a void*, but only reads the sample.
  void publish(const T& sample) override {
    writer_->write(const_cast<T*>(&sample));
    closed_misses_.store(deadline_misses_.load());
  }
  int matched_readers() const override { return matched_.load(); }
  bool wait_acknowledged(double timeout_s) override {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<long double>(timeout_s))) == ReturnCode_t::RETCODE_OK;
  }
  std::uint64_t offered_deadline_misses() const override { return closed_misses_.load(); }
  void on_offered_deadline_missed(eprosima::fastdds::dds::DataWriter*,
                                  const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& s) override {
    deadline_misses_.store(static_cast<std::uint64_t>(s.total_count));
  }
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
    matched_.store(s.current_count);
    matches_->matched(EndpointMatches::Side::kWriter, topic_, s.current_count);
  }
  void on_offered_incompatible_qos(
      eprosima::fastdds::dds::DataWriter*,
      const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& s) override {
    mismatches_->incompatible(QosMismatches::Side::kWriter, topic_, s.last_policy_id,
                              static_cast<std::uint64_t>(s.total_count));
    log_incompatible_qos(participant_, topic_, "writer", s.last_policy_id);
  }

 private:
  eprosima::fastdds::dds::Publisher* pub_;
  std::string topic_;
  QosMismatches* mismatches_;
  EndpointMatches* matches_;
  std::string participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<int> matched_{0};
  std::atomic<std::uint64_t> deadline_misses_{0};  // Fast DDS's count, the tail's included
  std::atomic<std::uint64_t> closed_misses_{0};    // its count at the latest write (publisher.h)
};

template <class T>
class DdsParticipant::Reader final : public Subscription,
                                     public eprosima::fastdds::dds::DataReaderListener {
 public:
  Reader(eprosima::fastdds::dds::Subscriber* sub, eprosima::fastdds::dds::Topic* topic,
         const eprosima::fastdds::dds::DataReaderQos& qos, SourcedHandler<T> handler,
         ReaderEvents events, QosMismatches* mismatches, EndpointMatches* matches,
         std::string participant, const ParticipantNames* names)
      : sub_(sub), handler_(std::move(handler)), events_(std::move(events)),
        topic_(topic->get_name()), mismatches_(mismatches), matches_(matches),
        participant_(std::move(participant)), names_(names) {
    matches_->matched(EndpointMatches::Side::kReader, topic_, 0);
    reader_ = sub_->create_datareader(topic, qos, this);
    if (reader_ == nullptr) {
      throw DdsError("cannot create the reader of " + topic->get_name());
    }
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    sub_->delete_datareader(reader_);
  }
  int matched_writers() const override { return matched_.load(); }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    // Local: Fast DDS may call from more than one reception thread.
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) handler_(sample, names_->origin(info), wall_clock_ns());
    }
  }
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override {
    // Per writer (last_publication_handle): an alive stranger on the topic
    // must not hide the loss of the paired writer (issue 11).
    if (events_.on_liveliness && s.alive_count_change != 0) {
      // Lost (lease expired) or removed (participant lease expired): both count.
      events_.on_liveliness(names_->origin(s.last_publication_handle), s.alive_count_change > 0,
                            wall_clock_ns());
    }
    if (events_.on_writer_gone && s.not_alive_count_change > 0) {
      events_.on_writer_gone(ParticipantNames::id_of(s.last_publication_handle), wall_clock_ns());
    }
  }
  void on_requested_deadline_missed(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& s) override {
    if (events_.on_deadline_missed) {
      events_.on_deadline_missed(static_cast<std::uint64_t>(s.total_count), wall_clock_ns());
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    matched_.store(s.current_count);
    mismatches_->reader_matched(topic_, s.current_count);
    matches_->matched(EndpointMatches::Side::kReader, topic_, s.current_count);
    if (events_.on_writer_gone && s.current_count_change < 0) {
      events_.on_writer_gone(ParticipantNames::id_of(s.last_publication_handle), wall_clock_ns());
    }
    if (events_.on_matched) events_.on_matched(s.current_count, wall_clock_ns());
  }
  void on_requested_incompatible_qos(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& s) override {
    mismatches_->incompatible(QosMismatches::Side::kReader, topic_, s.last_policy_id,
                              static_cast<std::uint64_t>(s.total_count));
    log_incompatible_qos(participant_, topic_, "reader", s.last_policy_id);
  }

 private:
  eprosima::fastdds::dds::Subscriber* sub_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  SourcedHandler<T> handler_;
  ReaderEvents events_;
  std::string topic_;
  QosMismatches* mismatches_;
  EndpointMatches* matches_;
  std::string participant_;
  const ParticipantNames* names_;
  std::atomic<int> matched_{0};
};

template <class T>
std::unique_ptr<Publisher<T>> DdsParticipant::publisher(const std::string& name, TopicKind kind) {
  using PubSub = typename TopicType<T>::PubSub;
  eprosima::fastdds::dds::Topic* t = topic(name, eprosima::fastdds::dds::TypeSupport(new PubSub()));
  return std::make_unique<Writer<T>>(publisher_, t, writer_qos(kind), &mismatches_, &matches_,
                                     name_);
}

template <class T>
std::unique_ptr<Subscription> DdsParticipant::subscribe(const std::string& name, TopicKind kind,
                                                        SampleHandler<T> handler,
                                                        ReaderEvents events, ReaderTiming timing) {
  return subscribe_from<T>(
      name, kind,
      [h = std::move(handler)](const T& sample, const SampleOrigin&, std::int64_t now) {
        h(sample, now);
      },
      std::move(events), timing);
}

template <class T>
std::unique_ptr<Subscription> DdsParticipant::subscribe_from(const std::string& name,
                                                             TopicKind kind,
                                                             SourcedHandler<T> handler,
                                                             ReaderEvents events,
                                                             ReaderTiming timing) {
  using PubSub = typename TopicType<T>::PubSub;
  eprosima::fastdds::dds::Topic* t = topic(name, eprosima::fastdds::dds::TypeSupport(new PubSub()));
  return std::make_unique<Reader<T>>(subscriber_, t, reader_qos(kind, timing), std::move(handler),
                                     std::move(events), &mismatches_, &matches_, name_,
                                     &names_);
}

}  // namespace ehs::services
