// Issue 11, findings 1 and 2: a participant of our own (tests/security/
// security_intruder.cpp, named "intruder") writes on one loop topic of a
// lockstep rig while `ehs-rig run` runs: +8 mA valve commands and requests
// answering each sensor sample, a false sensor sample k+1 ahead of the
// plant's, a false filtered state k racing the filter's, or (finding 2) any of
// them with seq = 2^62. Each consumer pairs with its one writer by identity
// (services/timing/writer_pairing.h), so the run is still ehs-sim's bit for
// bit (the undisturbed result), and the consumer names the foreign writer in
// its final statistics. The intruder's own report shows it was matched and
// sent. Domain 232; the tests share it, so they run serially.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "controller/reference_generator.h"
#include "hand_started_rig.h"
#include "integration_helpers.h"
#include "services/app/trace_files.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;

constexpr const char* kDomain = "232";

struct Case {
  const char* topic;
  const char* consumer_log;  // the run folder's log of a consumer that must name it
};

// The intruder on `topic` (with `seq`, if given), running once this returns.
std::unique_ptr<ChildProcess> start_intruder(const std::string& dir, const char* topic,
                                             const std::string& seq) {
  std::vector<std::string> intruder_args = {
      INTRUDER_BIN, "--domain", kDomain, "--qos", config::resolve_config_path("qos/ehs_qos.xml"),
      "--writers", topic};
  if (!seq.empty()) intruder_args.insert(intruder_args.end(), {"--seq", seq});
  auto intruder = std::make_unique<ChildProcess>("security-intruder", intruder_args,
                                                 dir + "/intruder.log");
  const auto up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (ts::read_text(dir + "/intruder.log").find("running on domain") == std::string::npos &&
         std::chrono::steady_clock::now() < up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return intruder;
}

// Stops the intruder; it must have been matched and have sent.
void stop_intruder_and_check_it_sent(ChildProcess& intruder, const std::string& dir,
                                     const char* topic) {
  ::kill(intruder.pid(), SIGTERM);
  intruder.stop(std::chrono::milliseconds(5000));
  const std::string report = ts::read_text(dir + "/intruder.log");
  const std::string writer_line = std::string("intruder: ") + topic + " writer: matched ";
  const auto at = report.find(writer_line);
  ASSERT_NE(at, std::string::npos) << report;
  const std::string line = report.substr(at, report.find('\n', at) - at);
  EXPECT_EQ(line.find("matched 0,"), std::string::npos) << "the intruder never matched: " << line;
  EXPECT_EQ(line.find("sent 0"), std::string::npos) << "the intruder sent nothing: " << line;
}

void expect_named_by_consumer(const std::string& dir, const Case& c) {
  const std::string log = ts::read_text(dir + "/run/" + c.consumer_log);
  EXPECT_NE(log.find(std::string("foreign writer on ") + c.topic + " from participant "),
            std::string::npos)
      << c.consumer_log << ":\n" << log;
  EXPECT_NE(log.find("(intruder)"), std::string::npos) << log;
}

void run_with_intruder(const Case& c, const std::string& seq) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string scenario = ts::scenario_file(dir, "condition1_nominal.pbtxt", 2.0);
  const ts::Output sim = ts::run({ts::sim_bin(), "run", "--scenario", scenario, "--controller",
                                  "narc", "--out", dir + "/sim.csv"},
                                 dir + "/sim.log");
  ASSERT_EQ(sim.exit_code, 0) << sim.text;

  const auto intruder = start_intruder(dir, c.topic, seq);
  const ts::Output rig = ts::run({ts::bin("ehs-rig"), "run", scenario, "--controller", "narc",
                                  "--domain", kDomain, "--out", dir + "/rig.csv", "--keep",
                                  dir + "/run"},
                                 dir + "/rig.log", 300);
  stop_intruder_and_check_it_sent(*intruder, dir, c.topic);

  ASSERT_EQ(rig.exit_code, 0) << rig.text;
  const std::string a = ts::read_text(dir + "/sim.csv");
  const std::string b = ts::read_text(dir + "/rig.csv");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "the run with an intruder on " << c.topic
                      << " differs from the undisturbed one (ehs-sim's): " << dir;
  expect_named_by_consumer(dir, c);
}

