// Multi-process tests of the distributed rig in lockstep (ctest label
// `integration`): the real executables over Fast DDS, each test on its own
// domain.
#include <sched.h>
#include <sys/wait.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "hand_started_rig.h"
#include "integration_helpers.h"
#include "kill_helpers.h"
#include "participant_watcher.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;

// ehs-rig run in lockstep gives the byte-identical trace of ehs-sim run. Its
// loop travels by shared memory alone (services/pubsub/locator_preference.h):
// Fast DDS 2.9.1 would also send each sample over UDP loopback to a reader
// that announces both (5.4 datagrams per step, docs/security.md), so fewer
// datagrams than steps means only discovery and the state topics' few.
void expect_rig_equals_sim(const char* condition, int domain, bool noisy) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  std::vector<std::string> sim_args = {ts::sim_bin(), "run", "--scenario", condition,
                                       "--controller", "narc", "--out", dir + "/sim.csv"};
  std::vector<std::string> rig_args = {ts::bin("ehs-rig"), "run", condition, "--controller",
                                       "narc", "--domain", std::to_string(domain), "--out",
                                       dir + "/rig.csv"};
  if (noisy) {
    sim_args.push_back("--noise");
    rig_args.push_back("--noise");
  }
  const ts::Output sim = ts::run(sim_args, dir + "/sim.log");
  ASSERT_EQ(sim.exit_code, 0) << sim.text;
  const unsigned long long datagrams_before = ts::udp_datagrams_received();
  const ts::Output rig = ts::run(rig_args, dir + "/rig.log");
  const unsigned long long datagrams = ts::udp_datagrams_received() - datagrams_before;
  ASSERT_EQ(rig.exit_code, 0) << rig.text;
  EXPECT_LT(datagrams, 20000u) << datagrams << " UDP datagrams in a lockstep run of 20 000 steps";
  const std::string a = ts::read_text(dir + "/sim.csv");
  const std::string b = ts::read_text(dir + "/rig.csv");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(std::count(b.begin(), b.end(), '\n'), 20001);  // header + 20 000 samples
  EXPECT_TRUE(a == b) << "the rig's trace differs from ehs-sim's (" << dir << ")";
  // And the metrics line is the one ehs-sim prints.
  const auto metrics_line = [](const std::string& text) {
    const auto at = text.find(" narc: M = ");
    return at == std::string::npos ? std::string() : text.substr(at, text.find('\n', at) - at);
  };
  EXPECT_EQ(metrics_line(rig.text), metrics_line(sim.text));
  EXPECT_FALSE(metrics_line(rig.text).empty()) << rig.text;
}

TEST(RigIntegration, LockstepNarcEqualsEhsSimBitForBitCondition1) {
  expect_rig_equals_sim("condition1_nominal.pbtxt", 150, false);
}
TEST(RigIntegration, LockstepNarcEqualsEhsSimBitForBitCondition2) {
  expect_rig_equals_sim("condition2_sudden_load.pbtxt", 151, false);
}
TEST(RigIntegration, LockstepNarcEqualsEhsSimBitForBitCondition3WithNoise) {
  expect_rig_equals_sim("condition3_variation_load.pbtxt", 152, true);
}

// A scenario's law_switch list runs in the rig too (before, the rig ignored
// it), through the supervisor, at the same sample as in ehs-sim: the lockstep
// trace equals ehs-sim's bit for bit, and differs from the run without them.
TEST(RigIntegration, LockstepScheduledLawSwitchesEqualEhsSimBitForBit) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string plain = ts::scenario_file(dir, "condition2_sudden_load.pbtxt", 3.0);
  std::string text = ts::read_text(plain);
  ts::write_text(dir + "/plain.pbtxt", text);
  text += "law_switch { time_s: 0.8 law: \"pid\" }\n"
          "law_switch { time_s: 1.6 law: \"narc\" keep_estimates: false }\n"
          "law_switch { time_s: 2.2 law: \"drc\" }\n";
  const std::string switching = dir + "/switching.pbtxt";
  ts::write_text(switching, text);
  const ts::Output sim = ts::run({ts::sim_bin(), "run", "--scenario", switching, "--controller",
                                  "narc", "--out", dir + "/sim.csv"},
                                 dir + "/sim.log");
  ASSERT_EQ(sim.exit_code, 0) << sim.text;
  const ts::Output unswitched = ts::run({ts::sim_bin(), "run", "--scenario", dir + "/plain.pbtxt",
                                         "--controller", "narc", "--out", dir + "/plain.csv"},
                                        dir + "/plain.log");
  ASSERT_EQ(unswitched.exit_code, 0) << unswitched.text;
  const ts::Output rig = ts::run({ts::bin("ehs-rig"), "run", switching, "--controller", "narc",
                                  "--domain", "153", "--out", dir + "/rig.csv"},
                                 dir + "/rig.log");
  ASSERT_EQ(rig.exit_code, 0) << rig.text;
  const std::string a = ts::read_text(dir + "/sim.csv");
  const std::string b = ts::read_text(dir + "/rig.csv");
  EXPECT_EQ(std::count(b.begin(), b.end(), '\n'), 3001);
  EXPECT_TRUE(a == b) << "the rig's trace with scheduled switches differs from ehs-sim's (" << dir
                      << ")";
  EXPECT_FALSE(a == ts::read_text(dir + "/plain.csv")) << "the switches changed nothing";
}

