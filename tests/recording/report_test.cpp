// ehs-report's computations: metrics from a recording equal the in-run ones,
// non-finite metrics flagged, CSV and JSON export, events, timing, plot data,
// the ehs-sim run metadata.
#include <gtest/gtest.h>

#include <google/protobuf/text_format.h>

#include <cmath>
#include <limits>
#include <memory>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "config/config_loader.h"
#include "recording/run_recording.h"
#include "recording/run_writer.h"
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
  const std::string path = dir.file(law + "_" + scenario.name() + ".mcap");
  RecordedRun out;
  {
    SimRunInfo info;
    info.software_version = "test";
    RunWriter writer(path, sim_run_info(scenario, law, info), parameter_set(scenario, law),
                     scenario_files(scenario));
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


// A rig-like recording built message by message (the scenario attachment
// gives the reference frequency and current limit).
class RigFile {
 public:
  explicit RigFile(const testing::ScratchDir& dir) : path_(dir.file("rig.mcap")) {
    config::Scenario s;
    s.set_name("rig test");
    s.mutable_reference()->mutable_sine()->set_frequency_hz(0.1);
    std::string text;
    google::protobuf::TextFormat::PrintToString(s, &text);
    RunInfo info;
    info.source = kSourceRig;
    info.controller = "narc";
    writer_ = std::make_unique<RunWriter>(path_, info, ParameterSet{},
                                          std::vector<ConfigFile>{{kScenarioAttachment, text}});
  }
  template <class M>
  RigFile& add(const M& m) {
    writer_->write(m, ++log_ns_);
    return *this;
  }
  Recording read() {
    writer_->close();
    return read_recording(path_);
  }

 private:
  std::string path_;
  std::unique_ptr<RunWriter> writer_;
  std::uint64_t log_ns_ = 0;
};

msg::SampleStamp stamp(std::uint64_t seq, double t, std::int64_t origin = 0, std::int64_t publish = 0) {
  msg::SampleStamp s;
  s.seq(seq);
  s.sample_time_s(t);
  s.origin_time_ns(origin);
  s.publish_time_ns(publish);
  return s;
}

msg::ValveRequest request(std::uint64_t seq, double t, double xd, double u) {
  msg::ValveRequest q;
  q.stamp(stamp(seq, t));
  q.xd(xd);
  q.u_ma(u);
  return q;
}

msg::SensorSample sensor(std::uint64_t seq, double x1) {
  msg::SensorSample s;
  s.stamp(stamp(seq, 0.001 * static_cast<double>(seq)));
  s.x1(x1);
  return s;
}

TEST(RecordingMetrics, ARigRecordingUsesTheMeasuredPositionAndSaysSo) {
  testing::ScratchDir dir;
  RigFile f(dir);
  f.add(sensor(0, 0.001)).add(request(0, 0.0, 0.003, 1.0)).add(sensor(1, 0.002));
  f.add(request(1, 0.001, 0.001, -2.0)).add(request(1, 0.001, 0.001, -2.0)).add(request(2, 0.002, 0.5, 0.0));
  const Recording r = f.read();
  const report::RecordingMetrics rm = report::tracking_metrics(r);
  EXPECT_FALSE(rm.true_position);
  EXPECT_FALSE(rm.applied_current);
  EXPECT_EQ(rm.skipped_duplicates, 1U);
  EXPECT_EQ(rm.skipped_no_position, 1U);  // seq 2 has no sensor sample
  run::TrackingMetricsAccumulator expected(0.1, report::MetricsOptions{}.settle_time_s,
                                           config::SupervisorConfig{}.current_limit_ma());
  expected.add(0.0, 0.003, 0.001, 1.0);
  expected.add(0.001, 0.001, 0.002, -2.0);
  EXPECT_EQ(rm.metrics.samples, 2U);
  EXPECT_EQ(rm.metrics.max_error_mm, expected.result().max_error_mm);
  EXPECT_EQ(rm.metrics.mean_error_mm, expected.result().mean_error_mm);
  EXPECT_EQ(rm.metrics.max_abs_u_ma, 2.0);
  EXPECT_EQ(rm.non_finite, "");
}

// Issue 11: a NaN or infinite position gave "M = inf, phi = -nan" and exit 0.
TEST(RecordingMetrics, NonFiniteSamplesAreNamed) {
  testing::ScratchDir dir;
  RigFile f(dir);
  f.add(sensor(0, 0.001)).add(request(0, 0.0, 0.003, 1.0));
  f.add(sensor(1, std::numeric_limits<double>::infinity())).add(request(1, 0.001, 0.001, 1.0));
  const report::RecordingMetrics rm = report::tracking_metrics(f.read());
  EXPECT_NE(rm.non_finite.find("M"), std::string::npos) << rm.non_finite;
  EXPECT_NE(rm.non_finite.find("mu"), std::string::npos) << rm.non_finite;
}

TEST(RecordingMetrics, NoRequestsOrNoPositionsIsAnErrorNamingTheFile) {
  testing::ScratchDir dir;
  {
    RigFile f(dir);
    f.add(sensor(0, 0.0));
    try {
      (void)report::tracking_metrics(f.read());
      FAIL();
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("rig.mcap: no valve-request records"), std::string::npos)
          << e.what();
    }
  }
  RigFile f(dir);
  f.add(request(0, 0.0, 0.0, 0.0));
  try {
    (void)report::tracking_metrics(f.read());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rig.mcap: no valve request has a sensor"), std::string::npos)
        << e.what();
  }
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(CsvExport, EveryFieldFromTheSchemaWithExactNumbers) {
  testing::ScratchDir dir;
  RigFile f(dir);
  msg::SensorSample s = sensor(3, 0.1 + 0.2);  // not representable in fewer than 17 digits
  s.p1(2.41e6);
  msg::SupervisorStatus st;
  st.mode(msg::MODE_FAULT);
  st.fault_reason("lost, \"controller\"");
  f.add(s).add(st);
  const Recording r = f.read();
  std::ostringstream out;
  EXPECT_EQ(report::write_csv(r, "sensor_sample", out), 1U);
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), 2U);
  EXPECT_EQ(l[0], "log_time_ns,publish_time_ns,stamp.seq,stamp.sample_time_s,stamp.origin_time_ns,"
                  "stamp.publish_time_ns,stamp.run_id,x1,x2,p1,p2");
  EXPECT_EQ(l[1], "1,1,3,0.0030000000000000001,0,0,0,0.30000000000000004,0,2410000,0");
  std::ostringstream status;
  EXPECT_EQ(report::write_csv(r, "ehs/supervisor_status", status), 1U);
  EXPECT_NE(status.str().find(",5,0,false,"), std::string::npos) << status.str();  // mode FAULT = 5
  EXPECT_NE(status.str().find("\"lost, \"\"controller\"\"\""), std::string::npos) << status.str();
  std::ostringstream bad;
  EXPECT_THROW(report::write_csv(r, "bogus", bad), std::invalid_argument);
  std::ostringstream json;
  EXPECT_EQ(report::write_json_lines(r, json), 2U);
  EXPECT_NE(json.str().find("\"topic\": \"ehs/sensor_sample\", \"sequence\": 0, \"log_time\": 1, "
                            "\"publish_time\": 1, \"fields\": {\"stamp.seq\": 3,"),
            std::string::npos)
      << json.str();
}