// Real time, where the undisturbed run is not ehs-sim's to the bit: the
// intruder's +8 mA commands or requests answering every sample never reach
// the valve (no applied current is the intruder's 8 mA: NARC stays below 6
// mA here), its false sensor samples and filtered states never reach the
// filter and the controller, and the piston tracks the reference within
// kRealTimeErrorBoundM over the last second, as a run without it does; the
// plant's valve would otherwise drive it onto its end stop (issue 11,
// finding 1). On a loaded
// host late requests must not fault the run (the miss policy's subject).
constexpr double kRealTimeErrorBoundM = 0.005;
constexpr double kIntruderMa = 8.0;  // tests/security/security_intruder.cpp kIntruderCurrentMa

void run_real_time_with_intruder(const Case& c) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  config::Scenario scen = config::load_scenario("condition1_nominal.pbtxt");
  scen.set_duration_s(3.0);
  ts::never_escalate_misses(scen);
  ts::set_lost_periods(scen, 1000);
  const std::string scenario = ts::write_scenario(dir, scen);
  const std::string rig_file = dir + "/rig.pbtxt";
  ts::write_text(rig_file, "clock: REAL_TIME\ntiming { liveliness_lease_s: 5 max_held_commands: 1000 }\n");
  const auto intruder = start_intruder(dir, c.topic, "");
  const ts::Output rig = ts::run({ts::bin("ehs-rig"), "run", scenario, "--controller", "narc",
                                  "--rig", rig_file, "--domain", kDomain, "--keep", dir + "/run"},
                                 dir + "/rig.log", 300);
  stop_intruder_and_check_it_sent(*intruder, dir, c.topic);
  ASSERT_EQ(rig.exit_code, 0) << rig.text;
  const std::vector<PlantTraceRow> trace = read_plant_trace(dir + "/run/plant.csv");
  ASSERT_GT(trace.size(), 2000u);
  const control::ReferenceGenerator reference(scen.reference());
  std::size_t intruders = 0;
  double max_error = 0.0;
  for (const PlantTraceRow& r : trace) {
    intruders += r.u_applied_ma == kIntruderMa ? 1 : 0;
    if (r.t >= trace.back().t - 1.0) {
      max_error = std::max(max_error, std::fabs(r.truth.x1 - reference.at(r.t).xd));
    }
  }
  std::printf("real time, intruder on %s: %zu of %zu samples applied its %.0f mA; max |x1 - xd| "
              "over the last second %.2f mm\n",
              c.topic, intruders, trace.size(), kIntruderMa, max_error * 1e3);
  EXPECT_EQ(intruders, 0u);
  EXPECT_LE(max_error, kRealTimeErrorBoundM);
  expect_named_by_consumer(dir, c);
}

const Case kValveCommand{"ehs/valve_command", "ehs-plant.log"};
const Case kValveRequest{"ehs/valve_request", "ehs-supervisor.log"};
const Case kSensorSample{"ehs/sensor_sample", "ehs-filter.log"};
const Case kFilteredState{"ehs/filtered_state", "ehs-controller.log"};

TEST(LoopIntruder, ForeignValveCommandsNeverReachThePlant) { run_with_intruder(kValveCommand, ""); }
TEST(LoopIntruder, ForeignValveRequestsNeverReachTheSupervisor) {
  run_with_intruder(kValveRequest, "");
}
TEST(LoopIntruder, ForeignSensorSamplesNeverReachTheFilter) { run_with_intruder(kSensorSample, ""); }
TEST(LoopIntruder, ForeignFilteredStatesNeverReachTheController) {
  run_with_intruder(kFilteredState, "");
}

TEST(LoopIntruder, RealTimeForeignValveCommandsNeverReachThePlant) {
  run_real_time_with_intruder(kValveCommand);
}
TEST(LoopIntruder, RealTimeForeignValveRequestsNeverReachTheValve) {
  run_real_time_with_intruder(kValveRequest);
}
TEST(LoopIntruder, RealTimeForeignSensorSamplesNeverReachTheFilter) {
  run_real_time_with_intruder(kSensorSample);
}
TEST(LoopIntruder, RealTimeForeignFilteredStatesNeverReachTheController) {
  run_real_time_with_intruder(kFilteredState);
}

