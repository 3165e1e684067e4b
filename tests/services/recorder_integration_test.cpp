// ehs-recorder on the real rig (label integration, DDS domains 210-212 and
// 220; see the note in tests/services/CMakeLists.txt): the metrics of a
// recorded lockstep run equal the run's own and ehs-sim's; a recorder killed
// with -9 leaves a readable file and loses at most its flush policy's bound;
// a bad configuration is refused before joining the domain; a plant held for
// its recorder (--hold-start) steps nothing until ehs-rig's go.

#include <signal.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <gtest/gtest.h>

#include "hand_started_rig.h"
#include "integration_helpers.h"
#include "participant_watcher.h"
#include "recording/run_recording.h"
#include "recording/report/recording_metrics.h"
#include "services/app/start_gate.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;


long file_size(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 ? static_cast<long>(st.st_size) : -1;
}

// Starts ehs-recorder and waits until its readers exist.
std::unique_ptr<ChildProcess> start_recorder(const std::vector<std::string>& extra,
                                             const std::string& log) {
  std::vector<std::string> argv = {ts::bin("ehs-recorder")};
  argv.insert(argv.end(), extra.begin(), extra.end());
  auto p = std::make_unique<ChildProcess>("ehs-recorder", argv, log);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (ts::read_text(log).find("recording to") == std::string::npos) {
    if (!p->running() || std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "ehs-recorder did not start:\n" << ts::read_text(log);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return p;
}

std::uint64_t count_topic(const recording::Recording& r, std::string_view topic) {
  const recording::mcap::Channel* c = r.file.channel_by_topic(topic);
  if (c == nullptr) return 0;
  std::uint64_t n = 0;
  for (const auto& m : r.file.messages) n += m.channel_id == c->id;
  return n;
}

// Newest sensor seq in the file, and checks the file's sensor samples are in
// order (repeats of the newest allowed: lockstep re-sends).
std::uint64_t last_sensor_seq(const recording::Recording& r) {
  std::uint64_t last = 0;
  bool any = false;
  for (const auto& d : r.all<msg::SensorSample>()) {
    if (any) {
      EXPECT_GE(d.msg.stamp().seq(), last) << "sensor samples out of order in " << r.path;
    }
    last = d.msg.stamp().seq();
    any = true;
  }
  EXPECT_TRUE(any) << r.path << " holds no sensor sample";
  return last;
}

TEST(RecorderIntegration, MetricsFromTheRecordingEqualTheRunsAndEhsSims) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string scenario = ts::scenario_file(dir, "condition2_sudden_load.pbtxt", 2.0);
  const ts::Output rig = ts::run({ts::bin("ehs-rig"), "run", scenario, "--controller", "narc",
                                  "--domain", "210", "--record", dir + "/rig.mcap"},
                                 dir + "/rig.log");
  ASSERT_EQ(rig.exit_code, 0) << rig.text;
  // The recorder joins last, once ehs-rig has heard all four services and the
  // held plant (one newcomer at a time, rig_runner.cpp), and still has every
  // sample from 0 (below).
  const auto all_active = rig.text.find("all four services active");
  const auto recorder_started = rig.text.find("started ehs-recorder");
  ASSERT_NE(all_active, std::string::npos) << rig.text;
  ASSERT_NE(recorder_started, std::string::npos) << rig.text;
  EXPECT_LT(all_active, recorder_started) << rig.text;
  const ts::Output sim = ts::run({ts::sim_bin(), "run", "--scenario", scenario, "--controller",
                                  "narc", "--out", dir + "/sim.csv", "--record",
                                  dir + "/sim.mcap"},
                                 dir + "/sim.log");
  ASSERT_EQ(sim.exit_code, 0) << sim.text;

  const recording::Recording rec = recording::read_recording(dir + "/rig.mcap");
  EXPECT_TRUE(rec.warning.empty()) << rec.warning;
  const recording::RunInfo& h = rec.info;
  EXPECT_EQ(h.source, recording::kSourceRig);
  EXPECT_EQ(h.clock, recording::kClockLockstep);
  EXPECT_EQ(h.controller, "narc");
  EXPECT_EQ(h.scenario, "condition2_sudden_load");
  ASSERT_TRUE(rec.scenario);
  EXPECT_EQ(rec.scenario->duration_s(), 2.0);
  EXPECT_NE(rec.file.attachment_named(recording::kRigAttachment), nullptr);
  EXPECT_FALSE(h.software_version.empty());
  EXPECT_GT(h.start_time_unix_ns, 0);
  EXPECT_EQ(rec.parameters.nominal.size(), 9u);
  // Every topic the run publishes is in the file, and the summary counts them.
  ASSERT_TRUE(rec.file.summary);
  for (const char* topic : {"ehs/sensor_sample", "ehs/filtered_state", "ehs/valve_request",
                            "ehs/valve_command", "ehs/supervisor_status", "ehs/timing_stats",
                            "ehs/service_state"}) {
    EXPECT_GT(count_topic(rec, topic), 0u) << topic;
    EXPECT_EQ(rec.file.summary->channel_message_counts.at(rec.file.channel_by_topic(topic)->id),
              count_topic(rec, topic));
  }
  EXPECT_EQ(last_sensor_seq(rec), 1999u);

  const recording::report::RecordingMetrics m = recording::report::tracking_metrics(rec);
  EXPECT_TRUE(m.applied_current);
  EXPECT_EQ(m.metrics.samples, 2000u);
  // The rig's own metrics (its exact line, 17 digits) ...
  EXPECT_EQ(std::stod(ts::field(rig.text, "exact: M=")), m.metrics.max_error_mm) << rig.text;
  EXPECT_EQ(std::stod(ts::field(rig.text, " mu=")), m.metrics.mean_error_mm);
  EXPECT_EQ(std::stod(ts::field(rig.text, " phi=")), m.metrics.phase_lag_deg);
  // ... and ehs-sim's for the same scenario (noise-free: the sensor is the truth).
  const recording::report::RecordingMetrics s =
      recording::report::tracking_metrics(recording::read_recording(dir + "/sim.mcap"));
  EXPECT_EQ(m.metrics.max_error_mm, s.metrics.max_error_mm);
  EXPECT_EQ(m.metrics.mean_error_mm, s.metrics.mean_error_mm);
  EXPECT_EQ(m.metrics.phase_lag_deg, s.metrics.phase_lag_deg);
  EXPECT_EQ(m.metrics.max_error_after_settle_mm, s.metrics.max_error_after_settle_mm);
  EXPECT_EQ(m.metrics.max_abs_u_ma, s.metrics.max_abs_u_ma);
  EXPECT_EQ(m.metrics.saturated_percent, s.metrics.saturated_percent);
}

// Two recorders beside one run: one killed mid-run, one killed after the run
// with its buffer still holding the tail (no wall-clock flush).
TEST(RecorderIntegration, KilledRecorderLeavesAReadableFileAndLosesAtMostItsFlushBound) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string domain = "211";
  constexpr double kDurationS = 3.0;
  constexpr unsigned kMaxRecords = 300;  // messages per chunk
  constexpr double kMaxSampleTimeS = 0.05;
  const std::string scenario =
      ts::scenario_file(dir, "condition1_nominal.pbtxt", kDurationS);
  const std::string mid = dir + "/mid.mcap";
  const std::string end = dir + "/end.mcap";
  auto mid_rec = start_recorder({"--out", mid, "--domain", domain}, dir + "/mid.log");
  auto end_rec = start_recorder({"--out", end, "--domain", domain, "--flush-records",
                                 std::to_string(kMaxRecords), "--flush-sample-time",
                                 std::to_string(kMaxSampleTimeS), "--flush-period", "1000"},
                                dir + "/end.log");
  ChildProcess rig("ehs-rig", {ts::bin("ehs-rig"), "run", scenario, "--domain", domain},
                   dir + "/rig.log");
  // Mid-run: once a few chunks are in the file (a fifth of the run's ~0.5 MB).
  constexpr long kKillAtBytes = 100'000;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (file_size(mid) < kKillAtBytes && rig.running() &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(rig.running()) << "the run ended before the kill:\n" << ts::read_text(dir + "/rig.log");
  mid_rec->signal(SIGKILL);
  while (rig.running() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(rig.exited_ok()) << ts::read_text(dir + "/rig.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the final reports arrive
  end_rec->signal(SIGKILL);
  while (mid_rec->running() || end_rec->running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(WTERMSIG(mid_rec->status()), SIGKILL);
  EXPECT_EQ(WTERMSIG(end_rec->status()), SIGKILL);

  // Mid-run: every complete chunk reads back, with one warning about the
  // lost tail (no summary), never an error.
  const recording::Recording a = recording::read_recording(mid);
  EXPECT_NE(a.warning.find("incomplete recording"), std::string::npos) << a.warning;
  EXPECT_FALSE(a.file.summary);
  EXPECT_GT(a.file.messages.size(), 1000u);
  const std::uint64_t a_last = last_sensor_seq(a);
  EXPECT_LT(a_last, 2999u) << "the kill was meant to fall mid-run";

  // After the run, killed between writes: every chunk but the open one, i.e.
  // a missing tail within the policy: fewer than max_records messages.
  const recording::Recording b = recording::read_recording(end);
  EXPECT_NE(b.warning.find("incomplete recording"), std::string::npos) << b.warning;
  EXPECT_EQ(b.info.flush_max_records, kMaxRecords);
  EXPECT_EQ(b.info.flush_max_sample_time_s, kMaxSampleTimeS);
  const std::uint64_t b_last = last_sensor_seq(b);
  constexpr std::uint64_t kLastSeq = 2999;
  constexpr std::uint64_t kLoopRecordsPerSample = 4;  // sensor, filtered, request, command
  ASSERT_LE(b_last, kLastSeq);
  EXPECT_LT((kLastSeq - b_last) * kLoopRecordsPerSample, kMaxRecords) << "last seq " << b_last;
}

TEST(RecorderIntegration, BadConfigIsRefusedBeforeJoiningTheDomainAndSigtermStopsCleanly) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const int domain = 212;
  const std::string d = std::to_string(domain);
  ts::ParticipantWatcher watcher(domain);
  ASSERT_TRUE(watcher.ok());
  const std::string out = dir + "/r.mcap";
  const struct {
    std::vector<std::string> extra;
    std::vector<std::string> expect;
  } cases[] = {
      {{"--flush-records", "0"}, {"configuration error", "max_records", "0"}},
      {{"--flush-sample-time", "-1"}, {"configuration error", "max_sample_time_s", "-1"}},
      {{"--flush-period", "0"}, {"configuration error", "--flush-period"}},
      {{"--controller", "lqr"}, {"configuration error", "lqr"}},
      {{"--scenario", dir + "/missing.pbtxt"}, {"configuration error", "missing.pbtxt"}},
  };
  int n = 0;
  for (const auto& c : cases) {
    std::vector<std::string> argv = {ts::bin("ehs-recorder"), "--out", out, "--domain", d};
    argv.insert(argv.end(), c.extra.begin(), c.extra.end());
    const ts::Output o = ts::run(argv, dir + "/bad" + std::to_string(n++) + ".log", 30);
    EXPECT_EQ(o.exit_code, 2) << o.text;
    for (const std::string& e : c.expect) EXPECT_NE(o.text.find(e), std::string::npos) << e << ": " << o.text;
  }
  const ts::Output no_dir = ts::run({ts::bin("ehs-recorder"), "--out", dir + "/no/such/dir/r.mcap",
                                     "--domain", d},
                                    dir + "/nodir.log", 30);
  EXPECT_EQ(no_dir.exit_code, 2) << no_dir.text;
  EXPECT_NE(no_dir.text.find("no/such/dir"), std::string::npos) << no_dir.text;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(watcher.seen(), 0) << "a recorder with a bad config joined the domain";

  // A good one joins, and SIGTERM closes its file whole (exit 0).
  auto good = start_recorder({"--out", out, "--domain", d}, dir + "/good.log");
  good->signal(SIGTERM);
  while (good->running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_TRUE(good->exited_ok()) << ts::read_text(dir + "/good.log");
  EXPECT_GT(watcher.seen(), 0);
  const recording::Recording r = recording::read_recording(out);
  EXPECT_TRUE(r.warning.empty()) << r.warning;
  EXPECT_EQ(r.info.source, recording::kSourceRig);
  EXPECT_TRUE(r.file.complete);
}

// ehs-rig holds its plant until the recorder has matched the plant's sensor
// writer (a best-effort reader drops the samples of a writer it has not
// matched yet: once in CI, a recording lost the first 39 samples of a run).
// The hold itself: nothing stepped for longer than the whole run takes, then
// the go, and the run to its end.
TEST(PlantStartGate, AHeldPlantStepsNothingUntilItsGo) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string scenario = ts::scenario_file(dir, "condition1_nominal.pbtxt", 1.0);
  const std::string rig_file = dir + "/rig.pbtxt";
  ts::write_text(rig_file, "clock: LOCKSTEP\n");
  ts::HandStartedRig rig(dir, scenario, rig_file, "220");
  rig.start_all({{ts::kPlantService, {"--hold-start"}}});
  // Unheld, the 1 s lockstep run is over in about 2 s from the start here.
  constexpr auto kHeld = std::chrono::seconds(4);
  std::this_thread::sleep_for(kHeld);
  ASSERT_TRUE(rig.process(ts::kPlantService).running()) << rig.logs();
  EXPECT_EQ(rig.log(ts::kPlantService).find("stepped"), std::string::npos) << rig.logs();

  rig.process(ts::kPlantService).signal(kStartGateSignal);
  ASSERT_TRUE(rig.wait_ended(ts::kPlantService, 30.0)) << rig.logs();
  EXPECT_TRUE(rig.process(ts::kPlantService).exited_ok()) << rig.logs();
  const std::string plant = rig.log(ts::kPlantService);
  EXPECT_NE(plant.find("stepped 1000 samples"), std::string::npos) << plant;
  EXPECT_EQ(plant.find("no go within"), std::string::npos) << plant;
}

}  // namespace
}  // namespace ehs::services
