#include "services/app/rig_config.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <vector>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "services/pubsub/qos_profiles.h"

namespace ehs::services {
namespace {

// Writes `text` to a temporary file and returns its path. The pid keeps
// test processes that ctest runs at the same time off each other's files.
std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

// Loads and expects a ConfigError whose message names all of `parts`.
void expect_error(const std::string& text, std::initializer_list<const char*> parts) {
  const std::string path = write_temp("rig_config_test.pbtxt", text);
  try {
    load_rig_config(path);
    FAIL() << "accepted:\n" << text;
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    for (const char* p : parts) EXPECT_NE(what.find(p), std::string::npos) << what << " lacks " << p;
  }
}

TEST(RigConfig, DefaultsRunAndShippedFilesLoad) {
  const config::RigConfig empty = load_rig_config(write_temp("empty.pbtxt", ""));
  EXPECT_EQ(empty.clock(), config::RigConfig::LOCKSTEP);
  EXPECT_EQ(empty.transport(), config::RigConfig::SHARED_MEMORY);
  EXPECT_EQ(empty.discovery().mode(), config::RigDiscovery::MULTICAST);
  EXPECT_EQ(empty.timing().participant_lease_s(), 1.0);
  EXPECT_EQ(empty.timing().ehsctl_participant_lease_s(), 30.0);
  for (const char* f : {"rig/lockstep.pbtxt", "rig/realtime.pbtxt", "rig/realtime_udp.pbtxt",
                        "rig/lockstep_discovery_server.pbtxt"}) {
    EXPECT_NO_THROW(load_rig_config(f)) << f;
  }
  EXPECT_EQ(load_rig_config("rig/realtime.pbtxt").clock(), config::RigConfig::REAL_TIME);
  EXPECT_EQ(load_rig_config("rig/lockstep_discovery_server.pbtxt").discovery().mode(),
            config::RigDiscovery::SERVER);
}

TEST(RigConfig, DoubleRangeNamesFileLineFieldAndValue) {
  expect_error("clock: REAL_TIME\ntiming {\n  liveliness_lease_s: 0.0001\n}\n",
               {"rig_config_test.pbtxt", ":3", "timing.liveliness_lease_s", "0.0001", "minimum"});
}

TEST(RigConfig, IntegerRangeIsChecked) {
  expect_error("domain_id: 250\n", {"rig_config_test.pbtxt", ":1", "domain_id", "250", "maximum"});
  expect_error("discovery {\n  server_port: 0\n}\n",
               {":2", "discovery.server_port", "minimum"});
}

TEST(RigConfig, UnknownFieldAndBadEnumAreRefused) {
  expect_error("clok: LOCKSTEP\n", {"rig_config_test.pbtxt", "clok"});
  expect_error("clock: SOMETIMES\n", {"SOMETIMES"});
}

TEST(RigConfig, CrossFieldRules) {
  expect_error("timing { late_threshold_s: 0.002 too_late_threshold_s: 0.001 }\n",
               {"timing.too_late_threshold_s", "late_threshold_s"});
  expect_error("timing { liveliness_lease_s: 0.05 liveliness_announcement_s: 0.05 }\n",
               {"timing.liveliness_announcement_s"});
  expect_error("timing { participant_lease_s: 1 participant_announcement_s: 2 }\n",
               {"timing.participant_announcement_s", "must be below participant_lease_s = 1"});
  expect_error("timing { ehsctl_participant_lease_s: 0.2 }\n",
               {"timing.participant_announcement_s", "must be below ehsctl_participant_lease_s = 0.2"});
  expect_error("discovery {\n  mode: SERVER\n  server_address: \"localhost:11811\"\n}\n",
               {":3", "discovery.server_address", "localhost:11811", "IPv4"});
}

TEST(RigConfig, CpuAffinityEntriesAreChecked) {
  const config::RigConfig ok = load_rig_config(write_temp(
      "affinity_ok.pbtxt",
      "cpu_affinity { service: \"ehs-plant\" cpus: 0 }\n"
      "cpu_affinity { service: \"ehs-filter\" cpus: [0, 1] }\n"));
  ASSERT_EQ(ok.cpu_affinity_size(), 2);
  EXPECT_EQ(ok.cpu_affinity(1).cpus_size(), 2);
  expect_error("clock: REAL_TIME\ncpu_affinity {\n  service: \"ehs-plnat\"\n  cpus: 0\n}\n",
               {"rig_config_test.pbtxt", ":3", "cpu_affinity[0].service", "ehs-plnat", "ehs-plant"});
  expect_error("cpu_affinity { service: \"ehs-plant\" cpus: 0 }\ncpu_affinity {\n  service: \"ehs-filter\"\n}\n",
               {":2", "cpu_affinity[1].cpus", "ehs-filter names no CPU"});
  expect_error("cpu_affinity {\n  service: \"ehs-plant\"\n  cpus: 4096\n}\n",
               {":3", "cpu_affinity[0].cpus", "4096", "1023"});
  expect_error("cpu_affinity { service: \"ehs-plant\" cpus: 0 }\n"
               "cpu_affinity {\n  service: \"ehs-plant\"\n  cpus: 1\n}\n",
               {":3", "cpu_affinity[1].service", "already pinned by cpu_affinity[0]"});
  // The same checks on a config built in code (no file, no line).
  config::RigConfig built;
  built.add_cpu_affinity()->set_service("ehs-rig");
  try {
    validate_rig_config(built, "built");
    FAIL() << "ehs-rig is not a pinnable service";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cpu_affinity[0].service"), std::string::npos) << e.what();
  }
}

TEST(RigConfig, ShippedRealTimeRigPinsEveryLoopServiceOnce) {
  const config::RigConfig rt = load_rig_config("rig/realtime.pbtxt");
  std::vector<std::string> pinned;
  for (const auto& a : rt.cpu_affinity()) pinned.push_back(a.service());
  std::sort(pinned.begin(), pinned.end());
  EXPECT_EQ(pinned, (std::vector<std::string>{"ehs-controller", "ehs-filter", "ehs-plant",
                                              "ehs-supervisor"}));
}

TEST(RigConfig, DdsDeadlineIsARealTimeContract) {
  config::RigConfig rig;
  EXPECT_FALSE(loop_deadline_applies(rig)) << "lockstep has no period";
  rig.mutable_timing()->set_lockstep_deadline(true);
  EXPECT_TRUE(loop_deadline_applies(rig));
  rig.mutable_timing()->set_lockstep_deadline(false);
  rig.set_clock(config::RigConfig::REAL_TIME);
  EXPECT_TRUE(loop_deadline_applies(rig)) << "real time has it by default";
  rig.mutable_timing()->set_realtime_deadline(false);
  EXPECT_FALSE(loop_deadline_applies(rig)) << "switched off: the own watchdog alone counts";
  rig.mutable_timing()->set_lockstep_deadline(true);
  EXPECT_FALSE(loop_deadline_applies(rig)) << "lockstep_deadline is lockstep's";
  rig.mutable_timing()->set_realtime_deadline(true);
  EXPECT_FALSE(loop_deadline_requested(rig)) << "the writers offer it, the readers request none";
  rig.mutable_timing()->set_loop_readers_request_deadline(true);
  EXPECT_TRUE(loop_deadline_requested(rig));
  rig.mutable_timing()->set_realtime_deadline(false);
  EXPECT_FALSE(loop_deadline_requested(rig)) << "nothing offered, nothing requested";
}

TEST(RigConfig, DdsLivelinessLeaseIsARealTimeContract) {
  config::RigConfig rig;
  EXPECT_FALSE(loop_liveliness_applies(rig)) << "lockstep: the stall watchdog instead";
  rig.mutable_timing()->set_lockstep_liveliness(true);
  EXPECT_TRUE(loop_liveliness_applies(rig));
  rig.mutable_timing()->set_lockstep_liveliness(false);
  rig.set_clock(config::RigConfig::REAL_TIME);
  EXPECT_TRUE(loop_liveliness_applies(rig));
}

TEST(RigConfig, ConsistencyWithTheScenario) {
  config::RigConfig rig;
  config::Scenario scenario;
  EXPECT_NO_THROW(check_rig_against_scenario(rig, scenario, "x"));
  rig.mutable_timing()->set_watchdog_period_s(0.0005);
  EXPECT_THROW(check_rig_against_scenario(rig, scenario, "x"), config::ConfigError);
}

TEST(RigConfig, MissingFileIsAConfigError) {
  EXPECT_THROW(load_rig_config("/nonexistent/rig.pbtxt"), config::ConfigError);
}

TEST(RigConfig, SecondsToNanoseconds) {
  EXPECT_EQ(to_ns(0.001), 1'000'000);
  EXPECT_EQ(to_ns(1.5e-6), 1500);
}

}  // namespace
}  // namespace ehs::services
