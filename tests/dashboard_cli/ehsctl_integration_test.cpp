// ehsctl through its real command line against the four real services
// (operated lockstep rig: supervisor_auto_run false), and the fault tests
// that need separate processes: a SIGSTOPped controller, NaN requests.
// Domains 200-209, 218 and 219 (one per test; Fast DDS allows ids up to 232).
#include <signal.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "hand_started_rig.h"
#include "ehsctl_runner.h"
#include "integration_helpers.h"
#include "services/app/trace_files.h"

namespace ts = ehs::services::testing_support;
using ehs::services::ChildProcess;

namespace {

using Ctl = ts::EhsctlRunner;

// The four services started by hand on `domain` with `rig_text`.
struct Services {
  Services(const std::string& dir, const std::string& domain, const std::string& rig_text,
           double duration_s, const char* law, std::vector<std::string> controller_extra = {})
      : rig(dir + "/rig.pbtxt"),
        procs(dir, ts::scenario_file(dir, "condition1_nominal.pbtxt", duration_s), rig, domain) {
    ts::write_text(rig, rig_text);
    controller_extra.insert(controller_extra.begin(), {"--controller", law});
    procs.start(ts::kSupervisorService);
    procs.start(ts::kControllerService, controller_extra);
    procs.start(ts::kFilterService);
    procs.start(ts::kPlantService, {"--trace-out", dir + "/plant.csv"});
    ctrl = &procs.process(ts::kControllerService);
    plant = &procs.process(ts::kPlantService);
  }
  ~Services() {
    ::kill(ctrl->pid(), SIGCONT);
    procs.stop_all(std::chrono::milliseconds(3000));
  }
  void wait_plant(double timeout_s) { procs.wait_ended(ts::kPlantService, timeout_s); }
  // Every service's log, for a failure message.
  std::string logs() const { return procs.logs(); }
  const std::string rig;
  ts::HandStartedRig procs;
  ChildProcess* ctrl = nullptr;
  ChildProcess* plant = nullptr;
};

bool has(const ts::Output& o, const std::string& s) { return o.text.find(s) != std::string::npos; }

TEST(Ehsctl, DrivesTheRigThroughItsCommandLine) {
  const ts::ScopedDir tmp;
  Services rig(tmp.path, "200", "supervisor_auto_run: false\n", 600.0, "pid");
  Ctl ctl{tmp.path, "200", rig.rig};

  ts::Output o = ctl({"status"});
  ASSERT_EQ(o.exit_code, 0) << o.text;
  o = ctl({"start"});
  EXPECT_EQ(o.exit_code, 3) << o.text;
  EXPECT_TRUE(has(o, "rejected: start: cannot start")) << o.text;
  EXPECT_TRUE(has(o, "arm first")) << o.text;
  o = ctl({"arm"});
  EXPECT_EQ(o.exit_code, 0) << o.text;
  EXPECT_TRUE(has(o, "accepted: arm")) << o.text;
  o = ctl({"--json", "start"});
  EXPECT_EQ(o.exit_code, 0) << o.text;
  EXPECT_TRUE(has(o, "\"accepted\":true")) << o.text;
  EXPECT_TRUE(has(o, "\"mode_after\":\"RUNNING\"")) << o.text;

  o = ctl({"watch", "--count", "3", "--period", "0.1"});
  EXPECT_EQ(o.exit_code, 0) << o.text;
  EXPECT_EQ(o.text.find('\x1b'), std::string::npos) << "plain text when not a terminal";
  std::size_t screens = 0;
  for (auto at = o.text.find("----\n"); at != std::string::npos; at = o.text.find("----\n", at + 1)) {
    ++screens;
  }
  EXPECT_EQ(screens, 3u) << o.text;
  EXPECT_TRUE(has(o, "mode RUNNING")) << o.text;
  EXPECT_TRUE(has(o, "error trend")) << o.text;
  EXPECT_TRUE(has(o, "ehs/valve_request")) << o.text;

  o = ctl({"switch", "narc"});
  EXPECT_EQ(o.exit_code, 0) << o.text;
  o = ctl({"--json", "status"});
  EXPECT_EQ(o.exit_code, 0) << o.text;
  EXPECT_TRUE(has(o, "\"active_law\":\"narc\"")) << o.text;
  EXPECT_TRUE(has(o, "\"law_switches\":1")) << o.text;

  EXPECT_EQ(ctl({"hold"}).exit_code, 0);
  o = ctl({"status"});
  EXPECT_TRUE(has(o, "HOLD (valve safe)")) << o.text;
  EXPECT_EQ(ctl({"start"}).exit_code, 0);
  EXPECT_EQ(ctl({"stop"}).exit_code, 0);
  EXPECT_EQ(ctl({"estop"}).exit_code, 0);
  o = ctl({"start"});
  EXPECT_EQ(o.exit_code, 3) << o.text;
  EXPECT_TRUE(has(o, "reset first")) << o.text;
  o = ctl({"faults"});
  EXPECT_EQ(o.exit_code, 0) << o.text;
  EXPECT_TRUE(has(o, "emergency stop")) << o.text;
  EXPECT_TRUE(has(ctl({"--json", "faults"}), "\"faults_latched\":1"));
  EXPECT_EQ(ctl({"reset"}).exit_code, 0);
  EXPECT_EQ(ctl({"arm"}).exit_code, 0);
  EXPECT_EQ(ctl({"start"}).exit_code, 0);
  o = ctl({"misses"});
  EXPECT_EQ(o.exit_code, 0) << o.text;
  EXPECT_TRUE(has(o, "missed valve requests")) << o.text;
  EXPECT_TRUE(has(ctl({"--json", "misses"}), "\"timing\":["));
  o = ctl({"status"});
  EXPECT_TRUE(has(o, "mode:        RUNNING")) << o.text;
  EXPECT_TRUE(rig.plant->running()) << "the scenario must outlast the test";
}

// The number after `"key":` in a JSON line, or -1.
long json_number(const std::string& text, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const auto at = text.find(k);
  return at == std::string::npos ? -1 : std::strtol(text.c_str() + at + k.size(), nullptr, 10);
}

// Issue 11, point 5: 20 ehsctl at once lost commands (4 of 20 said "no
// supervisor answered" and their commands never ran: the burst of acks
// overran the ack topic's history, docs/ehsctl.md "Concurrent commands").
// Now 20 switches and 20 status at once all answer, and each switch runs
// exactly once (law_switches grows by 20, not more: a re-sent command is
// de-duplicated by the supervisor).
TEST(Ehsctl, TwentyConcurrentCommandsAreAllAnsweredAndEachRunsOnce) {
  constexpr int kClients = 20;
  const ts::ScopedDir tmp;
  Services rig(tmp.path, "218", "supervisor_auto_run: false\n", 600.0, "narc");
  Ctl ctl{tmp.path, "218", rig.rig};
  ASSERT_EQ(ctl({"status"}).exit_code, 0);
  const long before = json_number(ctl({"--json", "status"}).text, "law_switches");
  ASSERT_GE(before, 0);
  std::vector<std::unique_ptr<ChildProcess>> clients;
  std::vector<std::string> logs;
  for (int i = 0; i < 2 * kClients; ++i) {
    const bool is_switch = i % 2 == 0;
    logs.push_back(tmp.path + "/burst" + std::to_string(i) + ".log");
    std::vector<std::string> argv = {EHSCTL_BIN, "--domain", "218", "--rig", rig.rig,
                                     "--timeout", "20"};
    if (is_switch) {
      argv.insert(argv.end(), {"switch", "narc"});
    } else {
      argv.push_back("status");
    }
    clients.push_back(std::make_unique<ChildProcess>("ehsctl", argv, logs.back()));
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (auto& c : clients) {
    while (!c->poll() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  int answered = 0;
  for (std::size_t i = 0; i < clients.size(); ++i) {
    ASSERT_TRUE(clients[i]->poll()) << "still running: " << logs[i];
    const bool ok = WIFEXITED(clients[i]->status()) && WEXITSTATUS(clients[i]->status()) == 0;
    EXPECT_TRUE(ok) << ts::read_text(logs[i]);
    const std::string text = ts::read_text(logs[i]);
    EXPECT_EQ(text.find("no supervisor answered"), std::string::npos) << text;
    if (ok) ++answered;
  }
  EXPECT_EQ(answered, 2 * kClients);
  const long after = json_number(ctl({"--json", "status"}).text, "law_switches");
  EXPECT_EQ(after - before, kClients) << "each switch runs exactly once";
}

// Issue 11, point 5: the fault history of an estop names its sender: the
// client name it carried (--client) and the participant it came from (GUID
// prefix and name, from SampleInfo and discovery), in `ehsctl faults` (text
// and JSON) and so in the status the recorder records.
TEST(Ehsctl, FaultHistoryOfAnEstopNamesItsClientAndParticipant) {
  const ts::ScopedDir tmp;
  Services rig(tmp.path, "219", "supervisor_auto_run: false\n", 600.0, "narc");
  Ctl ctl{tmp.path, "219", rig.rig};
  ASSERT_EQ(ctl({"status"}).exit_code, 0);
  ts::Output o = ctl({"--client", "night-shift-op", "estop"});
  ASSERT_EQ(o.exit_code, 0) << o.text;
  o = ctl({"faults"});
  EXPECT_EQ(o.exit_code, 0) << o.text;
  EXPECT_TRUE(has(o, "emergency stop")) << o.text;
  EXPECT_TRUE(has(o, "(command from night-shift-op, participant ")) << o.text;
  const auto at = o.text.find("participant ");
  ASSERT_NE(at, std::string::npos);
  // "01.0f.xx.xx.xx.xx.xx.xx.xx.xx.xx.xx (ehsctl)": 12 bytes of GUID prefix, then the name.
  const std::string who = o.text.substr(at + 12, 35 + 9);
  EXPECT_EQ(who.size(), 44u) << o.text;
  EXPECT_EQ(who.substr(35), " (ehsctl)") << o.text;
  for (std::size_t i = 2; i < 35; i += 3) EXPECT_EQ(who[i], '.') << who;
  o = ctl({"--json", "faults"});
  EXPECT_TRUE(has(o, "(command from night-shift-op, participant ")) << o.text;
  EXPECT_EQ(ctl({"--client", std::string(64, 'x'), "estop"}).exit_code, 2) << "longer than the IDL's string<64>";
}

TEST(Ehsctl, ExitCodesForUsageAndNoSupervisor) {
  const ts::ScopedDir tmp;
  ts::write_text(tmp.path + "/rig.pbtxt", "\n");
  Ctl ctl{tmp.path, "209", tmp.path + "/rig.pbtxt"};
  ts::Output o = ctl({"--timeout", "0.5", "status"});
  EXPECT_EQ(o.exit_code, 4) << o.text;
  EXPECT_TRUE(has(o, "no supervisor answered within 0.5 s on DDS domain 209")) << o.text;
  EXPECT_EQ(ctl({"--timeout", "0.5", "arm"}).exit_code, 4);
  o = ctl({"switch", "lqr"});
  EXPECT_EQ(o.exit_code, 2) << o.text;
  EXPECT_FALSE(has(o, "terminate")) << o.text;
  EXPECT_EQ(ctl({"frobnicate"}).exit_code, 2);
  EXPECT_EQ(ctl({}).exit_code, 2);
  o = ctl({"--help"});
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_TRUE(has(o, "watch")) << o.text;
  EXPECT_EQ(ctl({"switch", "--help"}).exit_code, 0);
  o = ts::run({EHSCTL_BIN, "--rig", tmp.path + "/missing.pbtxt", "status"}, tmp.path + "/bad.log");
  EXPECT_EQ(o.exit_code, 2) << o.text;
  EXPECT_TRUE(has(o, "configuration error")) << o.text;
}

// The SIGSTOP tests run the loop over UDP: a process stopped while it holds
// a lock of its Fast DDS 2.9.1 shared-memory port blocks every writer to it
// for up to the lock's 1 s timeout (seen in CI as a filter blocked 0.5 s and
// blamed "filter lost"; with data-sharing the timeout killed a peer, which
// StoppedPeer.* tests). These tests judge which cause the supervisor names,
// not the transport (docs/distributed-rig.md, "Known limits").
constexpr const char* kStoppedLoopTransport = "transport: UDP\n";

// SIGSTOP: the controller is alive as a process but its loop no longer
// asserts liveliness. Lockstep: the pending sample is answered safe; the
// fault latches and stays latched after SIGCONT.
TEST(SupervisorFaults, StoppedControllerInLockstepGoesSafeWithin5SamplesAndLatches) {
  const ts::ScopedDir tmp;
  // 20 s of plant time: lockstep runs at ~5000 samples/s, so the stop lands
  // mid-run even when `ehsctl status` takes a few hundred milliseconds.
  Services rig(tmp.path, "201", std::string("clock: LOCKSTEP\n") + kStoppedLoopTransport, 20.0,
               "narc");
  Ctl ctl{tmp.path, "201", rig.rig};
  ASSERT_EQ(ctl({"status"}).exit_code, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(rig.ctrl->pid(), SIGSTOP);
  rig.wait_plant(60);
  // Seen once in CI: the plant still running after 60 s, its log empty; the
  // supervisor's view and every log say where the loop stood.
  ASSERT_TRUE(rig.plant->exited_ok()) << ctl({"status"}).text << rig.logs();
  ::kill(rig.ctrl->pid(), SIGCONT);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ts::Output o = ctl({"status"});
  EXPECT_TRUE(has(o, "mode:        FAULT")) << o.text;
  EXPECT_TRUE(has(o, "controller lost")) << o.text;
  EXPECT_EQ(ctl({"start"}).exit_code, 3);
  const auto trace = ehs::services::read_plant_trace(tmp.path + "/plant.csv");
  const auto safe = static_cast<std::uint32_t>(ehs::msg::COMMAND_SAFE_NULL);
  std::size_t first_safe = trace.size();
  std::size_t last_fresh = 0;
  for (std::size_t k = 0; k < trace.size(); ++k) {
    if (trace[k].source == safe) {
      first_safe = k;
      break;
    }
    if (trace[k].fresh) last_fresh = k;
  }
  ASSERT_LT(first_safe, trace.size()) << "never safe";
  EXPECT_GT(last_fresh, 0u);
  EXPECT_LE(first_safe - last_fresh, 5u) << "5 ms of plant time";
  for (std::size_t k = first_safe; k < trace.size(); ++k) ASSERT_EQ(trace[k].u_applied_ma, 0.0) << k;
}

// A controller-lost fault latches until reset; reset, arm and start resume.
TEST(SupervisorFaults, ControllerLostFaultLatchesUntilResetAndReArmResumes) {
  const ts::ScopedDir tmp;
  Services rig(tmp.path, "207", std::string("supervisor_auto_run: false\n") + kStoppedLoopTransport,
               600.0, "narc");
  Ctl ctl{tmp.path, "207", rig.rig};
  ASSERT_EQ(ctl({"status"}).exit_code, 0);
  ASSERT_EQ(ctl({"arm"}).exit_code, 0);
  ASSERT_EQ(ctl({"start"}).exit_code, 0);
  ::kill(rig.ctrl->pid(), SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ts::Output o = ctl({"status"});
  EXPECT_TRUE(has(o, "mode:        FAULT (valve safe)")) << o.text;
  EXPECT_TRUE(has(o, "controller lost")) << o.text;
  ::kill(rig.ctrl->pid(), SIGCONT);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  o = ctl({"start"});
  EXPECT_EQ(o.exit_code, 3) << o.text;
  EXPECT_TRUE(has(o, "reset first")) << o.text;
  o = ctl({"status"});
  EXPECT_TRUE(has(o, "mode:        FAULT")) << "still latched with the controller back: " << o.text;
  EXPECT_EQ(ctl({"reset"}).exit_code, 0);
  EXPECT_EQ(ctl({"arm"}).exit_code, 0);
  o = ctl({"start"});
  EXPECT_EQ(o.exit_code, 0) << o.text;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  o = ctl({"--json", "status"});
  EXPECT_TRUE(has(o, "\"mode\":\"RUNNING\",\"active_law\":\"narc\",\"safe_state\":false")) << o.text;
  EXPECT_TRUE(has(ctl({"faults"}), "controller lost"));
}

// Test-only fault injection on the controller: NaN requests from t = 0.5 s.
TEST(SupervisorFaults, NanRequestsAreRejectedCountedAndLatchAFault) {
  const ts::ScopedDir tmp;
  Services rig(tmp.path, "202", "clock: LOCKSTEP\n", 1.0, "narc", {"--inject-nan-at-s", "0.5"});
  Ctl ctl{tmp.path, "202", rig.rig};
  rig.wait_plant(60);
  ASSERT_TRUE(rig.plant->exited_ok()) << rig.procs.log(ts::kPlantService);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ts::Output o = ctl({"--json", "status"});
  EXPECT_TRUE(has(o, "\"mode\":\"FAULT\"")) << o.text;
  EXPECT_TRUE(has(o, "non-finite")) << o.text;
  EXPECT_FALSE(has(o, "\"rejected_non_finite\":0,")) << o.text;
  const auto trace = ehs::services::read_plant_trace(tmp.path + "/plant.csv");
  for (const auto& row : trace) ASSERT_TRUE(std::isfinite(row.u_applied_ma)) << row.k;
}

// Issue 11, finding 2, through the paired writer: the real controller (test
// fault injection) sends the request for the sample at t = 0.5 s once with
// seq = 2^62. The supervisor rejects and counts it (never the newest: before
// the sequence guard every later request was stale, the lockstep loop stalled
// and the supervisor latched FAULT); the controller answers the plant's
// re-send with the true stamp and the run goes on to its end, RUNNING, no
// fault, the count in `ehsctl misses`.
TEST(SupervisorFaults, AWildRequestSequenceNumberIsRejectedCountedAndTheRigKeepsTracking) {
  const ts::ScopedDir tmp;
  Services rig(tmp.path, "208", "clock: LOCKSTEP\n", 1.0, "narc",
               {"--inject-seq-at-s", "0.5", "4611686018427387904"});
  Ctl ctl{tmp.path, "208", rig.rig};
  rig.wait_plant(60);
  ASSERT_TRUE(rig.plant->exited_ok()) << rig.procs.log(ts::kPlantService);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ts::Output o = ctl({"--json", "status"});
  EXPECT_TRUE(has(o, "\"mode\":\"RUNNING\"")) << o.text;
  EXPECT_TRUE(has(o, "\"faults_latched\":0,")) << o.text;
  EXPECT_TRUE(has(o, "\"out_of_sequence\":1}")) << o.text;
  o = ctl({"misses"});
  EXPECT_TRUE(has(o, "out of sequence on ehs/valve_request: 1 samples rejected by ehs-supervisor"))
      << o.text;
  EXPECT_NE(rig.procs.log(ts::kControllerService).find("TEST FAULT INJECTION: one request carries seq"),
            std::string::npos);
  const auto trace = ehs::services::read_plant_trace(tmp.path + "/plant.csv");
  ASSERT_EQ(trace.size(), 1000u);
  const auto from_request = static_cast<std::uint32_t>(ehs::msg::COMMAND_FROM_REQUEST);
  for (const auto& row : trace) ASSERT_EQ(row.source, from_request) << row.k;
}

// Out of range: 40 mA (4 x the limit) from t = 0.5 s.
TEST(SupervisorFaults, OutOfRangeRequestsAreRejectedAndCounted) {
  const ts::ScopedDir tmp;
  Services rig(tmp.path, "203", "clock: LOCKSTEP\n", 1.0, "narc",
               {"--inject-u-ma-at-s", "0.5", "40"});
  Ctl ctl{tmp.path, "203", rig.rig};
  rig.wait_plant(60);
  ASSERT_TRUE(rig.plant->exited_ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ts::Output o = ctl({"--json", "status"});
  EXPECT_TRUE(has(o, "out of range")) << o.text;
  EXPECT_FALSE(has(o, "\"rejected_out_of_range\":0,")) << o.text;
  const auto trace = ehs::services::read_plant_trace(tmp.path + "/plant.csv");
  for (const auto& row : trace) ASSERT_LE(std::fabs(row.u_applied_ma), 10.0) << row.k;
}

// ehs-rig run (auto-run) with a scenario changed by `edit`; the rig's CSV rows
// as numbers (columns of ehs-sim's --out: t, xd, x1, x2, p1, p2, u, ...).
template <class Edit>
std::vector<std::vector<double>> rig_rows(const std::string& dir, const char* domain, Edit edit) {
  ehs::config::Scenario sc = ehs::config::load_scenario("condition1_nominal.pbtxt");
  ehs::config::apply_gains_preset(ehs::config::gains_preset_file("stable"), &sc);
  sc.set_duration_s(4.0);
  edit(sc);
  std::string text;
  google::protobuf::TextFormat::PrintToString(sc, &text);
  ts::write_text(dir + "/scenario.pbtxt", text);
  const ts::Output o = ts::run({ts::bin("ehs-rig"), "run", dir + "/scenario.pbtxt", "--domain",
                                domain, "--out", dir + "/rig.csv"},
                               dir + "/rig.log");
  EXPECT_EQ(o.exit_code, 0) << o.text;
  std::vector<std::vector<double>> rows;
  std::ifstream in(dir + "/rig.csv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) r.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(r);
  }
  return rows;
}

constexpr std::size_t kX1 = 2, kP1 = 4, kP2 = 5, kU = 6;

// A bad reference (0.3 m, past the 0.25 m end stops): the supervisor's soft
// stroke limit stops the piston inside the stroke.
TEST(SupervisorFaults, BadReferenceStopsThePistonInsideTheStrokeInTheRig) {
  const ts::ScopedDir tmp;
  const auto rows = rig_rows(tmp.path, "205", [](ehs::config::Scenario& s) {
    s.mutable_reference()->mutable_sine()->set_amplitude_m(0.3);
  });
  ASSERT_GT(rows.size(), 3000u);
  double max_x = 0.0;
  for (const auto& r : rows) max_x = std::max(max_x, std::fabs(r[kX1]));
  EXPECT_GT(max_x, 0.23);
  EXPECT_LT(max_x, 0.245) << "past the soft limit 0.24 m";
}

// A low chamber pressure limit: while a chamber is at it, no command pushes it further.
TEST(SupervisorFaults, PressureLimitInTheRig) {
  const ts::ScopedDir tmp;
  const double limit = 3.0e6;
  const auto rows = rig_rows(tmp.path, "206", [&](ehs::config::Scenario& s) {
    s.mutable_supervisor()->mutable_pressure()->set_max_pressure_pa(limit);
  });
  ASSERT_GT(rows.size(), 3000u);
  std::size_t at_limit = 0;
  for (const auto& r : rows) {
    if (r[kP2] >= limit) {
      ++at_limit;
      EXPECT_GE(r[kU], 0.0) << "t=" << r[0];
    }
    if (r[kP1] >= limit) {
      ++at_limit;
      EXPECT_LE(r[kU], 0.0) << "t=" << r[0];
    }
  }
  EXPECT_GT(at_limit, 0u) << "the limit was never reached: the test proves nothing";
}

}  // namespace
