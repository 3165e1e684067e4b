#include "services/topics/conversions.h"

#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>

#include "services/topics/command_source.h"

namespace ehs::services {
namespace {

TEST(Conversions, SensorSampleRoundTripsExactly) {
  plant::SensorSample s;
  s.seq = 1234;
  s.t = 1.234;
  s.x1 = 0.0123456789012345;
  s.x2 = -1e-7;
  s.p1 = 2.42e6;
  s.p2 = 3.54e6;
  const msg::SensorSample m = to_msg(s, 987654321);
  EXPECT_EQ(m.stamp().seq(), 1234u);
  EXPECT_EQ(m.stamp().origin_time_ns(), 987654321);
  EXPECT_EQ(m.stamp().publish_time_ns(), 987654321);
  const plant::SensorSample back = from_msg(m);
  EXPECT_EQ(back.seq, s.seq);
  EXPECT_EQ(back.t, s.t);
  EXPECT_EQ(back.x1, s.x1);
  EXPECT_EQ(back.x2, s.x2);
  EXPECT_EQ(back.p1, s.p1);
  EXPECT_EQ(back.p2, s.p2);
}

TEST(Conversions, AnswerKeepsSampleAndOriginAndSetsPublishTime) {
  msg::SampleStamp up;
  up.seq(7);
  up.sample_time_s(0.007);
  up.origin_time_ns(100);
  up.publish_time_ns(150);
  const msg::SampleStamp s = answer_stamp(up, 300);
  EXPECT_EQ(s.seq(), 7u);
  EXPECT_EQ(s.sample_time_s(), 0.007);
  EXPECT_EQ(s.origin_time_ns(), 100);
  EXPECT_EQ(s.publish_time_ns(), 300);
}

TEST(Conversions, FilteredStateTakesSeqAndTimeFromTheStamp) {
  control::FilteredState f;
  f.x1 = 1;
  f.x2 = 2;
  f.p1 = 3;
  f.p2 = 4;
  msg::SampleStamp st;
  st.seq(9);
  st.sample_time_s(0.009);
  const control::FilteredState back = from_msg(to_msg(f, st));
  EXPECT_EQ(back.seq, 9u);
  EXPECT_EQ(back.t, 0.009);
  EXPECT_EQ(back.x1, 1);
  EXPECT_EQ(back.p2, 4);
}

TEST(Conversions, ValveRequestCarriesTelemetryAndReference) {
  control::ControlOutput out;
  out.u_ma = 3.5;
  out.u_unsaturated_ma = 12.0;
  out.telemetry.z1 = 1e-6;
  out.telemetry.z3 = -4;
  out.telemetry.k3 = 2.3e-3;
  for (std::size_t i = 0; i < out.telemetry.theta.size(); ++i) {
    out.telemetry.theta[i] = static_cast<double>(i) + 0.5;
  }
  control::ReferenceSample ref;
  ref.xd = 0.05;
  ref.xd1 = 0.01;
  const msg::ValveRequest m = to_msg(out, ref, msg::LAW_NARC, msg::SampleStamp{});
  EXPECT_EQ(m.law(), static_cast<std::uint32_t>(msg::LAW_NARC));
  EXPECT_EQ(m.xd(), 0.05);
  EXPECT_EQ(m.xd1(), 0.01);
  const control::ControlOutput back = from_msg(m);
  EXPECT_EQ(back.u_ma, 3.5);
  EXPECT_EQ(back.u_unsaturated_ma, 12.0);
  EXPECT_EQ(back.telemetry.z1, 1e-6);
  EXPECT_EQ(back.telemetry.z3, -4);
  EXPECT_EQ(back.telemetry.k3, 2.3e-3);
  EXPECT_EQ(back.telemetry.theta, out.telemetry.theta);
}

TEST(Conversions, CommandIsLimitedOnlyWhenTheRequestWasChanged) {
  EXPECT_FALSE(make_command(2.0, 2.0, msg::COMMAND_FROM_REQUEST, {}).limited());
  EXPECT_TRUE(make_command(10.0, 12.0, msg::COMMAND_FROM_REQUEST, {}).limited());
  const msg::ValveCommand safe = make_command(0.0, 0.0, msg::COMMAND_SAFE_NULL, {});
  EXPECT_FALSE(safe.limited());
  EXPECT_EQ(safe.source(), static_cast<std::uint32_t>(msg::COMMAND_SAFE_NULL));
}

// The supervisor's five sources reach the wire one to one, and back.
TEST(CommandSource, EverySupervisorSourceHasItsOwnWireValue) {
  using supervisor::CommandSource;
  const CommandSource all[] = {CommandSource::kIdle, CommandSource::kRequest,
                               CommandSource::kHeldRequest, CommandSource::kSafeNull,
                               CommandSource::kPositionHold};
  std::set<std::uint32_t> seen;
  for (CommandSource s : all) {
    const auto wire = static_cast<std::uint32_t>(to_msg(s));
    EXPECT_TRUE(seen.insert(wire).second) << "two sources share " << wire;
    ASSERT_NE(supervisor::find_command_source(wire), nullptr);
    EXPECT_EQ(supervisor::find_command_source(wire)->source, s);
    EXPECT_EQ(command_source_name(wire), supervisor::to_string(s));
    EXPECT_EQ(is_safe_source(wire),
              s == CommandSource::kSafeNull || s == CommandSource::kPositionHold);
    EXPECT_EQ(is_request_source(wire),
              s == CommandSource::kRequest || s == CommandSource::kHeldRequest);
  }
  EXPECT_EQ(to_msg(CommandSource::kPositionHold), msg::COMMAND_POSITION_HOLD);
  EXPECT_EQ(supervisor::find_command_source(5), nullptr);
  EXPECT_EQ(command_source_name(5), "unknown source 5");
}

TEST(Conversions, NonFiniteSamplesAreRecognised) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  msg::SensorSample s;
  EXPECT_TRUE(is_finite(s));
  s.p2(nan);
  EXPECT_FALSE(is_finite(s));
  msg::FilteredState f;
  f.x2(-inf);
  EXPECT_FALSE(is_finite(f));
  msg::ValveRequest r;
  EXPECT_TRUE(is_finite(r));
  r.u_ma(inf);
  EXPECT_FALSE(is_finite(r));
  msg::ValveCommand c;
  c.stamp().sample_time_s(nan);
  EXPECT_FALSE(is_finite(c));
}

TEST(Conversions, LawNamesMapBothWays) {
  for (const char* name : {"pid", "drc", "narc"}) {
    const auto id = law_id(name);
    ASSERT_TRUE(id.has_value()) << name;
    EXPECT_EQ(law_name(*id), name);
  }
  EXPECT_FALSE(law_id("NARC").has_value());
  EXPECT_FALSE(law_id("").has_value());
}

}  // namespace
}  // namespace ehs::services