// Finding 2 from a foreign writer: seq = 2^62 on each loop topic. Pairing
// already ignores the stranger; the rig's result is still ehs-sim's. (The
// paired writer's wild seq: sequence_sanity_test.cpp in process, and
// SupervisorFaults.AWildRequestSequenceNumber... across processes.)
constexpr const char* kWildSeq = "4611686018427387904";
TEST(LoopIntruder, WildSequenceOnValveCommandsChangesNothing) {
  run_with_intruder(kValveCommand, kWildSeq);
}
TEST(LoopIntruder, WildSequenceOnValveRequestsChangesNothing) {
  run_with_intruder(kValveRequest, kWildSeq);
}
TEST(LoopIntruder, WildSequenceOnSensorSamplesChangesNothing) {
  run_with_intruder(kSensorSample, kWildSeq);
}
TEST(LoopIntruder, WildSequenceOnFilteredStatesChangesNothing) {
  run_with_intruder(kFilteredState, kWildSeq);
}

// Liveliness is judged per paired writer: a stranger writing valve requests
// at 1 kHz (and so alive) must not hide that the controller went silent. Real
// time, separate processes: the controller is SIGSTOPped while the intruder
// keeps answering every sensor sample. The miss policy takes the valve safe
// and latches FAULT either way; what per-writer liveliness adds is that the
// supervisor knows the controller is lost, so a `start` after `reset` and
// `arm` is refused naming it. Before, Fast DDS's alive count (the intruder's
// writer) never fell to zero and the supervisor took the controller for alive.
TEST(LoopIntruder, AStrangerAliveOnValveRequestsDoesNotHideASilentController) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string scenario = ts::scenario_file(dir, "condition1_nominal.pbtxt", 8.0);
  const std::string rig_file = dir + "/rig.pbtxt";
  ts::write_text(rig_file, "clock: REAL_TIME\n");
  ChildProcess intruder("security-intruder",
                        {INTRUDER_BIN, "--domain", kDomain, "--qos",
                         config::resolve_config_path("qos/ehs_qos.xml"), "--writers",
                         "ehs/valve_request"},
                        dir + "/intruder.log");
  ts::HandStartedRig services(dir, scenario, rig_file, kDomain);
  services.start_all();
  ChildProcess& ctrl = services.process(ts::kControllerService);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  ::kill(ctrl.pid(), SIGSTOP);
  // Past the liveliness lease (50 ms) and the miss policy's fault.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  int n = 0;
  auto ctl = [&](const char* command) {
    return ts::run({EHSCTL_BIN, "--domain", kDomain, "--rig", rig_file, command},
                   dir + "/ehsctl" + std::to_string(n++) + ".log", 30);
  };
  const ts::Output reset = ctl("reset");
  const ts::Output arm = ctl("arm");
  const ts::Output start = ctl("start");
  ::kill(ctrl.pid(), SIGCONT);
  ::kill(intruder.pid(), SIGTERM);
  intruder.stop(std::chrono::milliseconds(5000));
  services.stop_all(std::chrono::milliseconds(3000));
  const std::string report = ts::read_text(dir + "/intruder.log");
  EXPECT_EQ(report.find("ehs/valve_request writer: matched 0,"), std::string::npos)
      << "the intruder must be matched for the test to mean anything:\n" << report;
  const std::string sup_log = services.log(ts::kSupervisorService);
  EXPECT_NE(sup_log.find("[FAULT]"), std::string::npos) << sup_log;
  EXPECT_NE(sup_log.find("foreign writer on ehs/valve_request"), std::string::npos) << sup_log;
  EXPECT_EQ(reset.exit_code, 0) << reset.text;
  EXPECT_NE(start.exit_code, 0) << start.text;
  EXPECT_NE(start.text.find("controller lost"), std::string::npos)
      << "arm: " << arm.text << "\nstart: " << start.text << "\n" << sup_log;
}

}  // namespace
}  // namespace ehs::services
