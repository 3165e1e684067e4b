// Real time: a SIGSTOPped controller (alive as a process, silent on the
// topics) is answered by the supervisor's miss policy: the valve is in its
// safe state within 10 ms (10 samples) of the last answered sample, and the
// fault latches when the DDS liveliness of its requests expires.
#include <signal.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "hand_started_rig.h"
#include "integration_helpers.h"
#include "services/app/trace_files.h"
#include "services/topics/command_source.h"

namespace ts = ehs::services::testing_support;
using ehs::services::ChildProcess;

namespace {

TEST(SupervisorRealTime, StoppedControllerGoesSafeWithin10MsAndTheFaultLatches) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string scenario = ts::scenario_file(dir, "condition1_nominal.pbtxt", 3.0);
  ts::write_text(dir + "/rig.pbtxt", "clock: REAL_TIME\n");
  ts::HandStartedRig services(dir, scenario, dir + "/rig.pbtxt", "204");
  services.start_all({{ts::kPlantService, {"--trace-out", dir + "/plant.csv"}}});
  ChildProcess& ctrl = services.process(ts::kControllerService);
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  ::kill(ctrl.pid(), SIGSTOP);
  services.wait_ended(ts::kPlantService, 30);
  ::kill(ctrl.pid(), SIGCONT);
  ASSERT_TRUE(services.process(ts::kPlantService).exited_ok()) << services.logs();
  services.stop_all(std::chrono::milliseconds(3000));
  const std::string sup_log = services.log(ts::kSupervisorService);
  EXPECT_NE(sup_log.find("safe state: controller stale"), std::string::npos) << sup_log;
  EXPECT_NE(sup_log.find("[FAULT]"), std::string::npos) << sup_log;

  const auto trace = ehs::services::read_plant_trace(dir + "/plant.csv");
  const auto safe = static_cast<std::uint32_t>(ehs::msg::COMMAND_SAFE_NULL);
  // The last sample the controller answered, then the first safe answer after
  // it (a loaded machine may cause earlier, recovered misses: they do not count).
  std::size_t last_fresh = 0;
  for (std::size_t k = 0; k < trace.size(); ++k) {
    if (trace[k].fresh && ehs::services::is_request_source(trace[k].source)) last_fresh = k;
  }
  std::size_t first_safe = trace.size();
  for (std::size_t k = last_fresh; k < trace.size(); ++k) {
    if (trace[k].source == safe && trace[k].fresh) {
      first_safe = k;
      break;
    }
  }
  ASSERT_LT(first_safe, trace.size()) << "never safe";
  EXPECT_GT(last_fresh, 1000u) << "the controller answered before the stop";
  EXPECT_LE(first_safe - last_fresh, 10u) << "10 ms of real time at 1 kHz";
  for (std::size_t k = first_safe; k < trace.size(); ++k) ASSERT_EQ(trace[k].u_applied_ma, 0.0) << k;
}

}  // namespace
