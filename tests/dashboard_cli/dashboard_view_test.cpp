// ehsctl's text and JSON: what a person and a script read.
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "controller/model_coefficients.h"
#include "dashboard_cli/dashboard_view.h"

namespace ehs::dashboard {
namespace {

msg::SupervisorStatus faulted() {
  msg::SupervisorStatus s;
  s.mode(msg::MODE_FAULT);
  s.active_law(msg::LAW_DRC);
  s.safe_state(true);
  s.fault_reason("controller lost at t=1.234 s");
  s.fault_history("t=1.234 s: controller lost at t=1.234 s\n");
  s.faults_latched(1);
  s.rejected_non_finite(3);
  return s;
}

TEST(DashboardView, StatusSaysModeLawAndFault) {
  const std::string t = status_text(faulted());
  EXPECT_NE(t.find("FAULT (valve safe)"), std::string::npos) << t;
  EXPECT_NE(t.find("drc"), std::string::npos);
  EXPECT_NE(t.find("controller lost at t=1.234 s"), std::string::npos);
  EXPECT_NE(t.find("3 non-finite"), std::string::npos);
}

TEST(DashboardView, JsonEscapesAndCarriesTheFields) {
  EXPECT_EQ(json_string("a\"b\\c\nd"), "\"a\\\"b\\\\c\\nd\"");
  const std::string j = status_json(faulted());
  EXPECT_NE(j.find("\"mode\":\"FAULT\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"rejected_non_finite\":3"), std::string::npos) << j;
  const std::string f = faults_json(faulted());
  EXPECT_NE(f.find("\"history\":[\"t=1.234 s: controller lost at t=1.234 s\"]"), std::string::npos)
      << f;
}

// `ehsctl misses`: the reader's requested-deadline misses and the service's
// own output's offered ones are two columns, and two JSON fields.
TEST(DashboardView, MissesShowTheRequestedAndTheOfferedDeadlineMisses) {
  Snapshot snap;
  msg::TimingStats s;
  s.service("ehs-filter");
  s.topic("ehs/sensor_sample");
  s.watchdog_misses(7);
  s.deadline_misses(0);
  s.offered_deadline_misses(42);
  snap.stats[{"ehs-filter", "ehs/sensor_sample"}] = s;
  const std::string t = misses_text(snap);
  EXPECT_NE(t.find("watchdog deadline  offered liveliness"), std::string::npos) << t;
  EXPECT_NE(t.find("ehs/sensor_sample            7        0       42"), std::string::npos) << t;
  const std::string j = misses_json(snap);
  EXPECT_NE(j.find("\"deadline_misses\":0,\"offered_deadline_misses\":42"), std::string::npos) << j;
}

TEST(DashboardView, WatchHasAnAnsiAndAPlainForm) {
  Snapshot snap;
  snap.status = faulted();
  msg::ValveRequest r;
  r.xd(0.01);
  r.z1(-0.002);
  snap.request = r;
  msg::TimingStats st;
  st.service("ehs-plant");
  st.topic("ehs/valve_command");
  st.on_time(10);
  st.late(2);
  st.latency_p99_us(123);
  snap.stats[{"ehs-plant", "ehs/valve_command"}] = st;
  ErrorTrend trend(4);
  for (double e : {0.0, 0.001, 0.002, -0.004, 0.004}) trend.add(e);
  EXPECT_EQ(trend.sparkline(), "-=##");  // the oldest fell out; levels of |e| / 4 mm
  const std::string plain = watch_text(snap, trend, false);
  EXPECT_EQ(plain.find('\x1b'), std::string::npos) << "no escapes when not a terminal";
  EXPECT_NE(plain.find("mode FAULT"), std::string::npos) << plain;
  EXPECT_NE(plain.find("ehs/valve_command"), std::string::npos);
  EXPECT_NE(plain.find("123"), std::string::npos);
  const std::string ansi = watch_text(snap, trend, true);
  EXPECT_EQ(ansi.rfind("\x1b[H\x1b[2J", 0), 0u);
  EXPECT_NE(watch_json(snap).find("\"late\":2"), std::string::npos);
}

// Each of the supervisor's five command sources is shown by its name: a
// position-hold current is not "valve null", a held request is not fresh.
TEST(DashboardView, WatchNamesTheCommandSource) {
  const std::pair<msg::CommandSource, const char*> sources[] = {
      {msg::COMMAND_IDLE, "[idle]"},
      {msg::COMMAND_FROM_REQUEST, "[request]"},
      {msg::COMMAND_HELD_REQUEST, "[held request]"},
      {msg::COMMAND_SAFE_NULL, "[safe state: valve null]"},
      {msg::COMMAND_POSITION_HOLD, "[safe state: position hold]"},
  };
  for (const auto& [source, shown] : sources) {
    Snapshot snap;
    msg::ValveCommand c;
    c.u_ma(1.25);
    c.source(static_cast<std::uint32_t>(source));
    snap.command = c;
    const std::string plain = watch_text(snap, ErrorTrend(4), false);
    EXPECT_NE(plain.find(std::string("u  +1.250 mA  ") + shown), std::string::npos) << plain;
    const std::string json = watch_json(snap);
    const std::string name = std::string(shown).substr(1, std::string(shown).size() - 2);
    EXPECT_NE(json.find("\"source\":\"" + name + "\""), std::string::npos) << json;
  }
  Snapshot bad;
  msg::ValveCommand c;
  c.source(9);
  bad.command = c;
  EXPECT_NE(watch_text(bad, ErrorTrend(4), false).find("[unknown source 9]"), std::string::npos);
}

// Before, xd came from the newest request and x1 from the newest sensor
// sample (one sample of motion apart), and the "error" was neither's
// difference. Now the tracking line is one sample's, and says which.
TEST(DashboardView, WatchTrackingLineIsOneSamplesAndNamesIt) {
  Snapshot snap;
  msg::ValveRequest r;
  r.stamp().seq(7);
  r.law(msg::LAW_NARC);
  r.xd(0.032544);
  r.z1(-0.000024);  // x1 = xd + z1 = 32.520 mm
  snap.request = r;
  msg::SensorSample newer;
  newer.stamp().seq(8);
  newer.x1(0.032551);
  snap.sensor = newer;
  msg::ValveCommand c;
  c.stamp().seq(8);
  snap.command = c;
  const std::string t = watch_text(snap, ErrorTrend(4), false);
  EXPECT_NE(t.find("sample 7 (controller): xd  +32.5440 mm   x1  +32.5200 mm   error xd-x1  "
                   "+0.0240 mm"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("sample 8 (plant):      x1  +32.5510 mm"), std::string::npos) << t;
  EXPECT_NE(t.find("sample 8 (valve):"), std::string::npos) << t;
  const std::string j = watch_json(snap);
  EXPECT_NE(j.find("\"request_seq\":7"), std::string::npos) << j;
  EXPECT_NE(j.find("\"sensor_seq\":8"), std::string::npos) << j;
}

// Estimates as ratios to the nominal model with the projection bounds, not
// raw numbers like 1.3e-12.
TEST(DashboardView, WatchShowsEstimatesAsRatiosToNominalWithBounds) {
  config::ControllerConfig controller;
  controller.mutable_narc()->set_parameter_bound_fraction(0.25);
  const auto nominal = control::ModelCoefficients::from(controller.nominal_model());
  msg::ValveRequest r;
  r.law(msg::LAW_NARC);
  std::size_t i = 0;
  for (const auto* v : {&nominal.ag, &nominal.ah1, &nominal.ah2}) {
    for (const double a : *v) r.theta()[i++] = 1.1 * a;
  }
  Snapshot snap;
  snap.request = r;
  const std::string t = watch_text(snap, ErrorTrend(4), false, controller);
  EXPECT_NE(t.find("estimates / nominal, bounds 0.75 .. 1.25"), std::string::npos) << t;
  EXPECT_NE(t.find("a3 1.1000"), std::string::npos) << t;
  EXPECT_NE(t.find("a1 1.1000"), std::string::npos) << t;
  EXPECT_EQ(t.find("e-"), std::string::npos) << "raw tiny numbers: " << t;
  r.law(msg::LAW_PID);
  snap.request = r;
  EXPECT_NE(watch_text(snap, ErrorTrend(4), false).find("estimates: none (pid)"),
            std::string::npos);
}

}  // namespace
}  // namespace ehs::dashboard