// Started by hand: supervisor, filter and plant first, the controller 1.5 s
// later. The plant re-sends sample 0 until the chain answers; the run equals
// a normal one exactly.
TEST(RigIntegration, LateStartedControllerJoinsAndTheRigProceeds) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string scenario = ts::scenario_file(dir, "condition2_sudden_load.pbtxt", 2.0);
  const std::string rig = dir + "/rig.pbtxt";
  ts::write_text(rig, "");  // the defaults
  const std::string domain = "155";
  ts::HandStartedRig services(dir, scenario, rig, domain);
  services.start(ts::kSupervisorService);
  services.start(ts::kFilterService);
  ChildProcess& plant = services.start(ts::kPlantService, {"--trace-out", dir + "/late.csv"});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_TRUE(plant.running()) << "the plant must wait for the chain";
  services.start(ts::kControllerService, {"--controller", "narc"});
  services.wait_ended(ts::kPlantService, 60);
  ASSERT_TRUE(plant.exited_ok()) << plant.describe() << "\n" << services.logs();
  for (const char* name : {ts::kSupervisorService, ts::kFilterService, ts::kControllerService}) {
    ChildProcess& p = services.process(name);
    p.stop(std::chrono::milliseconds(5000));
    EXPECT_TRUE(p.exited_ok()) << p.name() << " " << p.describe();
  }
  // Sample 0 was re-sent while the controller was missing, and answered from the cache.
  EXPECT_GT(ts::count_before(services.log(ts::kFilterService), " duplicate"), 0)
      << services.log(ts::kFilterService);

  // The same scenario through the launcher, everything started at once.
  const ts::Output normal = ts::run({ts::bin("ehs-rig"), "run", scenario, "--domain", domain,
                                     "--keep", dir + "/normal"},
                                    dir + "/normal.log");
  ASSERT_EQ(normal.exit_code, 0) << normal.text;
  EXPECT_EQ(ts::read_text(dir + "/late.csv"), ts::read_text(dir + "/normal/plant.csv"));
}

