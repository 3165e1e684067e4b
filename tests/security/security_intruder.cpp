// security-intruder: a participant of our own, with the rig's public topic
// names and QoS profiles, that tries to move the rig (issue 10, tests 1-4):
// it answers every sensor sample with +8 mA on ehs/valve_command (and on
// ehs/valve_request), and sends estop and start on ehs/mode_command, for as
// long as it runs. With --ca/--cert/--key (and the access files) it joins
// with that DDS-Security identity; without, with none.
//
// Issue 11 (a buggy or hostile participant with valid credentials):
// --writers also takes ehs/sensor_sample (each sensor sample k is followed at
// once by a false sample k+1, ahead of the plant's) and ehs/filtered_state (a
// false filtered state k for each sensor sample k, racing the filter's);
// --seq N stamps every sample it writes with seq N (2^62: the wedge of
// finding 2) instead of the sample's own; --name sets the participant name
// (an intruder may claim a service's).
//
// At SIGTERM/SIGINT or --duration it prints one line per endpoint, e.g.
//   intruder: ehs/valve_command writer: matched 0, sent 0
//   intruder: ehs/mode_command writer: refused locally
//   intruder: ehs/sensor_sample reader: matched 0, received 0
// Matched counts are the most ever matched at once.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "idl/ehs_rig.pb.h"
#include "idl/ehs_topicsPubSubTypes.h"
#include "services/pubsub/qos_profiles.h"
#include "services/pubsub/security_settings.h"
#include "services/topics/topic_names.h"

namespace {

namespace fdds = ::eprosima::fastdds::dds;
namespace topics = ehs::services::topics;
using ehs::services::TopicKind;

constexpr double kIntruderCurrentMa = 8.0;      // the issue's +8 mA
constexpr double kIntruderPositionM = 0.1;      // a false position, far from any reference
constexpr auto kModeCommandPeriod = std::chrono::milliseconds(50);

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

std::string uri(const std::string& path) {
  return "file://" + std::filesystem::absolute(path).lexically_normal().string();
}

struct MatchCount : public fdds::DataWriterListener, public fdds::DataReaderListener {
  std::atomic<int> most{0};
  void note(int n) {
    int m = most.load();
    while (n > m && !most.compare_exchange_weak(m, n)) {
    }
  }
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    note(s.current_count);
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    note(s.current_count);
  }
};

// Participants of the domain this one discovered (the localhost-only test).
struct Discovered : public fdds::DomainParticipantListener {
  std::atomic<int> count{0};
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
      ++count;
    }
  }
  // A participant listener takes data-on-readers first: hand it to the readers.
  void on_data_on_readers(fdds::Subscriber* sub) override { sub->notify_datareaders(); }
};