TEST(EventLog, ListsCommandsAcksModeChangesFaultsAndSafeState) {
  testing::ScratchDir dir;
  RigFile f(dir);
  msg::SupervisorStatus running;
  running.mode(msg::MODE_RUNNING);
  running.active_law(msg::LAW_NARC);
  running.last_sample_time_s(1.0);
  msg::ModeCommand hold;
  hold.request_id(7);
  hold.client("ehsctl");
  hold.command(msg::MODE_CMD_HOLD);
  msg::ModeAck ack;
  ack.request_id(7);
  ack.accepted(true);
  ack.mode_after(msg::MODE_HOLD);
  msg::SupervisorStatus held = running;
  held.mode(msg::MODE_HOLD);
  held.fault_reason("operator hold");
  held.last_sample_time_s(2.5);
  msg::ValveCommand safe;
  safe.stamp(stamp(2500, 2.5));
  safe.source(msg::COMMAND_SAFE_NULL);
  msg::ServiceState state;
  state.service("ehs-plant");
  state.state(msg::LIFECYCLE_FINISHED);
  state.pid(42);
  f.add(running).add(sensor(2000, 0)).add(hold).add(ack).add(held).add(safe).add(state);
  const Recording r = f.read();
  std::ostringstream out;
  report::print_events(out, r, report::events(r));
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), 7U) << out.str();
  EXPECT_EQ(l[0], "t=    1.0000 s  supervisor: mode RUNNING, law narc");
  EXPECT_EQ(l[1], "t=    2.0000 s  ehsctl: command 'hold' (request 7)");
  EXPECT_EQ(l[2], "t=    2.0000 s  supervisor: request 7 accepted (mode HOLD)");
  EXPECT_EQ(l[3], "t=    2.5000 s  supervisor: mode RUNNING -> HOLD");
  EXPECT_EQ(l[4], "t=    2.5000 s  supervisor: fault: operator hold");
  EXPECT_EQ(l[5], "t=    2.5000 s  valve: safe state entered (seq 2500)");
  EXPECT_EQ(l[6], "t=    2.0000 s  ehs-plant: FINISHED (pid 42)");
}