TEST(RigIntegration, BadConfigIsRefusedBeforeJoiningTheDomain) {
  const int domain = 156;
  ts::ParticipantWatcher watcher(domain);
  ASSERT_TRUE(watcher.ok());
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  ts::write_text(dir + "/bad_rig.pbtxt", "clock: REAL_TIME\ntiming {\n  liveliness_lease_s: -1\n}\n");
  ts::write_text(dir + "/bad_scenario.pbtxt", "duration_s: 20\nsample_tim_s: 0.001\n");
  // Valid as a file, but no machine here has CPU 1023.
  ts::write_text(dir + "/far_cpu.pbtxt", "cpu_affinity { service: \"ehs-filter\" cpus: 1023 }\n");
  const std::string d = std::to_string(domain);
  struct Case {
    std::vector<std::string> argv;
    std::vector<std::string> says;
  };
  const std::vector<Case> cases = {
      {{ts::bin("ehs-plant"), "--rig", dir + "/bad_rig.pbtxt", "--domain", d},
       {"configuration error", "bad_rig.pbtxt", ":3", "timing.liveliness_lease_s", "-1"}},
      {{ts::bin("ehs-filter"), "--scenario", dir + "/bad_scenario.pbtxt", "--domain", d},
       {"configuration error", "bad_scenario.pbtxt", "sample_tim_s"}},
      {{ts::bin("ehs-controller"), "--controller", "lqr", "--domain", d},
       {"configuration error", "lqr"}},
      {{ts::bin("ehs-supervisor"), "--qos", dir + "/missing.xml", "--domain", d},
       {"configuration error", "missing.xml"}},
      {{ts::bin("ehs-supervisor"), "--domain", "999"}, {"configuration error", "domain_id", "999"}},
      {{ts::bin("ehs-rig"), "run", "condition1_nominal.pbtxt", "--rig", dir + "/bad_rig.pbtxt",
        "--domain", d},
       {"configuration error", "timing.liveliness_lease_s"}},
      {{ts::bin("ehs-rig"), "run", dir + "/bad_scenario.pbtxt", "--domain", d},
       {"configuration error", "sample_tim_s"}},
      {{ts::bin("ehs-filter"), "--rig", dir + "/far_cpu.pbtxt", "--domain", d},
       {"configuration error", "cpu_affinity of ehs-filter: CPU 1023 is not available"}},
      {{ts::bin("ehs-rig"), "run", "condition1_nominal.pbtxt", "--rig", dir + "/far_cpu.pbtxt",
        "--domain", d},
       {"configuration error", "far_cpu.pbtxt", "CPU 1023 is not available"}},
  };
  int n = 0;
  for (const Case& c : cases) {
    const ts::Output out = ts::run(c.argv, dir + "/out" + std::to_string(n++) + ".log", 30);
    EXPECT_EQ(out.exit_code, 2) << c.argv.front() << ": " << out.text;
    for (const std::string& s : c.says) {
      EXPECT_NE(out.text.find(s), std::string::npos) << c.argv.front() << " lacks " << s << ":\n"
                                                     << out.text;
    }
    EXPECT_EQ(out.text.find("started"), std::string::npos) << out.text;  // ehs-rig started nothing
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(watcher.seen(), 0) << "a process with a bad config joined the domain";

  // The watcher does see a service whose config is good (the check can fail).
  const ts::Output good = ts::run({ts::bin("ehs-filter"), "--domain", d, "--duration", "0.5"},
                                  dir + "/good.log", 30);
  EXPECT_EQ(good.exit_code, 0) << good.text;
  EXPECT_GE(watcher.seen(), 1);
}

TEST(RigIntegration, ServicesStopCleanlyOnSigtermAndSigint) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  int n = 0;
  for (const char* svc : {"ehs-plant", "ehs-filter", "ehs-controller", "ehs-supervisor"}) {
    for (int sig : {SIGTERM, SIGINT}) {
      ChildProcess p(svc, {ts::bin(svc), "--domain", "158"}, dir + "/" + std::to_string(n++) + ".log");
      std::this_thread::sleep_for(std::chrono::milliseconds(400));
      ASSERT_TRUE(p.running()) << svc;
      p.signal(sig);
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
      while (p.running() && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      EXPECT_TRUE(p.exited_ok()) << svc << " on signal " << sig << ": " << p.describe();
    }
  }
}

// One line of /proc/PID/task/TID/status ("Cpus_allowed_list:\t1" -> "1").
std::string task_status(const std::string& task_dir, const std::string& key) {
  const std::string text = ts::read_text(task_dir + "/status");
  const auto at = text.find(key + ":");
  if (at == std::string::npos) return "";
  auto start = text.find_first_not_of(" \t", at + key.size() + 1);
  return text.substr(start, text.find('\n', start) - start);
}

// Field 41 of /proc/PID/task/TID/stat: the thread's scheduling policy.
int task_policy(const std::string& task_dir) {
  const std::string text = ts::read_text(task_dir + "/stat");
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::string field;
  for (int i = 3; i <= 41 && rest >> field; ++i) {
  }
  return std::stoi(field);
}

// cpu_affinity pins every thread of a service, the DDS ones included; with
// realtime_priority the threads that carry the loop run SCHED_FIFO
// (services/app/realtime_priority.h).
TEST(RigIntegration, PinnedServiceRunsEveryThreadOnItsCpuAndFifoOnlyWhereTheLoopIs) {
  cpu_set_t mine;
  CPU_ZERO(&mine);
  ASSERT_EQ(sched_getaffinity(0, sizeof mine, &mine), 0);
  int cpu = -1;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &mine)) cpu = c;
  }
  ASSERT_GE(cpu, 0);
  // With data-sharing the readers' listeners carry the loop and the
  // participant's own threads stay normal; on the shared-memory transport
  // (the default) its receive threads carry the loop, so every thread is FIFO.
  for (const bool data_sharing : {false, true}) {
    SCOPED_TRACE(data_sharing ? "DATA_SHARING" : "SHARED_MEMORY");
    const ts::ScopedDir tmp;
    const std::string& dir = tmp.path;
    ts::write_text(dir + "/pinned.pbtxt",
                   std::string("clock: REAL_TIME\nrealtime_priority: 10\n") +
                       (data_sharing ? "transport: DATA_SHARING\n" : "") +
                       "cpu_affinity { service: \"ehs-filter\" cpus: " + std::to_string(cpu) +
                       " }\n");
    ChildProcess filter("ehs-filter",
                        {ts::bin("ehs-filter"), "--rig", dir + "/pinned.pbtxt", "--domain", "164"},
                        dir + "/filter.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // participant and readers exist
    ASSERT_TRUE(filter.running()) << ts::read_text(dir + "/filter.log");
    const std::string proc = "/proc/" + std::to_string(filter.pid()) + "/task";
    int threads = 0, fifo = 0, normal = 0;
    for (const auto& task : std::filesystem::directory_iterator(proc)) {
      ++threads;
      EXPECT_EQ(task_status(task.path(), "Cpus_allowed_list"), std::to_string(cpu)) << task.path();
      const int policy = task_policy(task.path());
      fifo += policy == SCHED_FIFO ? 1 : 0;
      normal += policy == SCHED_OTHER ? 1 : 0;
    }
    EXPECT_GE(threads, 4) << "the DDS threads exist";
    const std::string log_now = ts::read_text(dir + "/filter.log");
    if (log_now.find("real-time scheduling refused") == std::string::npos) {
      EXPECT_EQ(task_policy(proc + "/" + std::to_string(filter.pid())), SCHED_FIFO) << "the loop thread";
      if (data_sharing) {
        EXPECT_GE(normal, 1) << "the participant's threads keep normal scheduling";
        EXPECT_GE(fifo, 1);
      } else {
        EXPECT_EQ(normal, 0) << "the transport's receive threads carry the loop";
        EXPECT_EQ(fifo, threads);
      }
    }
    filter.signal(SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (filter.running() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_TRUE(filter.exited_ok()) << filter.describe();
  }
}

// Lockstep with the DDS deadline asked for (RigTiming.lockstep_deadline):
// every endpoint offers and requests it, so the loop still matches and the
// run is still ehs-sim's.
TEST(RigIntegration, LockstepWithTheDdsDeadlineGivesTheSameRun) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string scenario = ts::scenario_file(dir, "condition1_nominal.pbtxt", 1.0);
  ts::write_text(dir + "/rig.pbtxt", "clock: LOCKSTEP\ntiming { lockstep_deadline: true }\n");
  const ts::Output rig = ts::run({ts::bin("ehs-rig"), "run", scenario, "--rig", dir + "/rig.pbtxt",
                                  "--domain", "165", "--out", dir + "/rig.csv"},
                                 dir + "/rig.log");
  ASSERT_EQ(rig.exit_code, 0) << rig.text;
  const ts::Output sim = ts::run({ts::sim_bin(), "run", "--scenario", scenario, "--controller",
                                  "narc", "--out", dir + "/sim.csv"},
                                 dir + "/sim.log");
  ASSERT_EQ(sim.exit_code, 0) << sim.text;
  EXPECT_TRUE(ts::read_text(dir + "/rig.csv") == ts::read_text(dir + "/sim.csv"));
}

// Real time without the DDS deadline (RigTiming.realtime_deadline: false):
// every endpoint drops it, so the loop still matches, the run goes on to its
// end, and no hop counts a DDS deadline miss (the own watchdog still counts).
TEST(RigIntegration, RealTimeWithoutTheDdsDeadlineRunsAndCountsNoDdsMiss) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  config::Scenario scen = config::load_scenario("condition1_nominal.pbtxt");
  scen.set_duration_s(2.0);
  // A loaded host's late requests and pauses are not this test's subject.
  ts::never_escalate_misses(scen);
  ts::set_lost_periods(scen, 1000);
  const std::string scenario = ts::write_scenario(dir, scen);
  ts::write_text(dir + "/rig.pbtxt", "clock: REAL_TIME\ntiming { realtime_deadline: false }\n");
  const ts::Output rig = ts::run({ts::bin("ehs-rig"), "run", scenario, "--rig", dir + "/rig.pbtxt",
                                  "--domain", "168"},
                                 dir + "/rig.log");
  ASSERT_EQ(rig.exit_code, 0) << rig.text;
  std::istringstream lines(rig.text);
  int hops = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.find(" received, ") == std::string::npos) continue;
    ++hops;
    EXPECT_NE(line.find("DDS deadline misses 0 requested / 0 offered,"), std::string::npos) << line;
  }
  EXPECT_EQ(hops, 5) << rig.text;  // the five loop inputs' reports
}

