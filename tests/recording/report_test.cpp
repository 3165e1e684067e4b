// ehs-report's computations: metrics from a recording equal the in-run ones,
// CSV export, events, timing, plot data, the ehs-sim header.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "config/config_loader.h"
#include "recording/record_convert.h"
#include "recording/record_writer.h"
#include "recording/recording.h"
#include "recording/report/csv_export.h"
#include "recording/report/event_log.h"
#include "recording/report/plot_data.h"
#include "recording/report/recording_metrics.h"
#include "recording/report/timing_report.h"
#include "recording/sim_recorder.h"
#include "sim/closed_loop.h"
#include "tests/recording/recording_test_support.h"

namespace ehs::recording {
namespace {

// The same number, or both NaN (phi of a non-periodic reference).
void expect_same(double a, double b, const char* what) {
  if (std::isnan(a) || std::isnan(b)) {
    EXPECT_TRUE(std::isnan(a) && std::isnan(b)) << what << ": " << a << " vs " << b;
  } else {
    EXPECT_EQ(a, b) << what;  // bit for bit: same samples, same order, same code
  }
}

struct RecordedRun {
  sim::RunResult in_run;
  Recording recording;
};

RecordedRun record_run(const testing::ScratchDir& dir, config::Scenario scenario,
                       const std::string& law) {
  const std::string path = dir.file(law + "_" + scenario.name() + ".ehsrec");
  RecordedRun out;
  {
    SimRunInfo info;
    info.software_version = "test";
    RecordWriter writer(path, sim_header(scenario, law, info));
    SimRecorder recorder(writer, scenario, law);
    sim::RunOptions options;
    options.on_sample = recorder.callback();
    out.in_run = sim::run_closed_loop(scenario, law, options);
    writer.close();
  }
  out.recording = read_recording(path);
  return out;
}

config::Scenario short_condition(const std::string& file, double duration_s) {
  config::Scenario s = config::load_scenario(file);
  s.set_duration_s(duration_s);
  // Keep the load step inside the shortened run.
  for (auto& step : *s.mutable_load()->mutable_step()) step.set_time_s(duration_s / 2);
  return s;
}

TEST(RecordingMetrics, EqualTheMetricsComputedInTheRun) {
  testing::ScratchDir dir;
  struct Case {
    const char* file;
    const char* law;
    bool noise;
  };
  for (const Case c : {Case{"condition1_nominal.pbtxt", "pid", false},
                       Case{"condition2_sudden_load.pbtxt", "narc", true},
                       Case{"condition3_variation_load.pbtxt", "drc", true}}) {
    SCOPED_TRACE(std::string(c.file) + " " + c.law);
    config::Scenario scenario = short_condition(c.file, 2.0);
    scenario.mutable_sensor()->set_noise_enabled(c.noise);
    const RecordedRun run = record_run(dir, scenario, c.law);
    const report::RecordingMetrics rm = report::tracking_metrics(run.recording);
    const run::TrackingMetrics& a = rm.metrics;
    const run::TrackingMetrics& b = run.in_run.metrics;
    EXPECT_EQ(a.samples, 2000U);
    EXPECT_EQ(a.samples, b.samples);
    expect_same(a.max_error_mm, b.max_error_mm, "M");
    expect_same(a.mean_error_mm, b.mean_error_mm, "mu");
    expect_same(a.phase_lag_deg, b.phase_lag_deg, "phi");
    expect_same(a.max_error_after_settle_mm, b.max_error_after_settle_mm, "M after settle");
    expect_same(a.max_abs_u_ma, b.max_abs_u_ma, "max |u|");
    expect_same(a.saturated_percent, b.saturated_percent, "saturated");
    EXPECT_TRUE(rm.true_position);
    EXPECT_TRUE(rm.applied_current);
    EXPECT_GT(a.mean_error_mm, 0.0);  // a real run, not an empty one
  }
}

TEST(RecordingMetrics, ASettleTimeOtherThanTheDefaultIsHonoured) {
  testing::ScratchDir dir;
  const RecordedRun run = record_run(dir, short_condition("condition1_nominal.pbtxt", 2.0), "pid");
  report::MetricsOptions late;
  late.settle_time_s = 1.9;
  const auto a = report::tracking_metrics(run.recording, late).metrics;
  const auto b = report::tracking_metrics(run.recording).metrics;
  EXPECT_EQ(a.max_error_mm, b.max_error_mm);
  EXPECT_LE(a.max_error_after_settle_mm, b.max_error_after_settle_mm);
  EXPECT_NE(a.max_error_after_settle_mm, b.max_error_after_settle_mm);
}

Recording rig_like(const std::vector<Record>& records) {
  Recording r;
  r.path = "rig.ehsrec";
  r.header.mutable_scenario()->mutable_reference()->mutable_sine()->set_frequency_hz(0.1);
  r.records = records;
  return r;
}

Record request(std::uint64_t seq, double t, double xd, double u) {
  ValveRequest q;
  q.set_seq(seq);
  q.set_t(t);
  q.set_xd(xd);
  q.set_u_ma(u);
  return make_record(q);
}

Record sensor(std::uint64_t seq, double x1) {
  SensorSample s;
  s.set_seq(seq);
  s.set_x1(x1);
  return make_record(s);
}

TEST(RecordingMetrics, ARigRecordingUsesTheMeasuredPositionAndSaysSo) {
  const Recording r = rig_like({sensor(0, 0.001), request(0, 0.0, 0.003, 1.0), sensor(1, 0.002),
                                request(1, 0.001, 0.001, -2.0), request(1, 0.001, 0.001, -2.0),
                                request(2, 0.002, 0.5, 0.0)});
  const report::RecordingMetrics rm = report::tracking_metrics(r);
  EXPECT_FALSE(rm.true_position);
  EXPECT_FALSE(rm.applied_current);
  EXPECT_EQ(rm.skipped_duplicates, 1U);
  EXPECT_EQ(rm.skipped_no_position, 1U);  // seq 2 has no sensor record
  run::TrackingMetricsAccumulator expected(0.1, report::MetricsOptions{}.settle_time_s,
                                           config::ControllerConfig{}.current_limit_ma());
  expected.add(0.0, 0.003, 0.001, 1.0);
  expected.add(0.001, 0.001, 0.002, -2.0);
  EXPECT_EQ(rm.metrics.samples, 2U);
  EXPECT_EQ(rm.metrics.max_error_mm, expected.result().max_error_mm);
  EXPECT_EQ(rm.metrics.mean_error_mm, expected.result().mean_error_mm);
  EXPECT_EQ(rm.metrics.max_abs_u_ma, 2.0);
}

TEST(RecordingMetrics, NoRequestsOrNoPositionsIsAnErrorNamingTheFile) {
  try {
    (void)report::tracking_metrics(rig_like({sensor(0, 0.0)}));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rig.ehsrec: no valve-request records"),
              std::string::npos)
        << e.what();
  }
  try {
    (void)report::tracking_metrics(rig_like({request(0, 0.0, 0.0, 0.0)}));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rig.ehsrec: no valve request has a sensor"),
              std::string::npos)
        << e.what();
  }
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

TEST(CsvExport, OneColumnPerFieldWithExactNumbers) {
  SensorSample s;
  s.set_seq(3);
  s.set_t(0.003);
  s.set_x1(0.1 + 0.2);  // not representable in fewer than 17 digits
  s.set_p1(2.41e6);
  Recording r = rig_like({make_record(s), request(0, 0, 0, 0)});
  std::ostringstream out;
  EXPECT_EQ(report::write_csv(r, Record::kSensor, out), 1U);
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), 2U);
  EXPECT_EQ(l[0], "seq,t,origin_time_ns,publish_time_ns,x1,x2,p1,p2");
  const auto c = cells(l[1]);
  ASSERT_EQ(c.size(), 8U);
  EXPECT_EQ(c[0], "3");
  EXPECT_EQ(std::strtod(c[1].c_str(), nullptr), 0.003);
  EXPECT_EQ(c[2], "");  // unset stays empty
  EXPECT_EQ(std::strtod(c[4].c_str(), nullptr), 0.1 + 0.2);
  EXPECT_EQ(c[5], "");
  EXPECT_EQ(c[6], "2410000");
}

