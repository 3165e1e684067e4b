// Issue 11, finding 5: a QoS mismatch on a loop input (the supervisor's
// ehs/valve_request reader made RELIABLE, the controller's writer best
// effort) is reported by topic and policy name, and the supervisor, which
// still hears ehs/sensor_sample, exits with its start-up-timeout code naming
// the mismatch instead of running on with an empty log. Domain 230.
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "hand_started_rig.h"
#include "integration_helpers.h"
#include "services/app/exit_codes.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(QosMismatch, ARequestReaderThatNeverMatchesIsNamedAndEndsTheSupervisor) {
  const ts::ScopedDir tmp;
  const std::string& dir = tmp.path;
  const std::string qos = config::resolve_config_path("qos/ehs_qos.xml");
  const std::string shipped = ts::read_text(qos);
  // Only the request reader's reliability: the first BEST_EFFORT after its profile name.
  const auto profile = shipped.find("profile_name=\"ehs_request_reader\"");
  ASSERT_NE(profile, std::string::npos);
  const std::string reliable =
      shipped.substr(0, profile) +
      replace_once(shipped.substr(profile), "<kind>BEST_EFFORT</kind>", "<kind>RELIABLE</kind>");
  const std::string bad_qos = dir + "/reliable_request_reader.xml";
  ts::write_text(bad_qos, reliable);
  const std::string rig = dir + "/rig.pbtxt";
  ts::write_text(rig, "timing { startup_timeout_s: 2 }\n");
  const std::string scenario = ts::scenario_file(dir, "condition1_nominal.pbtxt", 30.0);
  ts::HandStartedRig services(dir, scenario, rig, "230");
  ChildProcess& sup = services.start(ts::kSupervisorService, {"--qos", bad_qos});
  for (const char* other : {ts::kControllerService, ts::kFilterService, ts::kPlantService}) {
    services.start(other, {"--qos", qos});
  }
  services.wait_ended(ts::kSupervisorService, 20);
  const std::string log = services.log(ts::kSupervisorService);
  services.stop_all(std::chrono::milliseconds(3000));
  ASSERT_TRUE(sup.poll()) << "the supervisor ran on with an unmatched input:\n" << log;
  ASSERT_TRUE(WIFEXITED(sup.status())) << sup.describe();
  EXPECT_EQ(WEXITSTATUS(sup.status()), kExitStartupTimeout) << log;
  EXPECT_NE(log.find("incompatible QoS on ehs/valve_request: this reader and a remote one "
                     "disagree on RELIABILITY"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("; incompatible QoS: ehs/valve_request (reader requests RELIABILITY"),
            std::string::npos)
      << log;
}

}  // namespace
}  // namespace ehs::services
