// ehs-recorder: subscribes to every rig topic and writes one recording
// (docs/recording.md): an MCAP file with one channel per topic whose messages
// are the samples' CDR bytes, as PubSubType::serialize makes them for the wire.
//
//   ehs-recorder --out FILE [--scenario FILE] [--controller narc] [--gains stable]
//                [--rig FILE] [--domain N] [--label TEXT]
//                [--flush-records N] [--flush-sample-time S] [--flush-period S] [--fsync]
//                [--compression zstd|none]
//
// The scenario, law and gains only fill the run metadata and attachments (the
// recorder records what the rig publishes). Everything, the flush policy and the output file
// included, is checked before joining the domain: a bad value exits 2.
// SIGINT/SIGTERM stop it cleanly (file flushed and closed, exit 0). A kill -9
// loses at most what the flush policy buffers (docs/recording.md).

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <vector>
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "recording/flush_policy.h"
#include "recording/recording_error.h"
#include "recording/run_writer.h"
#include "services/app/exit_codes.h"
#include "services/app/log_line.h"
#include "services/app/realtime_priority.h"
#include "services/app/rig_config.h"
#include "services/app/service_loop.h"
#include "services/app/service_main.h"
#include "services/recorder/recorder_node.h"
#include "services/recorder/recorder_status.h"
#include "services/recorder/rig_header.h"
#include "recording/sim_recorder.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

constexpr const char* kName = topics::kServiceRecorder;
constexpr std::chrono::milliseconds kPoll{10};
// Wall-clock flush: a stalled rig (no new plant time) still reaches the
// kernel within this period.
constexpr double kDefaultFlushPeriodS = 0.5;

struct RecorderOptions {
  std::string out;
  std::string label;
  recording::FlushPolicy flush;
  double flush_period_s = kDefaultFlushPeriodS;
  std::string compression = "zstd";
};

// The sample's bytes as the publisher's PubSubType serialised them for the
// wire (the same generated code; no per-topic conversion).
template <class M>
std::string wire_bytes(const M& m) {
  thread_local typename TopicType<M>::PubSub type;
  M& sample = const_cast<M&>(m);  // serialize() takes void*; it only reads
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) {
    throw std::runtime_error(std::string("cannot serialise a ") + std::string(recording::TopicOf<M>::type));
  }
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

int run_recorder(const ServiceOptions& o, const ServiceConfig& c, const RecorderOptions& ro,
                 recording::RunWriter& writer) {
  recorder::RecorderNode node(writer);
  // c.rig carries the recorder's own transport (configure_recorder).
  DdsParticipant dds(c.rig, c.qos_file, kName);
  raise_loop_thread_priority(c.rig, kName);  // before the readers (realtime_priority.h)
  ServiceReporter report(dds, kName, o.health_file);
  std::vector<std::unique_ptr<Subscription>> subs;
  // Matched writers per loop topic (DDS threads write, the loop below reads).
  std::array<std::atomic<int>, recorder::kLoopTopics> loop_writers{};
  auto add = [&](auto* tag, TopicKind kind) {
    using M = std::remove_pointer_t<decltype(tag)>;
    const std::string topic(recording::TopicOf<M>::topic);
    const std::size_t index = recording::RunWriter::topic_index(topic);
    ReaderEvents ev;
    if (is_loop(kind) && subs.size() < loop_writers.size()) {
      std::atomic<int>& n = loop_writers.at(subs.size());  // loop topics come first
      ev.on_matched = [&n](int writers, std::int64_t) { n.store(writers); };
    }
    subs.push_back(dds.subscribe<M>(
        topic, kind,
        [&node, index](const M& m, std::int64_t receive_ns) {
          node.on_sample(index, static_cast<std::uint64_t>(receive_ns),
                         recording::own_publish_time_ns(m), wire_bytes(m));
        },
        ev, ReaderTiming::kObserved));
  };
  add(static_cast<msg::SensorSample*>(nullptr), TopicKind::kLoop);
  add(static_cast<msg::FilteredState*>(nullptr), TopicKind::kLoop);
  add(static_cast<msg::ValveRequest*>(nullptr), TopicKind::kLoopRequest);
  add(static_cast<msg::ValveCommand*>(nullptr), TopicKind::kLoop);
  add(static_cast<msg::GroundTruth*>(nullptr), TopicKind::kLoop);
  add(static_cast<msg::SupervisorStatus*>(nullptr), TopicKind::kState);
  add(static_cast<msg::ModeCommand*>(nullptr), TopicKind::kCommand);
  add(static_cast<msg::ModeAck*>(nullptr), TopicKind::kState);
  add(static_cast<msg::TimingStats*>(nullptr), TopicKind::kState);
  add(static_cast<msg::ServiceState*>(nullptr), TopicKind::kState);
  int reported_matched = -1;
  auto matched_topics = [&loop_writers] {
    int n = 0;
    for (const auto& w : loop_writers) n += w.load() > 0;
    return n;
  };
  auto report_matched = [&] {
    const int n = matched_topics();
    if (n == reported_matched) return;
    reported_matched = n;
    report.state(msg::LIFECYCLE_ACTIVE, recorder::matched_detail(n));
  };
  report_matched();
  log_line(kName, "recording to " + ro.out);

  // run: the recorder waits for the rig as long as it takes (no start-up
  // timeout, no cut-off) and ends on a stop, --duration or a failed write.
  const std::int64_t flush_ns = to_ns(ro.flush_period_s);
  std::int64_t next_flush = wall_clock_ns() + flush_ns;
  CutOffWatch no_cut_off(config::RigTiming(), kName);
  ServiceLoopHooks hooks;
  hooks.received_any = [] { return true; };
  hooks.finished = [&node] { return node.counts().failed > 0; };
  hooks.poll = [&](std::int64_t now, std::uint64_t) {
    report_matched();
    if (now >= next_flush) {
      node.flush();
      next_flush = now + flush_ns;
    }
  };
  run_service_loop(dds, o, c, no_cut_off, kPoll, hooks);

  // deactivate: no handler runs after the readers go; the file is closed.
  subs.clear();
  node.close();
  const recorder::RecorderCounts n = node.counts();
  const std::string summary = std::to_string(n.messages) + " messages written to " + ro.out +
                              (n.failed ? ", " + std::to_string(n.failed) + " failed" : "");
  log_line(kName, summary);
  if (n.failed > 0) {
    const std::string what = "recording failed: " + node.first_error();
    log_line(kName, what);
    report.state(msg::LIFECYCLE_FAILED, what.substr(0, 255));
    return kExitFailure;
  }
  report.state(msg::LIFECYCLE_INACTIVE, summary);
  return kExitOk;
}