TEST(CsvExport, RepeatedFieldsEnumsAndStrings) {
  ValveRequest q;
  q.set_law("narc");
  for (int i = 0; i < 9; ++i) q.add_theta(i + 0.5);
  ValveCommand c;
  c.set_mode(MODE_FAULT);
  c.set_limited(true);
  ModeAck a;
  a.set_reason("cannot start: fault latched, \"reset\" first");
  Recording r = rig_like({make_record(q), make_record(c), make_record(a)});

  std::ostringstream rq;
  report::write_csv(r, Record::kRequest, rq);
  const auto rl = lines(rq.str());
  EXPECT_NE(rl[0].find(",xb3dot_hat,theta_0,theta_1,"), std::string::npos) << rl[0];
  EXPECT_NE(rl[0].find(",theta_8"), std::string::npos);
  EXPECT_EQ(rl[0].find("theta_9"), std::string::npos);
  EXPECT_NE(rl[1].find(",narc,"), std::string::npos);
  EXPECT_NE(rl[1].find(",0.5,1.5,2.5,3.5,4.5,5.5,6.5,7.5,8.5"), std::string::npos) << rl[1];

  std::ostringstream cm;
  report::write_csv(r, Record::kCommand, cm);
  EXPECT_NE(cm.str().find(",1,,MODE_FAULT"), std::string::npos) << cm.str();

  std::ostringstream ack;
  report::write_csv(r, Record::kModeAck, ack);
  EXPECT_NE(ack.str().find("\"cannot start: fault latched, \"\"reset\"\" first\""),
            std::string::npos)
      << ack.str();
}

