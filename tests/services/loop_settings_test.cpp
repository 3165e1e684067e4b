// LoopSettings: the lockstep housekeeping poll follows the intervals it serves.
#include "services/nodes/loop_settings.h"

#include <gtest/gtest.h>

#include "config/config_loader.h"

namespace ehs::services {
namespace {

config::Scenario nominal() {
  return config::load_scenario(config::resolve_config_path("condition1_nominal.pbtxt"));
}

TEST(LoopSettings, LockstepPollsTenTimesPerReSendInterval) {
  const LoopSettings s = make_loop_settings(nominal(), config::RigConfig());
  // Defaults: re-send 20 ms, stall timeout 0.5 s.
  EXPECT_EQ(s.resend_ns, 20'000'000);
  EXPECT_EQ(s.lockstep_poll_ns, 2'000'000);
}

TEST(LoopSettings, LockstepPollFollowsTheShorterOfReSendAndStallTimeout) {
  config::RigConfig rig;
  rig.mutable_timing()->set_lockstep_stall_timeout_s(0.005);
  EXPECT_EQ(make_loop_settings(nominal(), rig).lockstep_poll_ns, 500'000);
}

TEST(LoopSettings, LockstepPollIsNeverLongerThanATenthOfTheStatusPeriod) {
  config::RigConfig rig;
  rig.mutable_timing()->set_lockstep_resend_s(60);
  rig.mutable_timing()->set_lockstep_stall_timeout_s(3600);
  EXPECT_EQ(make_loop_settings(nominal(), rig).lockstep_poll_ns, kLockstepPollCeilingNs);
  EXPECT_EQ(kLockstepPollCeilingNs, 10'000'000);
}

}  // namespace
}  // namespace ehs::services
