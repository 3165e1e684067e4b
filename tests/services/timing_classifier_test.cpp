#include "services/timing/timing_classifier.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace ehs::services {
namespace {

constexpr std::int64_t kUs = 1000;

TimingThresholds real_time() { return {500 * kUs, 1000 * kUs, true}; }

TEST(TimingClassifier, JudgesAgeAgainstBothThresholds) {
  TimingClassifier c(real_time());
  EXPECT_EQ(c.classify(0, 0, 100 * kUs), Arrival::kOnTime);
  EXPECT_EQ(c.classify(1, 0, 500 * kUs), Arrival::kOnTime);  // inclusive
  EXPECT_EQ(c.classify(2, 0, 501 * kUs), Arrival::kLate);
  EXPECT_EQ(c.classify(3, 0, 1000 * kUs), Arrival::kLate);
  EXPECT_EQ(c.classify(4, 0, 1001 * kUs), Arrival::kTooLate);
  const ArrivalCounts& n = c.counts();
  EXPECT_EQ(n.received, 5u);
  EXPECT_EQ(n.on_time, 2u);
  EXPECT_EQ(n.late, 2u);
  EXPECT_EQ(n.too_late, 1u);
  EXPECT_EQ(n.lost, 0u);
}

TEST(TimingClassifier, GapsCountAsLost) {
  TimingClassifier c(real_time());
  c.classify(10, 0, 0);  // first sample: no gap, wherever it starts
  c.classify(11, 0, 0);
  c.classify(15, 0, 0);  // 12, 13, 14 never came
  EXPECT_EQ(c.counts().lost, 3u);
  EXPECT_EQ(c.newest_seq(), 15u);
}

TEST(TimingClassifier, RepeatIsDuplicateAndOlderIsStaleAndNoLongerLost) {
  TimingClassifier c(real_time());
  c.classify(0, 0, 0);
  c.classify(2, 0, 0);
  EXPECT_EQ(c.counts().lost, 1u);
  EXPECT_EQ(c.classify(2, 0, 0), Arrival::kDuplicate);
  EXPECT_EQ(c.classify(1, 0, 0), Arrival::kStale);
  EXPECT_EQ(c.counts().lost, 0u);
  EXPECT_EQ(c.counts().duplicate, 1u);
  EXPECT_EQ(c.counts().too_late, 1u);
  EXPECT_EQ(c.newest_seq(), 2u);
}

TEST(TimingClassifier, LockstepNeverJudgesAge) {
  TimingClassifier c({0, 0, false});
  EXPECT_EQ(c.classify(0, 0, 5'000'000'000), Arrival::kOnTime);
  EXPECT_EQ(c.classify(0, 0, 5'000'000'000), Arrival::kDuplicate);
}

TEST(TimingClassifier, RejectsInconsistentThresholds) {
  EXPECT_THROW(TimingClassifier({0, 10, true}), std::invalid_argument);
  EXPECT_THROW(TimingClassifier({10, 5, true}), std::invalid_argument);
  EXPECT_NO_THROW(TimingClassifier({10, 10, true}));
}

}  // namespace
}  // namespace ehs::services
