// ehs-supervisor's loop logic (SupervisorNode) on the in-memory bus with the
// other three nodes: operated mode commands and their acks, limits reached by
// a bad reference or a low pressure limit, rejected requests, faults that
// latch until reset, re-arming, and a bumpless law switch while RUNNING.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "services/nodes/controller_node.h"
#include "services/nodes/filter_node.h"
#include "services/nodes/loop_settings.h"
#include "services/nodes/plant_node.h"
#include "services/nodes/supervisor_node.h"
#include "services/pubsub/in_memory_bus.h"
#include "services/topics/command_source.h"
#include "services/topics/topic_names.h"
#include "node_test_support.h"

namespace ehs::services {
namespace {

config::Scenario scenario(double duration_s) {
  return testing_support::stable_condition1(duration_s);
}

// The four nodes on one bus, the controller following the supervisor's status.
struct Rig : testing_support::LoopNodes {
  Rig(const config::Scenario& s, SupervisorStart start, const char* law)
      : LoopNodes(s, config::RigConfig(), law, start) {
    bus.subscribe<msg::SensorSample>(topics::kSensorSample,
                                     [this](const msg::SensorSample& m, std::int64_t now) {
                                       filter.on_sensor(m, now);
                                     });
    bus.subscribe<msg::SensorSample>(topics::kSensorSample,
                                     [this](const msg::SensorSample& m, std::int64_t now) {
                                       supervisor.on_sensor(m, now);
                                     });
    bus.subscribe<msg::FilteredState>(topics::kFilteredState,
                                      [this](const msg::FilteredState& m, std::int64_t now) {
                                        controller.on_filtered(m, now);
                                      });
    bus.subscribe<msg::ValveRequest>(topics::kValveRequest,
                                     [this](const msg::ValveRequest& m, std::int64_t now) {
                                       msg::ValveRequest r = m;
                                       if (corrupt) r.u_ma(*corrupt);
                                       supervisor.on_request(r, now);
                                     });
    bus.subscribe<msg::ValveCommand>(topics::kValveCommand,
                                     [this](const msg::ValveCommand& m, std::int64_t now) {
                                       commands.push_back(m);
                                       plant.on_command(m, now);
                                     });
    bus.subscribe<msg::SupervisorStatus>(topics::kSupervisorStatus,
                                         [this](const msg::SupervisorStatus& m, std::int64_t now) {
                                           status = m;
                                           controller.on_status(m, now);
                                         });
    bus.subscribe<msg::ModeAck>(topics::kModeAck,
                                [this](const msg::ModeAck& m, std::int64_t) { acks.push_back(m); });
    plant.start(0);
  }

  // Runs until the plant reaches sample k (or finishes).
  void run_to(std::uint64_t k) {
    while (!plant.finished() && plant.current_sample() < k) {
      if (bus.pump(1) == 0) break;
    }
  }

  msg::ModeAck command(msg::ModeCommandKind kind, msg::ControlLawId law = msg::LAW_NARC,
                       bool reset_estimates = false) {
    msg::ModeCommand c;
    c.request_id(++next_id);
    c.client("test");
    c.command(kind);
    c.law(law);
    c.reset_estimates(reset_estimates);
    const std::size_t before = acks.size();
    supervisor.on_command(c, 0);
    // Handled by the next step: let a few samples pass.
    for (int i = 0; i < 50 && acks.size() == before; ++i) bus.pump(1);
    EXPECT_EQ(acks.size(), before + 1) << "no ack for command " << kind;
    return acks.empty() ? msg::ModeAck() : acks.back();
  }

