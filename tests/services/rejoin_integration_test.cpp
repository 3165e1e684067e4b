// Rejoining a running rig with the real executables over Fast DDS (issue 5):
// a supervisor SIGKILLed and started again into a running lockstep rig comes
// up in STANDBY and forwards nothing until `ehsctl arm` + `ehsctl start`; a
// filter whose peers vanished leaves with code 5 (RigTiming.exit_when_cut_off_s).
// UDP, not shared memory: a process killed while it holds a Fast DDS 2.9
// shared-memory port lock makes its peers abort (idl/ehs_rig.proto).
// Domains 216-217.
#include <signal.h>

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
#include "services/topics/command_source.h"
#include "services/nodes/plant_node.h"

namespace ts = ehs::services::testing_support;
using ehs::services::ChildProcess;

namespace {

constexpr const char* kLockstepUdp = "clock: LOCKSTEP\ntransport: UDP\n";

// "key":"value" or "key":number in ehsctl's one-line JSON, as text.
std::string json_value(const std::string& text, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const auto at = text.rfind(k);
  if (at == std::string::npos) return "";
  auto start = at + k.size();
  if (start < text.size() && text[start] == '"') {
    const auto end = text.find('"', start + 1);
    return text.substr(start + 1, end - start - 1);
  }
  const auto end = text.find_first_of(",}", start);
  return text.substr(start, end - start);
}

using Ctl = ts::EhsctlRunner;

// Polls `ehsctl --json status` until pred holds (true) or timeout_s passed.
template <class Pred>
bool wait_status(Ctl& ctl, double timeout_s, Pred pred, ts::Output* last) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    *last = ctl.status();
    if (last->exit_code == 0 && pred(last->text)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return false;
}

double number(const std::string& text, const std::string& key) {
  const std::string v = json_value(text, key);
  return v.empty() ? -1.0 : std::stod(v);
}

TEST(RejoinIntegration, SupervisorRestartedIntoARunningLockstepRigWaitsInStandbyUntilArmAndStart) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string domain = "216";
  // Long enough that the lockstep plant (as fast as the loop answers) is
  // still running when the test arms and starts; stopped at the end.
  const std::string scenario = ts::scenario_file(dir, "condition1_nominal.pbtxt", 600.0);
  const std::string rig = dir + "/rig.pbtxt";
  ts::write_text(rig, kLockstepUdp);
  ts::HandStartedRig services(dir, scenario, rig, domain);
  services.start_all({{ts::kPlantService, {"--trace-out", dir + "/plant.csv"}}});
  Ctl ctl{dir, domain, rig};
  ts::Output o;

  // Auto-run from sample 0, well past the 0.1 s join window.
  ASSERT_TRUE(wait_status(ctl, 60, [](const std::string& t) {
    return json_value(t, "mode") == "RUNNING" && number(t, "last_sample_time_s") > 1.0;
  }, &o)) << o.text << services.logs();

  services.kill(ts::kSupervisorService);
  services.start(ts::kSupervisorService);
  ASSERT_TRUE(wait_status(ctl, 30, [](const std::string& t) {
    return json_value(t, "mode") == "STANDBY";
  }, &o)) << o.text << services.log(ts::kSupervisorService);
  EXPECT_NE(json_value(o.text, "mode_reason").find("joined a running loop at t="),
            std::string::npos) << o.text;
  EXPECT_NE(json_value(o.text, "mode_reason").find("; arm and start with ehsctl"),
            std::string::npos) << o.text;
  const double k_standby = number(o.text, "last_sample_seq");

  // Requests arrive all along; the supervisor stays in STANDBY, answers every
  // sample with the valve null (the lockstep plant moves on) and forwards nothing.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  o = ctl.status();
  EXPECT_EQ(json_value(o.text, "mode"), "STANDBY") << o.text;
  EXPECT_EQ(json_value(o.text, "commands_forwarded"), "0") << o.text;
  const double k_held = number(o.text, "last_sample_seq");
  EXPECT_GT(k_held, k_standby) << o.text;
  EXPECT_NE(services.log(ts::kSupervisorService).find("mode STANDBY: joined a running loop"),
            std::string::npos) << services.log(ts::kSupervisorService);

  o = ctl({"arm"});
  EXPECT_EQ(o.exit_code, 0) << o.text;
  o = ctl({"start"});
  EXPECT_EQ(o.exit_code, 0) << o.text;
  EXPECT_TRUE(wait_status(ctl, 30, [](const std::string& t) {
    return json_value(t, "mode") == "RUNNING" && number(t, "commands_forwarded") > 100;
  }, &o)) << o.text;

  services.stop_all();
  const auto trace = ehs::services::read_plant_trace(dir + "/plant.csv");
  ASSERT_GT(trace.size(), static_cast<std::size_t>(k_held)) << "plant trace too short";
  for (std::size_t k = static_cast<std::size_t>(k_standby); k <= static_cast<std::size_t>(k_held);
       ++k) {
    ASSERT_FALSE(ehs::services::is_request_source(trace[k].source)) << k;  // idle in STANDBY
    ASSERT_EQ(trace[k].u_applied_ma, 0.0) << k;
  }
}

// The filter's only peer, the plant, is SIGKILLed (no controller reads its
// output): once the participant lease drops the plant, every input and output
// is unmatched, and after exit_when_cut_off_s it leaves with code 5 and says why.
TEST(RejoinIntegration, AServiceWithoutAnyPeerLeftExitsWithTheCutOffCode) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string domain = "217";
  const std::string scenario = ts::scenario_file(dir, "condition1_nominal.pbtxt", 60.0);
  const std::string rig = dir + "/rig.pbtxt";
  ts::write_text(rig, std::string(kLockstepUdp) + "timing { exit_when_cut_off_s: 0.5 }\n");
  ts::HandStartedRig services(dir, scenario, rig, domain);
  ChildProcess& filter = services.start(ts::kFilterService);
  services.start(ts::kPlantService);
  // The plant re-sends sample 0 (nobody answers): the filter has its input.
  // Matching takes tens of milliseconds; 3 s leaves room for a busy host.
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ASSERT_TRUE(filter.running()) << services.log(ts::kFilterService);
  services.kill(ts::kPlantService);
  // Participant lease (1 s) + 0.5 s; bounded well above.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (filter.running() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_FALSE(filter.running()) << services.log(ts::kFilterService);
  ASSERT_TRUE(filter.poll() && WIFEXITED(filter.status())) << filter.describe();
  EXPECT_EQ(WEXITSTATUS(filter.status()), 5) << services.log(ts::kFilterService);
  EXPECT_NE(services.log(ts::kFilterService)
                .find("ehs-filter: every input and output has been unmatched for 0.5 s (network "
                      "cut?); exiting with code 5 so the restart policy starts a fresh participant"),
            std::string::npos)
      << services.log(ts::kFilterService);
}

}  // namespace