// Lockstep over UDP with a discovery server started by the launcher, on a
// port of its own: the same numbers as ehs-sim.
TEST(RigIntegration, DiscoveryServerModeGivesTheSameRun) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string scenario = ts::scenario_file(dir, "condition1_nominal.pbtxt", 2.0);
  ts::write_text(dir + "/rig.pbtxt",
                 "clock: LOCKSTEP\ntransport: UDP\n"
                 "discovery { mode: SERVER server_address: \"127.0.0.1\" server_port: 21157 }\n");
  const ts::Output rig = ts::run({ts::bin("ehs-rig"), "run", scenario, "--rig", dir + "/rig.pbtxt",
                                  "--domain", "157", "--out", dir + "/rig.csv"},
                                 dir + "/rig.log");
  ASSERT_EQ(rig.exit_code, 0) << rig.text;
  EXPECT_NE(rig.text.find("started fast-discovery-server"), std::string::npos) << rig.text;
  const ts::Output sim = ts::run({ts::sim_bin(), "run", "--scenario", scenario, "--controller",
                                  "narc", "--out", dir + "/sim.csv"},
                                 dir + "/sim.log");
  ASSERT_EQ(sim.exit_code, 0) << sim.text;
  EXPECT_TRUE(ts::read_text(dir + "/rig.csv") == ts::read_text(dir + "/sim.csv"));
}

}  // namespace
}  // namespace ehs::services