  std::vector<msg::ValveCommand> commands;
  std::vector<msg::ModeAck> acks;
  std::optional<msg::SupervisorStatus> status;
  std::optional<double> corrupt;  // replaces every request's u_ma
  std::uint64_t next_id = 0;
};

std::string reason(const msg::ModeAck& a) { return a.reason().to_string(); }

TEST(SupervisorNode, OperatedModeNeedsArmAndStartAndAcknowledgesEveryCommand) {
  Rig rig(scenario(60.0), SupervisorStart::kOperated, "narc");
  rig.run_to(100);
  EXPECT_EQ(rig.supervisor.mode(), supervisor::Mode::kStandby);
  // Idle: the plant steps with the valve null.
  EXPECT_EQ(rig.commands.back().u_ma(), 0.0);
  const msg::ModeAck start = rig.command(msg::MODE_CMD_START);
  EXPECT_FALSE(start.accepted());
  EXPECT_NE(reason(start).find("arm first"), std::string::npos) << reason(start);
  EXPECT_EQ(start.client().to_string(), "test");
  EXPECT_TRUE(rig.command(msg::MODE_CMD_ARM).accepted());
  EXPECT_TRUE(rig.command(msg::MODE_CMD_START).accepted());
  EXPECT_EQ(rig.supervisor.mode(), supervisor::Mode::kRunning);
  rig.run_to(3000);
  EXPECT_FALSE(rig.supervisor.safe_state());
  EXPECT_EQ(rig.commands.back().source(), static_cast<std::uint32_t>(msg::COMMAND_FROM_REQUEST));
  EXPECT_NE(rig.commands.back().u_ma(), 0.0);
  // Every ack names its request and says what the mode is now.
  for (std::size_t i = 0; i < rig.acks.size(); ++i) EXPECT_EQ(rig.acks[i].request_id(), i + 1);
  EXPECT_EQ(rig.acks.back().mode_after(), msg::MODE_RUNNING);
}

TEST(SupervisorNode, EstopLatchesUntilResetAndReArmResumesTracking) {
  Rig rig(scenario(60.0), SupervisorStart::kAutoRun, "narc");
  rig.run_to(2000);
  ASSERT_EQ(rig.supervisor.mode(), supervisor::Mode::kRunning);
  EXPECT_TRUE(rig.command(msg::MODE_CMD_ESTOP).accepted());
  rig.run_to(2500);
  EXPECT_TRUE(rig.supervisor.safe_state());
  EXPECT_EQ(rig.commands.back().u_ma(), 0.0);
  const msg::ModeAck start = rig.command(msg::MODE_CMD_START);
  EXPECT_FALSE(start.accepted());
  EXPECT_NE(reason(start).find("reset first"), std::string::npos) << reason(start);
  EXPECT_FALSE(rig.command(msg::MODE_CMD_ARM).accepted());  // still latched
  rig.run_to(3000);
  EXPECT_EQ(rig.supervisor.mode(), supervisor::Mode::kEstop);
  ASSERT_TRUE(rig.status);
  EXPECT_NE(rig.status->fault_history().to_string().find("emergency stop"), std::string::npos);
  EXPECT_TRUE(rig.command(msg::MODE_CMD_RESET).accepted());
  EXPECT_EQ(rig.supervisor.mode(), supervisor::Mode::kStandby);
  EXPECT_TRUE(rig.command(msg::MODE_CMD_ARM).accepted());
  EXPECT_TRUE(rig.command(msg::MODE_CMD_START).accepted());
  // Tracking resumes: after a few seconds the error is back to a few mm.
  rig.run_to(9000);
  EXPECT_EQ(rig.supervisor.mode(), supervisor::Mode::kRunning);
  const auto trace = rig.controller.take_trace();
  double worst = 0.0;
  for (const auto& row : trace) {
    if (row.k >= 8000) worst = std::max(worst, std::fabs(row.output.telemetry.z1));
  }
  EXPECT_LT(worst, 0.005);
}

TEST(SupervisorNode, HoldIsSafeButNotLatched) {
  Rig rig(scenario(60.0), SupervisorStart::kAutoRun, "narc");
  rig.run_to(1000);
  EXPECT_TRUE(rig.command(msg::MODE_CMD_HOLD).accepted());
  rig.run_to(1200);
  EXPECT_TRUE(rig.supervisor.safe_state());
  EXPECT_EQ(rig.commands.back().source(), static_cast<std::uint32_t>(msg::COMMAND_SAFE_NULL));
  EXPECT_TRUE(rig.command(msg::MODE_CMD_START).accepted());
  rig.run_to(1300);
  EXPECT_FALSE(rig.supervisor.safe_state());
  EXPECT_TRUE(rig.command(msg::MODE_CMD_STOP).accepted());
  EXPECT_EQ(rig.supervisor.mode(), supervisor::Mode::kStandby);
}

// The wire names each of the supervisor's sources: running, the controller's
// request; in HOLD with the position-hold safe state, the fallback's current
// (it was labelled "valve to null" when the wire had two sources).
TEST(SupervisorNode, CommandsCarryTheSupervisorsOwnSource) {
  config::Scenario s = scenario(60.0);
  s.mutable_supervisor()->set_safe_state(config::SupervisorConfig::POSITION_HOLD);
  Rig rig(s, SupervisorStart::kAutoRun, "narc");
  rig.run_to(1000);
  EXPECT_EQ(rig.commands.back().source(), static_cast<std::uint32_t>(msg::COMMAND_FROM_REQUEST));
  EXPECT_TRUE(rig.command(msg::MODE_CMD_HOLD).accepted());
  rig.run_to(1200);
  EXPECT_TRUE(rig.supervisor.safe_state());
  EXPECT_EQ(rig.commands.back().source(), static_cast<std::uint32_t>(msg::COMMAND_POSITION_HOLD));
  EXPECT_TRUE(is_safe_source(rig.commands.back().source()));
}

TEST(SupervisorNode, NonFiniteRequestsAreRejectedCountedAndEndInAFault) {
  Rig rig(scenario(10.0), SupervisorStart::kAutoRun, "narc");
  rig.run_to(1000);
  rig.corrupt = std::numeric_limits<double>::quiet_NaN();
  rig.run_to(1100);
  for (const auto& c : rig.commands) ASSERT_TRUE(std::isfinite(c.u_ma()));
  EXPECT_EQ(rig.supervisor.mode(), supervisor::Mode::kFault);
  ASSERT_TRUE(rig.status);
  EXPECT_GE(rig.status->rejected_non_finite(), 20u);
  EXPECT_NE(rig.supervisor.fault_reason().find("non-finite"), std::string::npos)
      << rig.supervisor.fault_reason();
  EXPECT_EQ(rig.commands.back().u_ma(), 0.0);
  EXPECT_GT(rig.supervisor.request_stats(0, false).rejected(), 0u);
}

TEST(SupervisorNode, OutOfRangeRequestsAreRejectedAndCounted) {
  Rig rig(scenario(10.0), SupervisorStart::kAutoRun, "narc");
  rig.run_to(1000);
  rig.corrupt = 40.0;  // 4 x the 10 mA limit: a broken sender
  rig.run_to(1100);
  rig.supervisor.publish_status(0);
  rig.bus.pump();
  ASSERT_TRUE(rig.status);
  EXPECT_GE(rig.status->rejected_out_of_range(), 20u);
  EXPECT_EQ(rig.supervisor.mode(), supervisor::Mode::kFault);
  for (const auto& c : rig.commands) ASSERT_LE(std::fabs(c.u_ma()), 10.0);
}

TEST(SupervisorNode, ABadReferenceStopsThePistonInsideTheStroke) {
  config::Scenario s = scenario(6.0);
  s.mutable_reference()->mutable_sine()->set_amplitude_m(0.3);  // past the 0.25 m end stops
  Rig rig(s, SupervisorStart::kAutoRun, "narc");
  rig.run_to(6000);
  ASSERT_TRUE(rig.plant.finished());
  const auto trace = rig.plant.take_trace();
  double max_x = 0.0;
  for (const auto& row : trace) max_x = std::max(max_x, std::fabs(row.truth.x1));
  const double soft = s.supervisor().stroke().max_position_m();
  EXPECT_GT(max_x, soft - 0.01);  // it did go there
  EXPECT_LT(max_x, soft + 0.005) << "the piston ran past the soft stroke limit";
  EXPECT_LT(max_x, 0.25);
  rig.supervisor.publish_status(0);
  rig.bus.pump();
  EXPECT_GT(rig.status->stroke_limited(), 0u);
}

TEST(SupervisorNode, PressureLimitForbidsPushingFurther) {
  config::Scenario s = scenario(4.0);
  const double limit = 3.0e6;  // below what the nominal run reaches in chamber 2
  s.mutable_supervisor()->mutable_pressure()->set_max_pressure_pa(limit);
  Rig rig(s, SupervisorStart::kAutoRun, "narc");
  rig.run_to(4000);
  const auto trace = rig.plant.take_trace();
  rig.supervisor.publish_status(0);
  rig.bus.pump();
  ASSERT_TRUE(rig.status);
  EXPECT_GT(rig.status->pressure_limited(), 0u);
  // Over pressure in chamber 2 forbids u < 0 (model doc eq. 3), in chamber 1 u > 0.
  for (const auto& row : trace) {
    if (row.sensor.p2 >= limit) {
      EXPECT_GE(row.u_applied_ma, 0.0) << row.k;
    }
    if (row.sensor.p1 >= limit) {
      EXPECT_LE(row.u_applied_ma, 0.0) << row.k;
    }
  }
}

TEST(SupervisorNode, SwitchingLawsWhileRunningIsBumplessAndTrackingStaysBounded) {
  for (const bool reset : {false, true}) {
    SCOPED_TRACE(reset ? "reset estimates" : "keep estimates");
    Rig rig(scenario(8.0), SupervisorStart::kAutoRun, "pid");
    rig.run_to(3000);
    const msg::ModeAck a = rig.command(msg::MODE_CMD_SWITCH_LAW, msg::LAW_NARC, reset);
    ASSERT_TRUE(a.accepted()) << reason(a);
    rig.run_to(8000);
    EXPECT_EQ(rig.controller.active_law(), "narc");
    ASSERT_TRUE(rig.status);
    EXPECT_EQ(rig.status->active_law(), msg::LAW_NARC);
    EXPECT_EQ(rig.status->law_switches(), 1u);
    const auto trace = rig.controller.take_trace();
    double max_jump = 0.0;
    double worst = 0.0;
    for (std::size_t i = 2500; i < trace.size(); ++i) {
      max_jump = std::max(max_jump, std::fabs(trace[i].output.u_ma - trace[i - 1].output.u_ma));
      worst = std::max(worst, std::fabs(trace[i].output.telemetry.z1));
    }
    EXPECT_LT(max_jump, 0.5) << "u jumped at the switch";
    EXPECT_LT(worst, 0.005) << "tracking error after the switch";
  }
}

TEST(SupervisorNode, UnknownCommandKindIsRejectedWithAReason) {
  Rig rig(scenario(2.0), SupervisorStart::kAutoRun, "narc");
  rig.run_to(10);
  msg::ModeCommand c;
  c.request_id(77);
  c.command(static_cast<msg::ModeCommandKind>(42));
  rig.supervisor.on_command(c, 0);
  rig.bus.pump();
  ASSERT_FALSE(rig.acks.empty());
  EXPECT_FALSE(rig.acks.back().accepted());
  EXPECT_EQ(rig.acks.back().request_id(), 77u);
  EXPECT_NE(reason(rig.acks.back()).find("unknown command"), std::string::npos);
}

}  // namespace
}  // namespace ehs::services

