// Issue 11: a loop process that is stopped (SIGSTOP, a debugger, a frozen
// cgroup) takes no peer down on the default one-host rig.
//
// Why it could: a Fast DDS 2.9.1 writer wakes a data-sharing reader through
// an interprocess condition whose lock it holds across the wake-up syscall
// (RobustInterprocessCondition::notify_all), so a writer stopped there keeps
// the reader's lock. The reader's data-sharing listener thread then waits for
// it, and after boost's 1 s timeout throws "Interprocess mutex timeout when
// locking" on a Fast DDS thread that catches nothing: std::terminate (a core
// of such an ehs-supervisor: the throw under DataSharingListener::run). The
// shared-memory transport takes the same lock but catches the timeout on
// both sides, so transport SHARED_MEMORY no longer uses data-sharing
// (idl/ehs_rig.proto, DATA_SHARING opts in).
//
// The test stops the controller of a running lockstep rig again and again,
// each time past the lock timeout, and after each stop every other service
// must still be running. The control: EHS_STOPPED_PEER_TRANSPORT=DATA_SHARING
// runs the same test with data-sharing, and there it failed in 2 of 3 runs
// (the supervisor died in stop 9, the filter in stop 3; docs/distributed-rig.md,
// "Known limits").
// Domain 215.
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "hand_started_rig.h"
#include "integration_helpers.h"
#include "status_watch.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;

constexpr const char* kDomain = "215";
constexpr int kDomainId = 215;
constexpr int kStops = 16;
// Longer than boost's lock timeout in Fast DDS 2.9.1 (1 s), so that a lock
// the stopped process holds times out while it is stopped.
constexpr auto kStopped = std::chrono::milliseconds(1300);
constexpr auto kRunningBetweenStops = std::chrono::milliseconds(200);

std::string transport_under_test() {
  const char* t = std::getenv("EHS_STOPPED_PEER_TRANSPORT");
  return t != nullptr && *t != '\0' ? t : "SHARED_MEMORY";
}

// One of the supervisor's loop verdicts (docs/supervisor.md, the fault
// table): the controller stalled or lost, or the plant or the filter lost.
bool is_loop_verdict(const std::string& reason) {
  for (const char* v : {"controller stalled", "controller lost", "plant lost", "filter lost"}) {
    if (reason.find(v) != std::string::npos) return true;
  }
  return false;
}

TEST(StoppedPeer, AControllerStoppedAgainAndAgainTakesNoPeerDownOnSharedMemory) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string rig_text = "clock: LOCKSTEP\ntransport: " + transport_under_test() +
                               "\nlocalhost_only: true\n";
  const std::string rig = dir + "/rig.pbtxt";
  ts::write_text(rig, rig_text);
  config::Scenario scen = config::load_scenario("condition1_nominal.pbtxt");
  scen.set_duration_s(3000.0);  // runs through every stop
  const ts::StatusWatch watch(rig_text, kDomainId, "stopped-peer-test");
  ts::HandStartedRig services(dir, ts::write_scenario(dir, scen), rig, kDomain);
  services.start_all();
  const bool running = watch.wait(60, [](const msg::SupervisorStatus& s) {
    return s.mode() == msg::MODE_RUNNING && s.last_sample_time_s() > 0.5;
  });
  ASSERT_TRUE(running) << "the rig did not run\n" << services.logs();

  ChildProcess& controller = services.process(ts::kControllerService);
  for (int stop = 1; stop <= kStops; ++stop) {
    ::kill(controller.pid(), SIGSTOP);
    std::this_thread::sleep_for(kStopped);
    ::kill(controller.pid(), SIGCONT);
    std::this_thread::sleep_for(kRunningBetweenStops);
    for (const char* peer : {ts::kPlantService, ts::kFilterService, ts::kSupervisorService}) {
      if (!services.process(peer).running()) {
        services.stop_all();
        FAIL() << peer << " died during stop " << stop << " of the controller (transport "
               << transport_under_test() << ")\n"
               << services.logs();
      }
    }
  }
  // The supervisor judged the stop as a loop fault, and still answers. Which
  // process it names is not this test's business: a controller stopped while
  // it holds the lock of the supervisor's shared-memory port (it was pushing
  // a valve request) leaves that port deaf to every sender, the plant's
  // samples included, and the supervisor hears what a plant killed after its
  // valve command looks like: "plant lost" (seen once in 80 sequential
  // integration tests, 2026-12-17).
  // docs/distributed-rig.md, "Known limits"; the tests that judge the cause of
  // a stopped controller run over UDP (SupervisorFaults.StoppedController...).
  const bool faulted = watch.wait(5, [&](const msg::SupervisorStatus&) {
    return watch.fault_ns().has_value();
  });
  EXPECT_TRUE(faulted) << watch.describe();
  EXPECT_TRUE(is_loop_verdict(watch.fault_reason())) << watch.fault_reason();
  const ts::Output status = ts::run({EHSCTL_BIN, "--domain", kDomain, "--rig", rig, "status"},
                                    dir + "/ehsctl.log", 30);
  EXPECT_EQ(status.exit_code, 0) << status.text;
  EXPECT_NE(status.text.find("mode:        FAULT"), std::string::npos) << status.text;
  services.stop_all();
}

}  // namespace
}  // namespace ehs::services