namespace ehs::services {
namespace {

// Lockstep: the pending sample waits lockstep_stall_timeout_s for its
// request, then the supervisor answers it with the null command; the loop
// goes on with the valve closed (issue 4's target: safe within 5 ms of plant
// time; plant time does not move while the sample waits).
TEST(RigIntegration, KilledControllerInLockstepIsDetectedAndTheValveGoesSafe) {
  const ts::KillRun r = ts::kill_controller("clock: LOCKSTEP\n", 159, 20.0, 0.5);
  ts::expect_safe_after_kill(r, 5);
  EXPECT_NE(r.supervisor_log.find("controller stalled"), std::string::npos) << r.supervisor_log;
  EXPECT_EQ(r.supervisor_log.find("controller lost: liveliness"), std::string::npos)
      << "lockstep carries no liveliness lease by default:\n" << r.supervisor_log;
}

// timing.lockstep_liveliness: the supervisor hears the controller's
// liveliness expire instead, one lease after the kill.
TEST(RigIntegration, KilledControllerInLockstepWithLivelinessIsLivelinessLost) {
  const ts::KillRun r = ts::kill_controller(
      "clock: LOCKSTEP\ntiming { lockstep_liveliness: true }\n", 163, 20.0, 0.5);
  ts::expect_safe_after_kill(r, 5);
  EXPECT_NE(r.supervisor_log.find("controller lost: liveliness"), std::string::npos)
      << r.supervisor_log;
}

}  // namespace
}  // namespace ehs::services

namespace ehs::services {
namespace {

// A topic that never delivers its first sample: each service says which one
// and exits with status 3 after the rig's startup timeout.
TEST(RigIntegration, StartupTimeoutNamesTheMissingTopic) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  ts::write_text(dir + "/rig.pbtxt", "timing { startup_timeout_s: 0.5 }\n");
  struct Case {
    const char* service;
    const char* says;
  };
  for (const Case& c : {Case{"ehs-plant", "no ehs/valve_command for sample 0 within 0.5 s"},
                        Case{"ehs-filter", "no ehs/sensor_sample within 0.5 s"},
                        Case{"ehs-controller", "no ehs/filtered_state within 0.5 s"},
                        Case{"ehs-supervisor", "within 0.5 s"}}) {
    const ts::Output out = ts::run({ts::bin(c.service), "--rig", dir + "/rig.pbtxt", "--domain", "160"},
                                   dir + "/" + c.service + ".log", 30);
    EXPECT_EQ(out.exit_code, 3) << c.service << ": " << out.text;
    EXPECT_NE(out.text.find(c.says), std::string::npos) << c.service << ": " << out.text;
  }
}

}  // namespace
}  // namespace ehs::services
