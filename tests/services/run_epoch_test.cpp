// A restarted plant rejoins (issue 11, finding 3): RunEpoch
// (services/timing/run_epoch.h) says when a paired writer's sample starts a
// new run, and TopicMonitor restarts its sequence tracking on it, but pairs
// the new incarnation (a new writer of the same name) only once the old one is
// gone (writer_pairing.h: never while it lives, or an impostor could take over).
#include <gtest/gtest.h>

#include "services/timing/run_epoch.h"
#include "services/timing/topic_monitor.h"

namespace ehs::services {
namespace {

constexpr std::uint64_t kWindow = 3;  // RigTiming.sequence_window
constexpr double kT = 0.001;
constexpr std::int64_t kMs = 1'000'000;
constexpr std::uint64_t kOldRun = 1'765'000'000'000'000'001ULL;
constexpr std::uint64_t kNewRun = 1'765'000'000'123'000'002ULL;

SampleOrigin plant_writer(std::uint8_t participant) {
  SampleOrigin o;
  o.known = true;
  o.writer[0] = 0x01;
  o.writer[11] = participant;
  o.writer[15] = 0x03;
  o.participant = "ehs-plant";
  return o;
}

msg::SampleStamp stamp(std::uint64_t run, std::uint64_t k, std::int64_t origin_ns) {
  msg::SampleStamp s;
  s.run_id(run);
  s.seq(k);
  s.sample_time_s(static_cast<double>(k) * kT);
  s.origin_time_ns(origin_ns);
  s.publish_time_ns(origin_ns);
  return s;
}

SequenceWindow window() {
  SequenceWindow w;
  w.ahead = kWindow;
  w.sample_time_s = kT;
  w.stamp_tolerance_s = 1e-6;
  w.samples = 600'000;
  return w;
}

TEST(RunEpoch, TheFirstRunIsTheRunAnotherStartsOnlyWhereASequenceStartsAfresh) {
  RunEpoch e(kWindow);
  EXPECT_EQ(e.check(kOldRun, 4711), RunVerdict::kSameRun);  // a late joiner starts anywhere
  EXPECT_EQ(e.check(kOldRun, 4712), RunVerdict::kSameRun);
  EXPECT_EQ(e.run(), kOldRun);
  // Another run id far into a sequence is no new run: rejected, counted.
  EXPECT_EQ(e.check(kNewRun, 900), RunVerdict::kOtherRun);
  EXPECT_EQ(e.other_run_samples(), 1u);
  EXPECT_EQ(e.run(), kOldRun);
  // At the start of a sequence (seq 0 .. the window) it is a new run.
  EXPECT_EQ(e.check(kNewRun, kWindow), RunVerdict::kNewRun);
  EXPECT_EQ(e.run(), kNewRun);
  EXPECT_EQ(e.new_runs(), 1u);
  EXPECT_EQ(e.check(kNewRun, kWindow + 1), RunVerdict::kSameRun);
  // The old run's late samples are of no run followed any more.
  EXPECT_EQ(e.check(kOldRun, 4713), RunVerdict::kOtherRun);
  EXPECT_EQ(e.other_run_samples(), 2u);
}

TEST(RunEpoch, APinnedConsumerAcceptsOnlyItsOwnRun) {
  RunEpoch e(kWindow);
  e.pin(kNewRun);
  EXPECT_EQ(e.check(kOldRun, 0), RunVerdict::kOtherRun);  // even at seq 0
  EXPECT_EQ(e.check(kNewRun, 0), RunVerdict::kSameRun);
  EXPECT_EQ(e.new_runs(), 0u);
}

TEST(RunEpoch, PlantRunIdsAreTheStartTimeAndNeverZero) {
  EXPECT_EQ(plant_run_id(1'765'000'000'000'000'123LL), 1'765'000'000'000'000'123ULL);
  EXPECT_EQ(plant_run_id(0), 1u);
  EXPECT_EQ(plant_run_id(-5), 1u);
  EXPECT_NE(plant_run_id(1000), plant_run_id(1001));
}

// The sensor topic as ehs-filter and ehs-supervisor see it: the plant is
// killed at sample 5000 and a new ehs-plant starts (new GUID, new run id, seq 0).
TEST(TopicMonitorRestart, ANewIncarnationPairsOnlyOnceTheOldIsGoneAndItsSeqZeroIsNotStale) {
  TopicMonitor m("ehs/sensor_sample", TimingThresholds{kMs, 2 * kMs, true}, 10 * kMs, "ehs-plant",
                 window());
  const SampleOrigin old_plant = plant_writer(2);
  const SampleOrigin new_plant = plant_writer(7);
  std::int64_t now = 0;
  for (std::uint64_t k = 0; k <= 5000; ++k, now += kMs) {
    ASSERT_TRUE(m.admit(old_plant));
    ASSERT_EQ(m.on_sample(stamp(kOldRun, k, now), now), Arrival::kOnTime) << k;
  }
  EXPECT_FALSE(m.take_new_run());  // the first run is no restart
  // The new incarnation while the old writer is still alive: a stranger.
  EXPECT_FALSE(m.admit(new_plant));
  EXPECT_EQ(m.pairing().foreign_samples(), 1u);
  // The old writer is gone (liveliness lost, unmatched): the new one pairs,
  // its seq 0 starts a new run, on time, not stale.
  m.writer_gone(old_plant.writer);
  now += 2000 * kMs;
  ASSERT_TRUE(m.admit(new_plant));
  EXPECT_EQ(m.on_sample(stamp(kNewRun, 0, now), now), Arrival::kOnTime);
  EXPECT_TRUE(m.take_new_run());
  EXPECT_FALSE(m.take_new_run());  // once
  for (std::uint64_t k = 1; k < 100; ++k) {
    now += kMs;
    ASSERT_TRUE(m.admit(new_plant));
    ASSERT_EQ(m.on_sample(stamp(kNewRun, k, now), now), Arrival::kOnTime) << k;
  }
  EXPECT_EQ(m.sequence().restarts(), 1u);
  EXPECT_EQ(m.sequence().rejected(), 0u);
  EXPECT_EQ(m.classifier().newest_seq(), 99u);
  // The old identity is a stranger now, whatever it sends.
  EXPECT_FALSE(m.admit(old_plant));
}

// The control: a restarted writer whose samples name no new run (as before
// run ids) has its seq 0 judged stale: the rig had to be restarted.
TEST(TopicMonitorRestart, ControlWithoutANewRunIdSeqZeroIsStale) {
  TopicMonitor m("ehs/sensor_sample", TimingThresholds{kMs, 2 * kMs, true}, 10 * kMs, "ehs-plant",
                 window());
  std::int64_t now = 0;
  for (std::uint64_t k = 0; k <= 5000; ++k, now += kMs) m.on_sample(stamp(kOldRun, k, now), now);
  EXPECT_EQ(m.on_sample(stamp(kOldRun, 0, now), now), Arrival::kStale);
  EXPECT_FALSE(m.take_new_run());
}

// A relay's paired writer (ehs-filter, not restarted) carries the new run:
// the same writer, a new run id at seq 0. A wild one far into the sequence is
// rejected and counted in the report's out_of_sequence.
TEST(TopicMonitorRestart, TheSameWriterCarryingANewRunRestartsAWildRunIdIsRejected) {
  TopicMonitor m("ehs/filtered_state", TimingThresholds{kMs, 2 * kMs, true}, 10 * kMs,
                 "ehs-filter", window());
  std::int64_t now = 0;
  for (std::uint64_t k = 0; k < 300; ++k, now += kMs) m.on_sample(stamp(kOldRun, k, now), now);
  EXPECT_EQ(m.on_sample(stamp(kNewRun, 300, now), now), Arrival::kOutOfSequence);
  EXPECT_EQ(m.report("ehs-controller", now, false).out_of_sequence(), 1u);
  EXPECT_EQ(m.on_sample(stamp(kOldRun, 300, now), now), Arrival::kOnTime);
  now += kMs;
  EXPECT_EQ(m.on_sample(stamp(kNewRun, 0, now), now), Arrival::kOnTime);
  EXPECT_TRUE(m.take_new_run());
}

// The plant's command reader is pinned to its own run: a command that
// answers another run's sample is never applied.
TEST(TopicMonitorRestart, APinnedMonitorRejectsCommandsOfAnotherRun) {
  TopicMonitor m("ehs/valve_command", TimingThresholds{kMs, 2 * kMs, true}, 10 * kMs,
                 "ehs-supervisor", window());
  m.pin_run(kNewRun);
  EXPECT_EQ(m.on_sample(stamp(kOldRun, 0, 0), 0), Arrival::kOutOfSequence);
  EXPECT_EQ(m.on_sample(stamp(kNewRun, 0, 0), 0), Arrival::kOnTime);
}

}  // namespace
}  // namespace ehs::services