TEST(EventLog, ListsCommandsAcksModeChangesFaultsAndSafeState) {
  ModeCommand cmd;
  cmd.set_t(1.0);
  cmd.set_request_id(4);
  cmd.set_client("ehsctl");
  cmd.set_command(CMD_SWITCH_LAW);
  cmd.set_law("pid");
  ModeAck ack;
  ack.set_t(1.001);
  ack.set_request_id(4);
  ack.set_accepted(false);
  ack.set_reason("cannot switch: not running");
  ack.set_mode_after(MODE_ARMED);
  SupervisorStatus s1;
  s1.set_t(0.5);
  s1.set_mode(MODE_ARMED);
  s1.set_active_law("narc");
  SupervisorStatus s2 = s1;
  s2.set_t(2.0);
  s2.set_mode(MODE_FAULT);
  s2.set_fault_reason("controller lost at t=1.998 s");
  ValveCommand ok;
  ok.set_seq(1999);
  ok.set_t(1.999);
  ValveCommand safe = ok;
  safe.set_seq(2000);
  safe.set_t(2.0);
  safe.set_safe_state(true);
  ServiceState svc;
  svc.set_t(2.1);
  svc.set_service("ehs-controller");
  svc.set_state(LIFECYCLE_FAILED);
  svc.set_detail("killed");

  const Recording r = rig_like({make_record(s1), make_record(cmd), make_record(ack),
                                make_record(ok), make_record(safe), make_record(s2),
                                make_record(svc)});
  std::ostringstream out;
  report::print_events(out, r, report::events(r));
  EXPECT_EQ(out.str(),
            "t=    0.5000 s  supervisor: mode ARMED, law narc\n"
            "t=    1.0000 s  ehsctl: command 'switch law pid' (request 4)\n"
            "t=    1.0010 s  supervisor: request 4 REJECTED: cannot switch: not running (mode ARMED)\n"
            "t=    2.0000 s  valve: safe state entered (seq 2000)\n"
            "t=    2.0000 s  supervisor: mode ARMED -> FAULT\n"
            "t=    2.0000 s  supervisor: fault: controller lost at t=1.998 s\n"
            "t=    2.1000 s  ehs-controller: FAILED: killed\n");
}

TEST(EventLog, ASimRecordingHasNone) {
  Recording r = rig_like({request(0, 0, 0, 0)});
  r.header.set_source(EHS_SIM);
  std::ostringstream out;
  report::print_events(out, r, report::events(r));
  EXPECT_EQ(out.str(), "rig.ehsrec: no supervisor or service events (an ehs-sim run has no supervisor)\n");
}