namespace ehs::services {
namespace {

// Auto-run before the first request: a command waits (poll does not step it),
// so the supervisor is still in INIT when the controller's first request
// forces it RUNNING, and the command is answered then.
TEST(SupervisorNode, AutoRunCommandBeforeTheFirstRequestWaitsForIt) {
  const config::Scenario s = scenario(1.0);
  const LoopSettings settings = make_loop_settings(s, config::RigConfig());
  InMemoryBus bus;
  std::vector<msg::ModeAck> acks;
  bus.subscribe<msg::ModeAck>(topics::kModeAck,
                              [&](const msg::ModeAck& a, std::int64_t) { acks.push_back(a); });
  SupervisorNode sup(s, settings, bus.publisher<msg::ValveCommand>(topics::kValveCommand),
                     bus.publisher<msg::SupervisorStatus>(topics::kSupervisorStatus),
                     SupervisorStart::kAutoRun, &bus.publisher<msg::ModeAck>(topics::kModeAck));
  msg::SensorSample m;
  m.p1(2e6);
  m.p2(2e6);
  sup.on_sensor(m, 0);
  msg::ModeCommand c;
  c.request_id(5);
  c.command(msg::MODE_CMD_HOLD);
  sup.on_command(c, 0);
  sup.poll(1'000'000'000);
  bus.pump();
  EXPECT_TRUE(acks.empty());
  EXPECT_EQ(sup.mode(), supervisor::Mode::kInit);
  msg::ValveRequest r;
  r.law(msg::LAW_PID);
  sup.on_request(r, 0);
  bus.pump();
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_TRUE(acks[0].accepted());
  EXPECT_EQ(sup.mode(), supervisor::Mode::kHold);
}

}  // namespace
}  // namespace ehs::services