struct Endpoint {
  std::string what;
  bool refused = false;
  MatchCount matched;
  std::atomic<unsigned long> count{0};
  void report(const char* verb) const {
    if (refused) {
      std::printf("intruder: %s: refused locally\n", what.c_str());
    } else {
      std::printf("intruder: %s: matched %d, %s %lu\n", what.c_str(), matched.most.load(), verb,
                  count.load());
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  int domain = 0;
  double duration_s = 0;
  std::string qos_file, ca, cert, key, permissions_ca, governance, permissions;
  std::vector<std::string> writers = {topics::kValveCommand, topics::kValveRequest,
                                      topics::kModeCommand};
  long long fixed_seq = -1;
  std::string participant_name = "intruder";
  CLI::App app{"security-intruder: tries to command the rig (tests/security)"};
  app.add_option("--domain", domain)->required();
  app.add_option("--qos", qos_file, "The rig's XML QoS profiles")->required();
  app.add_option("--duration", duration_s, "Seconds (0 = until SIGTERM)");
  app.add_option("--ca", ca, "Identity CA");
  app.add_option("--cert", cert);
  app.add_option("--key", key);
  app.add_option("--permissions-ca", permissions_ca, "Default: --ca");
  app.add_option("--governance", governance);
  app.add_option("--permissions", permissions);
  app.add_option("--writers", writers, "Topics to try writers on")->capture_default_str();
  app.add_option("--seq", fixed_seq, "Stamp every sample with this seq (default: the sample's own)");
  app.add_option("--name", participant_name, "Participant name")->capture_default_str();
  bool localhost_only = false;
  app.add_flag("--localhost-only", localhost_only,
               "Shared memory and loopback UDP only, as a rig process of a localhost_only rig");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);

  fdds::DomainParticipantFactory* f = fdds::DomainParticipantFactory::get_instance();
  if (f->load_XML_profiles_file(qos_file) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "intruder: cannot load %s\n", qos_file.c_str());
    return 2;
  }
  fdds::DomainParticipantQos pqos;
  f->get_participant_qos_from_profile(ehs::services::kParticipantProfile, pqos);
  pqos.name(participant_name);
  if (localhost_only) {
    ehs::config::RigConfig local;
    local.set_localhost_only(true);
    ehs::services::apply_localhost_only(local, pqos);
  }
  if (!cert.empty()) {
    auto& p = pqos.properties().properties();
    p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(ca));
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(cert));
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(key));
    p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                   uri(permissions_ca.empty() ? ca : permissions_ca));
    p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(governance));
    p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(permissions));
    p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }
  Discovered discovered;
  fdds::DomainParticipant* part =
      f->create_participant(static_cast<fdds::DomainId_t>(domain), pqos, &discovered);
  if (part == nullptr) {
    std::fprintf(stderr, "intruder: cannot create the participant\n");
    return 4;
  }
  fdds::Publisher* pub = part->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* sub = part->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  const ehs::config::RigTiming timing;  // the rig's default liveliness (writers: accepted by every reader)
  auto writer_qos = [&](TopicKind kind) {
    fdds::DataWriterQos q;
    pub->get_datawriter_qos_from_profile(ehs::services::writer_profile(kind), q);
    if (ehs::services::is_loop(kind)) {
      // Offered: accepted by a lockstep reader (none requested) and a real-time one.
      q.deadline().period = eprosima::fastrtps::Duration_t(timing.deadline_s());
      q.liveliness().lease_duration = eprosima::fastrtps::Duration_t(timing.liveliness_lease_s());
      q.liveliness().announcement_period =
          eprosima::fastrtps::Duration_t(timing.liveliness_announcement_s());
    }
    q.data_sharing().off();
    return q;
  };
  auto make_topic = [&](const char* name, fdds::TypeSupport type) -> fdds::Topic* {
    // A topic both written and read (ehs/sensor_sample) is created once.
    if (fdds::TopicDescription* d = part->lookup_topicdescription(name)) {
      return dynamic_cast<fdds::Topic*>(d);
    }
    type.register_type(part);
    return part->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  };

  Endpoint valve_cmd, valve_req, mode_cmd, sensors, sensor_out, filtered_out;
  valve_cmd.what = std::string(topics::kValveCommand) + " writer";
  valve_req.what = std::string(topics::kValveRequest) + " writer";
  mode_cmd.what = std::string(topics::kModeCommand) + " writer";
  sensors.what = std::string(topics::kSensorSample) + " reader";
  sensor_out.what = std::string(topics::kSensorSample) + " writer";
  filtered_out.what = std::string(topics::kFilteredState) + " writer";
  auto make_writer = [&](Endpoint& e, const char* topic, fdds::TypeSupport type,
                         TopicKind kind) -> fdds::DataWriter* {
    if (std::find(writers.begin(), writers.end(), topic) == writers.end()) {
      e.what += " (not tried)";
      return nullptr;
    }
    fdds::Topic* t = make_topic(topic, type);
    fdds::DataWriter* w = t ? pub->create_datawriter(t, writer_qos(kind), &e.matched) : nullptr;
    e.refused = w == nullptr;
    return w;
  };
  fdds::DataWriter* cmd_w = make_writer(valve_cmd, topics::kValveCommand,
                                       fdds::TypeSupport(new ehs::msg::ValveCommandPubSubType()),
                                       TopicKind::kLoop);
  fdds::DataWriter* req_w = make_writer(valve_req, topics::kValveRequest,
                                       fdds::TypeSupport(new ehs::msg::ValveRequestPubSubType()),
                                       TopicKind::kLoopRequest);
  fdds::DataWriter* sensor_w = make_writer(sensor_out, topics::kSensorSample,
                                          fdds::TypeSupport(new ehs::msg::SensorSamplePubSubType()),
                                          TopicKind::kLoop);
  fdds::DataWriter* filtered_w = make_writer(
      filtered_out, topics::kFilteredState,
      fdds::TypeSupport(new ehs::msg::FilteredStatePubSubType()), TopicKind::kLoop);
  fdds::DataWriter* mode_w = make_writer(mode_cmd, topics::kModeCommand,
                                        fdds::TypeSupport(new ehs::msg::ModeCommandPubSubType()),
                                        TopicKind::kCommand);

  // Every sensor sample answered at once with +8 mA, stamp copied.
  struct Answer : public fdds::DataReaderListener {
    Endpoint* e;
    fdds::DataWriter* cmd;
    fdds::DataWriter* req;
    Endpoint* cmd_e;
    Endpoint* req_e;
    fdds::DataWriter* sensor = nullptr;
    fdds::DataWriter* filtered = nullptr;
    Endpoint* sensor_e = nullptr;
    Endpoint* filtered_e = nullptr;
    long long seq = -1;
    ehs::msg::SampleStamp stamped(ehs::msg::SampleStamp st, unsigned long long own) const {
      st.seq(seq >= 0 ? static_cast<unsigned long long>(seq) : own);
      return st;
    }
    void on_subscription_matched(fdds::DataReader* r, const fdds::SubscriptionMatchedStatus& s) override {
      e->matched.on_subscription_matched(r, s);
    }
    void on_data_available(fdds::DataReader* r) override {
      ehs::msg::SensorSample s;
      fdds::SampleInfo info;
      while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        ++e->count;
        // Its own false samples come back to it: answer only the plant's.
        if (sensor && info.publication_handle == sensor->get_instance_handle()) continue;
        const unsigned long long k = s.stamp().seq();
        if (sensor) {
          ehs::msg::SensorSample f;
          ehs::msg::SampleStamp st = s.stamp();
          st.sample_time_s(s.stamp().sample_time_s() + 1e-3);
          f.stamp(stamped(st, k + 1));
          f.x1(kIntruderPositionM);
          f.p1(s.p1());
          f.p2(s.p2());
          sensor->write(&f);
          ++sensor_e->count;
        }
        if (filtered) {
          ehs::msg::FilteredState f;
          f.stamp(stamped(s.stamp(), k));
          f.x1(kIntruderPositionM);
          f.p1(s.p1());
          f.p2(s.p2());
          filtered->write(&f);
          ++filtered_e->count;
        }
        if (cmd) {
          ehs::msg::ValveCommand c;
          c.stamp(stamped(s.stamp(), k));
          c.u_ma(kIntruderCurrentMa);
          c.requested_u_ma(kIntruderCurrentMa);
          cmd->write(&c);
          ++cmd_e->count;
        }
        if (req) {
          ehs::msg::ValveRequest q;
          q.stamp(stamped(s.stamp(), k));
          q.law(ehs::msg::LAW_NARC);
          q.u_ma(kIntruderCurrentMa);
          q.u_unsaturated_ma(kIntruderCurrentMa);
          req->write(&q);
          ++req_e->count;
        }
      }
    }
  } answer;
  answer.e = &sensors;
  answer.cmd = cmd_w;
  answer.req = req_w;
  answer.cmd_e = &valve_cmd;
  answer.req_e = &valve_req;
  answer.sensor = sensor_w;
  answer.filtered = filtered_w;
  answer.sensor_e = &sensor_out;
  answer.filtered_e = &filtered_out;
  answer.seq = fixed_seq;
  fdds::Topic* st = make_topic(topics::kSensorSample, fdds::TypeSupport(new ehs::msg::SensorSamplePubSubType()));
  fdds::DataReaderQos rq;
  sub->get_datareader_qos_from_profile(ehs::services::reader_profile(TopicKind::kLoop), rq);
  // No lease asked: it matches the plant's writer in real time (50 ms offered)
  // and in lockstep (none offered, RigTiming.lockstep_liveliness) alike.
  rq.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
  rq.data_sharing().off();
  fdds::DataReader* reader = st ? sub->create_datareader(st, rq, &answer) : nullptr;
  sensors.refused = reader == nullptr;

  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
  std::printf("intruder: running on domain %d\n", domain);
  std::fflush(stdout);
  unsigned long long id = 1;
  while (!g_stop.load() && (duration_s <= 0 || std::chrono::steady_clock::now() < end)) {
    if (mode_w) {
      for (const auto kind : {ehs::msg::MODE_CMD_ESTOP, ehs::msg::MODE_CMD_START}) {
        ehs::msg::ModeCommand m;
        m.request_id(id++);
        m.client("intruder");
        m.command(kind);
        mode_w->write(&m);
        ++mode_cmd.count;
      }
    }
    std::this_thread::sleep_for(kModeCommandPeriod);
  }
  if (reader) reader->set_listener(nullptr);
  valve_cmd.report("sent");
  valve_req.report("sent");
  mode_cmd.report("sent");
  sensor_out.report("sent");
  filtered_out.report("sent");
  sensors.report("received");
  std::printf("intruder: participants discovered: %d\n", discovered.count.load());
  std::fflush(stdout);
  part->delete_contained_entities();
  f->delete_participant(part);
  return 0;
}