// The recorder's own configure step: the flush policy, the file itself (its
// header names the rig as configured), then its own transport to run with.
std::unique_ptr<recording::RunWriter> configure_recorder(const ServiceOptions& o,
                                                         ServiceConfig& c, RecorderOptions& ro) {
  ro.flush.validate();
  if (!(ro.flush_period_s > 0) || !std::isfinite(ro.flush_period_s)) {
    throw std::invalid_argument("--flush-period must be a positive number of seconds, not " +
                                std::to_string(ro.flush_period_s));
  }
  recorder::RigRunInfo info;
  info.software_version = EHS_VERSION;
  info.start_time_unix_ns = wall_clock_ns();
  info.law = o.law;
  info.gains_preset = o.gains;
  info.label = ro.label;
  recording::mcap::WriterOptions wo;
  wo.flush = ro.flush;
  wo.compression = ro.compression == "none" ? recording::mcap::Compression::kNone
                                            : recording::mcap::Compression::kZstd;
  auto writer = std::make_unique<recording::RunWriter>(
      ro.out, recorder::rig_run_info(c.scenario, c.rig, info),
      recording::parameter_set(c.scenario, o.law),
      recorder::rig_files(c.scenario, c.rig), wo);
  c.rig.set_transport(c.rig.recorder_transport());  // ehs_rig.proto, recorder_transport
  return writer;
}

}  // namespace
}  // namespace ehs::services

int main(int argc, char** argv) {
  namespace svc = ehs::services;
  svc::RecorderOptions ro;
  std::unique_ptr<ehs::recording::RunWriter> writer;
  svc::ServiceProgram p;
  p.name = svc::kName;
  p.options.law = true;
  p.add_options = [&ro](CLI::App& app) {
    app.add_option("--out", ro.out, "Recording to write (created or truncated)")->required();
    app.add_option("--label", ro.label, "Name of the run in reports and plot legends");
    app.add_option("--flush-records", ro.flush.max_records,
                   "Close the chunk after this many messages")->capture_default_str();
    app.add_option("--flush-sample-time", ro.flush.max_sample_time_s,
                   "Close the chunk once it spans this much log time, s")->capture_default_str();
    app.add_option("--flush-period", ro.flush_period_s,
                   "Flush at least this often in wall-clock time, s")->capture_default_str();
    app.add_flag("--fsync", ro.flush.sync_to_disk, "fsync after every flush (power loss)");
    app.add_option("--compression", ro.compression, "Chunk compression")
        ->check(CLI::IsMember({"zstd", "none"}))
        ->capture_default_str();
  };
  p.configure = [&](const svc::ServiceOptions& o, svc::ServiceConfig& c) {
    writer = svc::configure_recorder(o, c, ro);
  };
  p.run = [&](const svc::ServiceOptions& o, const svc::ServiceConfig& c) {
    return svc::run_recorder(o, c, ro, *writer);
  };
  return svc::service_main(p, argc, argv);
}
