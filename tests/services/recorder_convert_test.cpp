// The recorder's conversion unit and loop logic without DDS: every topic
// sample to its record and back with every field set, the enums, the plant
// time of control topics, and the node writing a readable recording.

#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "recording/record_kind.h"
#include "recording/record_writer.h"
#include "recording/recording.h"
#include "services/recorder/recorder_node.h"
#include "services/recorder/topic_records.h"

namespace ehs::services::recorder {
namespace {

msg::SampleStamp stamp(std::uint64_t seq) {
  msg::SampleStamp s;
  s.seq(seq);
  s.sample_time_s(0.001 * static_cast<double>(seq));
  s.origin_time_ns(1'700'000'000'000'000'000LL + static_cast<long long>(seq));
  s.publish_time_ns(1'700'000'000'000'500'000LL + static_cast<long long>(seq));
  return s;
}

void expect_stamp(const msg::SampleStamp& a, const msg::SampleStamp& b) {
  EXPECT_EQ(a.seq(), b.seq());
  EXPECT_EQ(a.sample_time_s(), b.sample_time_s());
  EXPECT_EQ(a.origin_time_ns(), b.origin_time_ns());
  EXPECT_EQ(a.publish_time_ns(), b.publish_time_ns());
}

msg::SensorSample sensor(std::uint64_t seq) {
  msg::SensorSample m;
  m.stamp(stamp(seq));
  m.x1(1.25e-3);
  m.x2(-2.5e-2);
  m.p1(3.1e6);
  m.p2(2.9e6);
  return m;
}

msg::ValveRequest request(std::uint64_t seq) {
  msg::ValveRequest m;
  m.stamp(stamp(seq));
  m.law(msg::LAW_DRC);
  m.u_ma(1.5);
  m.u_unsaturated_ma(2.5);
  m.xd(0.01);
  m.xd1(0.02);
  m.z1(-1e-5);
  m.z2(-2e-4);
  m.z3(3e-1);
  m.dhat(-4.5);
  m.k3(6.5e-3);
  m.xb3dot_hat(7.5);
  for (std::size_t i = 0; i < 9; ++i) m.theta()[i] = 10.0 + static_cast<double>(i);
  return m;
}

msg::ValveCommand command(std::uint64_t seq, bool safe) {
  msg::ValveCommand m;
  m.stamp(stamp(seq));
  m.u_ma(1.25);
  m.requested_u_ma(1.5);
  m.limited(true);
  m.source(safe ? msg::COMMAND_SAFE_STATE : msg::COMMAND_FROM_REQUEST);
  return m;
}

msg::SupervisorStatus status(msg::SupervisorMode mode) {
  msg::SupervisorStatus m;
  m.publish_time_ns(123456789);
  m.mode(mode);
  m.active_law(msg::LAW_NARC);
  m.safe_state(true);
  m.last_sample_seq(42);
  m.last_sample_time_s(0.042);
  m.commands_forwarded(40);
  m.commands_limited(3);
  m.safe_commands(2);
  m.fault_reason("valve request missing for 3 samples at t = 0.042 s");
  m.mode_reason("controller lost at t=0.042 s");
  m.reset_estimates(true);
  m.law_switches(101);
  m.consecutive_misses(102);
  m.missed_requests(103);
  m.held_commands(104);
  m.rejected_non_finite(105);
  m.rejected_out_of_range(106);
  m.rejected_other(107);
  m.stroke_limited(108);
  m.pressure_limited(109);
  m.commands_accepted(110);
  m.commands_rejected(111);
  m.faults_latched(112);
  m.fault_history("t=0.042 s controller lost\n");
  return m;
}

TEST(RecorderConvert, SensorAndFilteredRoundTripWithTheirStamp) {
  const msg::SensorSample m = sensor(7);
  const recording::SensorSample r = to_record(m);
  EXPECT_EQ(r.seq(), 7u);
  EXPECT_EQ(r.t(), 0.007);
  EXPECT_EQ(r.origin_time_ns(), m.stamp().origin_time_ns());
  EXPECT_EQ(r.publish_time_ns(), m.stamp().publish_time_ns());
  const msg::SensorSample back = to_msg(r);
  expect_stamp(back.stamp(), m.stamp());
  EXPECT_EQ(back.x1(), m.x1());
  EXPECT_EQ(back.x2(), m.x2());
  EXPECT_EQ(back.p1(), m.p1());
  EXPECT_EQ(back.p2(), m.p2());

  msg::FilteredState f;
  f.stamp(stamp(9));
  f.x1(1.0);
  f.x2(2.0);
  f.p1(3.0);
  f.p2(4.0);
  const msg::FilteredState fb = to_msg(to_record(f));
  expect_stamp(fb.stamp(), f.stamp());
  EXPECT_EQ(fb.x1(), 1.0);
  EXPECT_EQ(fb.x2(), 2.0);
  EXPECT_EQ(fb.p1(), 3.0);
  EXPECT_EQ(fb.p2(), 4.0);
}

TEST(RecorderConvert, RequestRoundTripsEveryFieldAndNamesTheLaw) {
  const msg::ValveRequest m = request(11);
  const recording::ValveRequest r = to_record(m);
  EXPECT_EQ(r.law(), "drc");
  EXPECT_EQ(r.theta_size(), 9);
  EXPECT_FALSE(r.has_xd2()) << "not on the DDS topic: absent, not 0";
  const msg::ValveRequest b = to_msg(r);
  expect_stamp(b.stamp(), m.stamp());
  EXPECT_EQ(b.law(), m.law());
  EXPECT_EQ(b.u_ma(), m.u_ma());
  EXPECT_EQ(b.u_unsaturated_ma(), m.u_unsaturated_ma());
  EXPECT_EQ(b.xd(), m.xd());
  EXPECT_EQ(b.xd1(), m.xd1());
  EXPECT_EQ(b.z1(), m.z1());
  EXPECT_EQ(b.z2(), m.z2());
  EXPECT_EQ(b.z3(), m.z3());
  EXPECT_EQ(b.dhat(), m.dhat());
  EXPECT_EQ(b.k3(), m.k3());
  EXPECT_EQ(b.xb3dot_hat(), m.xb3dot_hat());
  EXPECT_EQ(b.theta(), m.theta());
}

TEST(RecorderConvert, BadLawIdOrEstimateCountIsAnErrorNotAGuess) {
  msg::ValveRequest m = request(1);
  m.law(7);
  EXPECT_THROW(to_record(m), std::invalid_argument);
  recording::ValveRequest r = to_record(request(1));
  r.mutable_theta()->RemoveLast();
  EXPECT_THROW(to_msg(r), std::invalid_argument);
  r = to_record(request(1));
  r.set_law("lqr");
  EXPECT_THROW(to_msg(r), std::invalid_argument);
}

TEST(RecorderConvert, CommandTakesTheModeFromTheCallerAndTheSafeStateFromItsSource) {
  const recording::ValveCommand r = to_record(command(5, true), msg::MODE_HOLD);
  EXPECT_EQ(r.mode(), recording::MODE_HOLD);
  EXPECT_TRUE(r.safe_state());
  EXPECT_EQ(r.t(), 0.005);
  EXPECT_FALSE(to_record(command(5, false), msg::MODE_RUNNING).safe_state());
  const msg::ValveCommand b = to_msg(r);
  expect_stamp(b.stamp(), stamp(5));
  EXPECT_EQ(b.u_ma(), 1.25);
  EXPECT_EQ(b.requested_u_ma(), 1.5);
  EXPECT_TRUE(b.limited());
  EXPECT_EQ(b.source(), static_cast<std::uint32_t>(msg::COMMAND_SAFE_STATE));
}

TEST(RecorderConvert, StatusUsesItsOwnSampleStampAndRoundTrips) {
  const msg::SupervisorStatus m = status(msg::MODE_FAULT);
  const recording::SupervisorStatus r = to_record(m);
  EXPECT_EQ(r.seq(), 42u);
  EXPECT_EQ(r.t(), 0.042);
  EXPECT_EQ(r.mode(), recording::MODE_FAULT);
  EXPECT_EQ(r.active_law(), "narc");
  const msg::SupervisorStatus b = to_msg(r);
  EXPECT_EQ(b.publish_time_ns(), m.publish_time_ns());
  EXPECT_EQ(b.mode(), m.mode());
  EXPECT_EQ(b.active_law(), m.active_law());
  EXPECT_EQ(b.safe_state(), m.safe_state());
  EXPECT_EQ(b.last_sample_seq(), m.last_sample_seq());
  EXPECT_EQ(b.last_sample_time_s(), m.last_sample_time_s());
  EXPECT_EQ(b.commands_forwarded(), m.commands_forwarded());
  EXPECT_EQ(b.commands_limited(), m.commands_limited());
  EXPECT_EQ(b.safe_commands(), m.safe_commands());
  EXPECT_EQ(b.fault_reason().to_string(), m.fault_reason().to_string());
  // The mode machine's view (issue 4) is recorded too, field for field.
  EXPECT_EQ(b.mode_reason().to_string(), m.mode_reason().to_string());
  EXPECT_EQ(b.reset_estimates(), m.reset_estimates());
  EXPECT_EQ(b.law_switches(), m.law_switches());
  EXPECT_EQ(b.consecutive_misses(), m.consecutive_misses());
  EXPECT_EQ(b.missed_requests(), m.missed_requests());
  EXPECT_EQ(b.held_commands(), m.held_commands());
  EXPECT_EQ(b.rejected_non_finite(), m.rejected_non_finite());
  EXPECT_EQ(b.rejected_out_of_range(), m.rejected_out_of_range());
  EXPECT_EQ(b.rejected_other(), m.rejected_other());
  EXPECT_EQ(b.stroke_limited(), m.stroke_limited());
  EXPECT_EQ(b.pressure_limited(), m.pressure_limited());
  EXPECT_EQ(b.commands_accepted(), m.commands_accepted());
  EXPECT_EQ(b.commands_rejected(), m.commands_rejected());
  EXPECT_EQ(b.faults_latched(), m.faults_latched());
  EXPECT_EQ(b.fault_history().to_string(), m.fault_history().to_string());
  EXPECT_EQ(r.faults_latched(), 112u);
}

TEST(RecorderConvert, ControlTopicsGetThePlantTimeTheCallerPasses) {
  msg::ModeCommand c;
  c.request_id(99);
  c.client("ehsctl@bench");
  c.command(msg::MODE_CMD_SWITCH_LAW);
  c.law(msg::LAW_PID);
  c.publish_time_ns(555);
  c.reset_estimates(true);
  const recording::ModeCommand rc = to_record(c, 1.5);
  EXPECT_EQ(rc.t(), 1.5);
  EXPECT_EQ(rc.command(), recording::CMD_SWITCH_LAW);
  EXPECT_EQ(rc.law(), "pid");
  const msg::ModeCommand cb = to_msg(rc);
  EXPECT_EQ(cb.request_id(), 99u);
  EXPECT_EQ(cb.client().to_string(), "ehsctl@bench");
  EXPECT_EQ(cb.command(), msg::MODE_CMD_SWITCH_LAW);
  EXPECT_EQ(cb.law(), msg::LAW_PID);
  EXPECT_EQ(cb.publish_time_ns(), 555);
  EXPECT_TRUE(cb.reset_estimates());

  msg::ModeAck a;
  a.request_id(99);
  a.client("ehsctl@bench");
  a.accepted(false);
  a.reason("switch refused in FAULT: reset first");
  a.mode_after(msg::MODE_FAULT);
  a.publish_time_ns(556);
  const recording::ModeAck ra = to_record(a, 1.75);
  EXPECT_EQ(ra.t(), 1.75);
  const msg::ModeAck ab = to_msg(ra);
  EXPECT_EQ(ab.request_id(), 99u);
  EXPECT_EQ(ab.client().to_string(), "ehsctl@bench");
  EXPECT_FALSE(ab.accepted());
  EXPECT_EQ(ab.reason().to_string(), "switch refused in FAULT: reset first");
  EXPECT_EQ(ab.mode_after(), msg::MODE_FAULT);
  EXPECT_EQ(ab.publish_time_ns(), 556);

  msg::TimingStats t;
  t.service("ehs-filter");
  t.topic("ehs/sensor_sample");
  t.publish_time_ns(777);
  t.final_report(true);
  t.received(1);
  t.on_time(2);
  t.late(3);
  t.too_late(4);
  t.lost(5);
  t.duplicate(6);
  t.watchdog_misses(8);
  t.deadline_misses(9);
  t.liveliness_lost(10);
  t.overruns(11);
  t.latency_p50_us(12.5);
  t.latency_p99_us(13.5);
  t.latency_p999_us(14.5);
  t.latency_max_us(15.5);
  t.rejected(16);
  const recording::TimingStats rt = to_record(t, 2.0);
  EXPECT_EQ(rt.t(), 2.0);
  const msg::TimingStats tb = to_msg(rt);
  EXPECT_EQ(tb.service().to_string(), "ehs-filter");
  EXPECT_EQ(tb.topic().to_string(), "ehs/sensor_sample");
  EXPECT_EQ(tb.publish_time_ns(), 777);
  EXPECT_TRUE(tb.final_report());
  EXPECT_EQ(tb.received(), 1u);
  EXPECT_EQ(tb.on_time(), 2u);
  EXPECT_EQ(tb.late(), 3u);
  EXPECT_EQ(tb.too_late(), 4u);
  EXPECT_EQ(tb.lost(), 5u);
  EXPECT_EQ(tb.duplicate(), 6u);
  EXPECT_EQ(tb.watchdog_misses(), 8u);
  EXPECT_EQ(tb.deadline_misses(), 9u);
  EXPECT_EQ(tb.liveliness_lost(), 10u);
  EXPECT_EQ(tb.overruns(), 11u);
  EXPECT_EQ(tb.latency_p50_us(), 12.5);
  EXPECT_EQ(tb.latency_p99_us(), 13.5);
  EXPECT_EQ(tb.latency_p999_us(), 14.5);
  EXPECT_EQ(tb.rejected(), 16u);
  EXPECT_EQ(tb.latency_max_us(), 15.5);

  msg::ServiceState s;
  s.service("ehs-plant");
  s.pid(4242);
  s.state(msg::LIFECYCLE_FAILED);
  s.detail("no ehs/valve_command for sample 0 within 10 s");
  s.publish_time_ns(888);
  const recording::ServiceState rs = to_record(s, 0.25);
  EXPECT_EQ(rs.t(), 0.25);
  EXPECT_EQ(rs.state(), recording::LIFECYCLE_FAILED);
  const msg::ServiceState sb = to_msg(rs);
  EXPECT_EQ(sb.service().to_string(), "ehs-plant");
  EXPECT_EQ(sb.pid(), 4242);
  EXPECT_EQ(sb.state(), msg::LIFECYCLE_FAILED);
  EXPECT_EQ(sb.detail().to_string(), "no ehs/valve_command for sample 0 within 10 s");
  EXPECT_EQ(sb.publish_time_ns(), 888);
}

TEST(RecorderConvert, EveryModeMapsToTheSameNumberBothWays) {
  for (int v = 0; v <= static_cast<int>(msg::MODE_ESTOP); ++v) {
    const auto mode = static_cast<msg::SupervisorMode>(v);
    EXPECT_EQ(static_cast<int>(to_record(status(mode)).mode()), v);
    EXPECT_EQ(to_msg(to_record(status(mode))).mode(), mode);
  }
}

std::string temp_file(const char* name) {
  return ::testing::TempDir() + name + std::to_string(getpid()) + ".ehsrec";
}

TEST(RecorderNode, WritesEveryTopicInArrivalOrderWithTheNewestPlantTime) {
  const std::string path = temp_file("recorder_node_");
  {
    recording::Header h;
    h.set_source(recording::EHS_RIG);
    recording::RecordWriter w(path, h);
    RecorderNode node(w);
    msg::ModeCommand c;
    c.command(msg::MODE_CMD_HOLD);
    node.on_mode_command(c);  // before any sample: t = 0
    node.on_sensor(sensor(3));
    node.on_status(status(msg::MODE_HOLD));  // t = 0.042, mode HOLD from now on
    node.on_command(command(3, false));
    node.on_request(request(3));
    msg::ServiceState s;
    s.service("ehs-plant");
    node.on_service_state(s);
    msg::ValveRequest bad = request(4);
    bad.law(9);
    node.on_request(bad);  // counted, never thrown into DDS
    EXPECT_EQ(node.counts().records, 6u);
    EXPECT_EQ(node.counts().failed, 1u);
    EXPECT_NE(node.first_error().find("control law id 9"), std::string::npos) << node.first_error();
    EXPECT_EQ(node.newest_sample_time_s(), 0.042);
    node.close();
    node.on_sensor(sensor(5));  // after close: ignored
    EXPECT_EQ(node.counts().records, 6u);
  }
  const recording::Recording rec = recording::read_recording(path);
  std::remove(path.c_str());
  EXPECT_TRUE(rec.warning.empty()) << rec.warning;
  ASSERT_EQ(rec.records.size(), 6u);
  const char* kinds[] = {"mode_command", "sensor", "status", "command", "request", "service_state"};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(recording::kind_name(rec.records[i]), kinds[i]);
  EXPECT_EQ(rec.records[0].mode_command().t(), 0.0);
  EXPECT_EQ(rec.records[3].command().mode(), recording::MODE_HOLD);
  EXPECT_EQ(rec.records[5].service_state().t(), 0.042);
}

}  // namespace
}  // namespace ehs::services::recorder