TEST(TimingReport, NewestStatisticsPerHopAndAgesFromStamps) {
  TimingStats a;
  a.set_service("ehs-controller");
  a.set_topic("ehs/filtered_state");
  a.set_on_time(10);
  TimingStats b = a;
  b.set_on_time(20);
  b.set_lost(1);
  b.set_final_report(true);
  TimingStats other = a;
  other.set_service("ehs-supervisor");
  std::vector<Record> records = {make_record(a), make_record(other), make_record(b)};
  for (int k = 1; k <= 100; ++k) {  // loop latency k microseconds
    ValveCommand c;
    c.set_seq(static_cast<std::uint64_t>(k));
    c.set_origin_time_ns(1'000'000'000);
    c.set_publish_time_ns(1'000'000'000 + 1000 * k);
    records.push_back(make_record(c));
  }
  const Recording r = rig_like(records);
  const auto latest = report::latest_timing(r);
  ASSERT_EQ(latest.size(), 2U);
  EXPECT_EQ(latest[0].service(), "ehs-controller");
  EXPECT_EQ(latest[0].on_time(), 20U);
  EXPECT_EQ(latest[0].lost(), 1U);
  EXPECT_EQ(latest[1].service(), "ehs-supervisor");

  const auto hops = report::hop_latencies(r);
  ASSERT_EQ(hops.size(), 1U);
  EXPECT_EQ(hops[0].kind, "command");
  EXPECT_EQ(hops[0].samples, 100U);
  EXPECT_EQ(hops[0].p50_us, 50.0);
  EXPECT_EQ(hops[0].p90_us, 90.0);
  EXPECT_EQ(hops[0].p99_us, 99.0);
  EXPECT_EQ(hops[0].max_us, 100.0);

  std::ostringstream out;
  report::print_timing(out, r);
  EXPECT_NE(out.str().find("ehs-controller   ehs/filtered_state"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("(not final)"), std::string::npos);  // the supervisor's
  EXPECT_NE(out.str().find("command          100"), std::string::npos) << out.str();
}

TEST(TimingReport, PercentileIsNearestRank) {
  const std::vector<double> v = {1, 2, 3, 4};
  EXPECT_EQ(report::percentile(v, 0.0), 1);
  EXPECT_EQ(report::percentile(v, 0.25), 1);
  EXPECT_EQ(report::percentile(v, 0.26), 2);
  EXPECT_EQ(report::percentile(v, 1.0), 4);
}

TEST(TimingReport, ASimRecordingHasNoTimingData) {
  std::ostringstream out;
  report::print_timing(out, rig_like({request(0, 0, 0, 0)}));
  EXPECT_NE(out.str().find("no timing data"), std::string::npos);
}

TEST(PlotData, SeriesJoinsRequestTruthAndCommandBySeq) {
  testing::ScratchDir dir;
  const RecordedRun run = record_run(dir, short_condition("condition2_sudden_load.pbtxt", 0.2), "narc");
  std::ostringstream out;
  EXPECT_EQ(report::write_plot_series(run.recording, out), 200U);
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), 201U);
  EXPECT_EQ(l[0], "t,xd,x1,e_mm,u_ma,dhat,d_true,theta_0,theta_1,theta_2,theta_3,theta_4,"
                  "theta_5,theta_6,theta_7,theta_8");
  // After the load step at 0.1 s the true disturbance is -5000 N / 20 kg.
  const auto last = cells(l.back());
  ASSERT_EQ(last.size(), 16U);
  EXPECT_EQ(std::strtod(last[6].c_str(), nullptr), -250.0);
  const double xd = std::strtod(last[1].c_str(), nullptr);
  const double x1 = std::strtod(last[2].c_str(), nullptr);
  EXPECT_EQ(std::strtod(last[3].c_str(), nullptr), (xd - x1) * 1e3);

  std::ostringstream params;
  report::write_parameter_table(run.recording, params);
  const auto p = lines(params.str());
  ASSERT_EQ(p.size(), 10U);
  EXPECT_EQ(p[0], "index,nominal,min,max,truth");
  for (int i = 1; i <= 9; ++i) {
    const auto c = cells(p[static_cast<std::size_t>(i)]);
    ASSERT_EQ(c.size(), 5U);
    for (const auto& cell : c) EXPECT_FALSE(cell.empty()) << p[static_cast<std::size_t>(i)];
  }
  std::ostringstream latency;
  EXPECT_EQ(report::write_loop_latencies(run.recording, latency), 0U);  // ehs-sim: no stamps
  EXPECT_EQ(latency.str(), "latency_us\n");
}

TEST(SimHeader, NamesTheRunAndCarriesTheLawsProjectionBox) {
  config::Scenario scenario = config::load_scenario("condition3_variation_load.pbtxt");
  SimRunInfo info;
  info.software_version = "0.1.0";
  info.start_time_unix_ns = 42;
  info.gains_preset = "stable";
  const Header h = sim_header(scenario, "narc", info);
  EXPECT_EQ(h.source(), EHS_SIM);
  EXPECT_EQ(h.clock(), IN_PROCESS);
  EXPECT_EQ(h.software_version(), "0.1.0");
  EXPECT_EQ(h.start_time_unix_ns(), 42);
  EXPECT_EQ(h.controller(), "narc");
  EXPECT_EQ(h.gains_preset(), "stable");
  EXPECT_EQ(h.label(), "narc condition3_variation_load");
  EXPECT_EQ(h.scenario().SerializeAsString(), scenario.SerializeAsString());
  const ParameterSet& p = h.parameters();
  ASSERT_EQ(p.nominal_size(), 9);
  ASSERT_EQ(p.min_size(), 9);
  ASSERT_EQ(p.max_size(), 9);
  ASSERT_EQ(p.truth_size(), 9);
  const double f = scenario.controller().narc().parameter_bound_fraction();
  for (int i = 0; i < 9; ++i) {
    EXPECT_LE(p.min(i), p.nominal(i));
    EXPECT_GE(p.max(i), p.nominal(i));
    EXPECT_DOUBLE_EQ(p.max(i) - p.min(i), 2 * f * std::fabs(p.nominal(i))) << i;
  }
  // Condition 3 changes the true plant, so the truth differs from the nominal model.
  bool differs = false;
  for (int i = 0; i < 9; ++i) differs = differs || p.truth(i) != p.nominal(i);
  EXPECT_TRUE(differs);

  const ParameterSet pid = parameter_set(scenario, "pid");
  EXPECT_EQ(pid.nominal_size(), 9);
  EXPECT_EQ(pid.min_size(), 0);  // PID projects nothing
  EXPECT_THROW(sim_header(scenario, "lqr", info), std::invalid_argument);
}

}  // namespace
}  // namespace ehs::recording
