// SequenceGuard (services/timing/sequence_guard.h): the paired writer's
// sequence sanity (issue 11, finding 2), with scripted sequences and times.
#include <limits>

#include <gtest/gtest.h>

#include "services/timing/sequence_guard.h"

namespace ehs::services {
namespace {

constexpr double kT = 0.001;
constexpr std::int64_t kTns = 1'000'000;
constexpr std::uint64_t kWild = 1ull << 62;

SequenceWindow lockstep_window() {
  SequenceWindow w;
  w.ahead = 20;
  w.sample_time_s = kT;
  w.stamp_tolerance_s = kT / 2;
  w.samples = 10'000;
  return w;
}

double t_of(std::uint64_t k) { return static_cast<double>(k) * kT; }

TEST(SequenceGuard, AWildSequenceNumberIsRejectedCountedAndNeverTheNewest) {
  SequenceGuard g(lockstep_window());
  for (std::uint64_t k = 0; k < 100; ++k) {
    ASSERT_EQ(g.check(k, t_of(k), 0), SequenceVerdict::kAccepted) << k;
  }
  // 2^62 with its own consistent stamp: beyond the window (and the run).
  EXPECT_EQ(g.check(kWild, t_of(kWild), 0), SequenceVerdict::kJump);
  // With the stamp of the sample it pretends to answer: the stamp is off.
  EXPECT_EQ(g.check(kWild, t_of(100), 0), SequenceVerdict::kStampOff);
  EXPECT_EQ(g.jumps(), 1u);
  EXPECT_EQ(g.stamps_off(), 1u);
  // The newest is still 99: the sequence goes on as if the wild ones never came.
  for (std::uint64_t k = 100; k < 200; ++k) {
    ASSERT_EQ(g.check(k, t_of(k), 0), SequenceVerdict::kAccepted) << k;
  }
  EXPECT_EQ(g.rejected(), 2u);
}

TEST(SequenceGuard, LockstepAcceptsTheWindowAheadAndNoMore) {
  SequenceGuard g(lockstep_window());
  ASSERT_EQ(g.check(10, t_of(10), 0), SequenceVerdict::kAccepted);
  // Next expected 11; 20 more may be skipped (11 + 20 = 31), not 21.
  EXPECT_EQ(g.check(32, t_of(32), 0), SequenceVerdict::kJump);
  EXPECT_EQ(g.check(31, t_of(31), 0), SequenceVerdict::kAccepted);
  // Older or repeated samples are the classifier's business (stale, duplicate): accepted here.
  EXPECT_EQ(g.check(31, t_of(31), 0), SequenceVerdict::kAccepted);
  EXPECT_EQ(g.check(12, t_of(12), 0), SequenceVerdict::kAccepted);
  EXPECT_EQ(g.check(52, t_of(52), 0), SequenceVerdict::kAccepted);  // 31 + 1 + 20
}

TEST(SequenceGuard, RealTimeAllowsWhatTheWallClockAdvanced) {
  SequenceWindow w = lockstep_window();
  w.wall_period_ns = kTns;
  SequenceGuard g(w);
  ASSERT_EQ(g.check(100, t_of(100), 0), SequenceVerdict::kAccepted);
  // The producer overran 300 periods and skipped their samples: 300 ms passed here too.
  EXPECT_EQ(g.check(401, t_of(401), 300 * kTns), SequenceVerdict::kAccepted);
  // 1 ms later a sample 300 ahead cannot be this producer's.
  EXPECT_EQ(g.check(702, t_of(702), 301 * kTns), SequenceVerdict::kJump);
  EXPECT_EQ(g.check(402, t_of(402), 301 * kTns), SequenceVerdict::kAccepted);
}

TEST(SequenceGuard, TheFirstSampleMayStartAnywhereInsideTheRun) {
  SequenceGuard late_joiner(lockstep_window());
  EXPECT_EQ(late_joiner.check(5000, t_of(5000), 0), SequenceVerdict::kAccepted);
  SequenceGuard wild_first(lockstep_window());
  EXPECT_EQ(wild_first.check(kWild, t_of(kWild), 0), SequenceVerdict::kJump);
  EXPECT_EQ(wild_first.check(10'000, t_of(10'000), 0), SequenceVerdict::kJump);  // past the last
  EXPECT_EQ(wild_first.check(0, t_of(0), 0), SequenceVerdict::kAccepted);
}

TEST(SequenceGuard, StampsFarFromThePlantTimeOfTheirSequenceAreRejected) {
  SequenceGuard g(lockstep_window());
  EXPECT_EQ(g.check(7, t_of(7) + 0.6 * kT, 0), SequenceVerdict::kStampOff);
  EXPECT_EQ(g.check(7, t_of(7) - 0.6 * kT, 0), SequenceVerdict::kStampOff);
  EXPECT_EQ(g.check(7, std::numeric_limits<double>::quiet_NaN(), 0), SequenceVerdict::kStampOff);
  EXPECT_EQ(g.check(7, t_of(7) + 0.4 * kT, 0), SequenceVerdict::kAccepted);
  EXPECT_EQ(g.stamps_off(), 3u);
}

TEST(SequenceGuard, ARestartedWriterStartsItsSequenceAfresh) {
  SequenceGuard g(lockstep_window());
  for (std::uint64_t k = 0; k < 5000; ++k) ASSERT_EQ(g.check(k, t_of(k), 0), SequenceVerdict::kAccepted);
  g.restart();
  EXPECT_EQ(g.restarts(), 1u);
  EXPECT_EQ(g.check(0, 0.0, 0), SequenceVerdict::kAccepted);
  EXPECT_EQ(g.check(1, t_of(1), 0), SequenceVerdict::kAccepted);
  EXPECT_EQ(g.check(4999, t_of(4999), 0), SequenceVerdict::kJump);  // the old newest is gone
}

TEST(SequenceGuard, AConsumerLeftBehindReAnchorsOnTheWritersCoherentSequence) {
  SequenceWindow w = lockstep_window();
  w.resync_samples = 3;
  SequenceGuard g(w);
  ASSERT_EQ(g.check(100, t_of(100), 0), SequenceVerdict::kAccepted);
  // The loop ran on without this consumer (its reader lost 500 samples).
  EXPECT_EQ(g.check(601, t_of(601), 0), SequenceVerdict::kJump);
  EXPECT_EQ(g.check(602, t_of(602), 0), SequenceVerdict::kJump);
  EXPECT_EQ(g.check(610, t_of(610), 0), SequenceVerdict::kAccepted);  // the third in a row
  EXPECT_EQ(g.resyncs(), 1u);
  EXPECT_EQ(g.check(611, t_of(611), 0), SequenceVerdict::kAccepted);
  EXPECT_EQ(g.jumps(), 2u);
}

TEST(SequenceGuard, WildNumbersWithoutACoherentSequenceNeverReAnchor) {
  SequenceWindow w = lockstep_window();
  w.resync_samples = 3;
  SequenceGuard g(w);
  ASSERT_EQ(g.check(100, t_of(100), 0), SequenceVerdict::kAccepted);
  for (std::uint64_t k = 101; k < 200; ++k) {
    // Every other sample a wild one, far from the one before it.
    EXPECT_EQ(g.check(5000 + 100 * k, t_of(5000 + 100 * k), 0), SequenceVerdict::kJump) << k;
    ASSERT_EQ(g.check(k, t_of(k), 0), SequenceVerdict::kAccepted) << k;
  }
  // The same wild number repeated is no sequence either, nor numbers past the run.
  for (int i = 0; i < 10; ++i) EXPECT_EQ(g.check(9000, t_of(9000), 0), SequenceVerdict::kJump);
  for (std::uint64_t k = 10'000; k < 10'010; ++k) {
    EXPECT_EQ(g.check(k, t_of(k), 0), SequenceVerdict::kJump) << k;
  }
  EXPECT_EQ(g.resyncs(), 0u);
}

TEST(SequenceGuard, TheDefaultWindowJudgesNothing) {
  SequenceGuard g;
  EXPECT_EQ(g.check(0, 0.0, 0), SequenceVerdict::kAccepted);
  EXPECT_EQ(g.check(kWild, -1.0, 0), SequenceVerdict::kAccepted);
}

}  // namespace
}  // namespace ehs::services
