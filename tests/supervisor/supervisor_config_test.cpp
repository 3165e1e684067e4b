// The supervisor's configuration: defaults that run, ranges checked by the
// loader, cross-field rules checked by the supervisor.

#include <gtest/gtest.h>

#include "config/config_error.h"
#include "config/config_loader.h"
#include "supervisor/supervisor.h"
#include "supervisor/supervisor_config_check.h"

namespace ehs::supervisor {
namespace {

config::SupervisorConfig parse(const std::string& text) {
  config::SupervisorConfig c;
  config::parse_text(text, "test.pbtxt", &c);
  return c;
}

std::string error_of(const config::SupervisorConfig& c) {
  try {
    Supervisor s(c, 10.0);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SupervisorConfig, DefaultsRun) {
  const config::SupervisorConfig c;
  EXPECT_NO_THROW(check_supervisor_config(c, "defaults"));
  Supervisor s(c, 10.0);
  EXPECT_EQ(s.mode(), Mode::kInit);
  EXPECT_EQ(s.state().active_law, "narc");
  // The soft limits sit inside the +-0.25 m end stops; the slew limit is off.
  EXPECT_LT(c.stroke().max_position_m(), 0.25);
  EXPECT_GT(c.stroke().min_position_m(), -0.25);
  EXPECT_FALSE(c.slew_rate().enabled());
}

TEST(SupervisorConfig, TextFileRangesAreCheckedByTheLoader) {
  const auto c = parse("safe_state: POSITION_HOLD\nstroke { max_position_m: 0.2 }\n");
  EXPECT_EQ(c.safe_state(), config::SupervisorConfig::POSITION_HOLD);
  EXPECT_EQ(c.stroke().max_position_m(), 0.2);
  try {
    parse("stroke {\n  braking_deceleration_m_per_s2: 0\n}\n");
    FAIL() << "accepted a zero braking deceleration";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.field(), "stroke.braking_deceleration_m_per_s2");
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("below the minimum"), std::string::npos) << e.what();
  }
}

TEST(SupervisorConfig, CrossFieldRulesAreChecked) {
  config::SupervisorConfig c;
  c.mutable_stroke()->set_min_position_m(0.1);
  c.mutable_stroke()->set_max_position_m(0.1);
  EXPECT_NE(error_of(c).find("stroke.min_position_m"), std::string::npos) << error_of(c);

  c = config::SupervisorConfig();
  c.mutable_miss_policy()->set_tolerated_misses(5);
  c.mutable_miss_policy()->set_escalate_after_misses(5);
  EXPECT_NE(error_of(c).find("must be greater than miss_policy.tolerated_misses = 5"),
            std::string::npos)
      << error_of(c);

  c = config::SupervisorConfig();
  c.set_initial_law("lqr");
  EXPECT_NE(error_of(c).find("initial_law': unknown control law 'lqr'"), std::string::npos)
      << error_of(c);
  c.add_law("pid");
  c.set_initial_law("narc");
  EXPECT_NE(error_of(c).find("'narc' is not one of the laws"), std::string::npos) << error_of(c);

  c = config::SupervisorConfig();
  c.add_law("pid");
  c.add_law("pid");
  c.set_initial_law("pid");
  EXPECT_NE(error_of(c).find("listed twice"), std::string::npos) << error_of(c);

  c = config::SupervisorConfig();
  c.add_law("");
  EXPECT_NE(error_of(c).find("law[0]': unknown control law ''"), std::string::npos) << error_of(c);

  c = config::SupervisorConfig();
  c.mutable_request()->set_max_age_s(-1.0);  // ranges are checked for programmatic configs too
  EXPECT_NE(error_of(c).find("request.max_age_s"), std::string::npos) << error_of(c);
}

TEST(SupervisorConfig, ABadCurrentLimitIsRefused) {
  EXPECT_THROW(Supervisor(config::SupervisorConfig(), 0.0), std::invalid_argument);
}

TEST(SupervisorConfig, AConfiguredLawListRestrictsSwitching) {
  config::SupervisorConfig c;
  c.add_law("pid");
  c.add_law("narc");
  Supervisor s(c, 10.0);
  EXPECT_THROW(s.force_running("drc"), std::invalid_argument);
  SupervisorInput in;
  plant::SensorSample m;
  in.measurement = m;
  in.command = ModeCommand{1, CommandKind::kSwitchLaw, "drc", {}};
  auto out = s.step(in);
  EXPECT_FALSE(out.ack->accepted);
  EXPECT_EQ(out.ack->reason, "cannot switch to 'drc': unknown law (known: pid, narc)");
  in.t = 0.001;
  in.command = ModeCommand{2, CommandKind::kSwitchLaw, "pid", {}};
  out = s.step(in);
  EXPECT_TRUE(out.ack->accepted);
  EXPECT_EQ(out.active_law, "pid");
}

}  // namespace
}  // namespace ehs::supervisor