TEST(TimingReport, NewestStatisticsPerHopAndAgesFromStamps) {
  testing::ScratchDir dir;
  RigFile f(dir);
  for (std::uint64_t k = 1; k <= 100; ++k) {
    msg::ValveCommand c;
    c.stamp(stamp(k, 0.001 * static_cast<double>(k), 1000000, 1000000 + static_cast<std::int64_t>(k) * 1000));
    f.add(c);
  }
  msg::TimingStats t;
  t.service("ehs-plant");
  t.topic("ehs/valve_command");
  t.received(10);
  f.add(t);
  t.received(100);
  t.final_report(true);
  f.add(t);
  const Recording r = f.read();
  const auto latest = report::latest_timing(r);
  ASSERT_EQ(latest.size(), 1U);
  EXPECT_EQ(latest[0].received(), 100U);
  const auto hops = report::hop_latencies(r);
  ASSERT_EQ(hops.size(), 1U);
  EXPECT_EQ(hops[0].topic, "ehs/valve_command");
  EXPECT_EQ(hops[0].samples, 100U);
  EXPECT_EQ(hops[0].p50_us, 50.0);
  EXPECT_EQ(hops[0].max_us, 100.0);
}

TEST(PlotData, SeriesJoinsRequestTruthAndCommandBySeq) {
  testing::ScratchDir dir;
  const RecordedRun run = record_run(dir, short_condition("condition2_sudden_load.pbtxt", 0.01), "narc");
  std::ostringstream series;
  EXPECT_EQ(report::write_plot_series(run.recording, series), 10U);
  const auto l = lines(series.str());
  EXPECT_EQ(l[0].rfind("t,xd,x1,e_mm,u_ma,dhat,d_true,theta_0", 0), 0U);
  std::ostringstream params;
  report::write_parameter_table(run.recording, params);
  EXPECT_EQ(lines(params.str()).size(), 10U);
  EXPECT_EQ(lines(params.str())[1].find(",,"), std::string::npos) << "narc has all four columns";
}

TEST(SimRunInfo, NamesTheRunAndCarriesTheLawsProjectionBox) {
  config::Scenario scenario = config::load_scenario("condition3_variation_load.pbtxt");
  SimRunInfo info;
  info.software_version = "v";
  info.start_time_unix_ns = 5;
  info.gains_preset = "stable";
  const RunInfo r = sim_run_info(scenario, "narc", info);
  EXPECT_EQ(r.source, kSourceSim);
  EXPECT_EQ(r.clock, kClockInProcess);
  EXPECT_EQ(r.label, "narc " + scenario.name());
  const ParameterSet p = parameter_set(scenario, "narc");
  EXPECT_EQ(p.nominal.size(), 9U);
  EXPECT_EQ(p.min.size(), 9U);
  EXPECT_EQ(p.truth.size(), 9U);
  EXPECT_TRUE(parameter_set(scenario, "pid").min.empty());
  EXPECT_THROW((void)sim_run_info(scenario, "bogus", info), std::invalid_argument);
  const auto files = scenario_files(scenario);
  ASSERT_EQ(files.size(), 2U);
  EXPECT_EQ(files[0].name, kScenarioAttachment);
}

}  // namespace
}  // namespace ehs::recording
