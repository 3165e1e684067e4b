// Issue 11, finding 5: the small input defects, each refused with a clear
// error naming what and the limit, and a run that ends with a latched fault
// is not a success. Domain 228 (the estop run); the others never join one.
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "integration_helpers.h"
#include "services/launcher/rig_runner.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;

bool has(const ts::Output& o, const std::string& s) { return o.text.find(s) != std::string::npos; }

ts::Output ehsctl(const std::string& dir, std::vector<std::string> args) {
  args.insert(args.begin(), EHSCTL_BIN);
  return ts::run(args, dir + "/ehsctl.log", 30);
}

TEST(InputDefects, EhsctlRefusesANegativeOrOutOfRangeDomain) {
  const ts::ScopedDir tmp;
  for (const char* d : {"-1", "-7"}) {
    const ts::Output o = ehsctl(tmp.path, {"--domain", d, "--timeout", "0.5", "status"});
    EXPECT_EQ(o.exit_code, 2) << o.text;
    EXPECT_TRUE(has(o, "DDS domain id " + std::string(d) + " is not a non-negative integer"))
        << o.text;
  }
  const ts::Output o = ehsctl(tmp.path, {"--domain", "300", "--timeout", "0.5", "status"});
  EXPECT_EQ(o.exit_code, 2) << o.text;
  EXPECT_TRUE(has(o, "--domain")) << o.text;
  EXPECT_TRUE(has(o, "232")) << o.text;  // the rig config's range
}

TEST(InputDefects, EhsctlRefusesANonFiniteOrHugeTimeoutWithTheRange) {
  const ts::ScopedDir tmp;
  for (const char* t : {"nan", "1e300", "inf", "0"}) {
    const ts::Output o = ehsctl(tmp.path, {"--timeout", t, "status"});
    EXPECT_EQ(o.exit_code, 2) << t << ": " << o.text;
    EXPECT_TRUE(has(o, "is not a finite number in [0.001, 3600]")) << t << ": " << o.text;
  }
}

TEST(InputDefects, EhsRigAndTheServicesRefuseBadDomainsAndTimeouts) {
  const ts::ScopedDir tmp;
  const std::string scenario = ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", 1.0);
  const std::string log = tmp.path + "/out.log";
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--domain", "-1"}, {"--timeout", "nan"}, {"--timeout", "1e300"}}) {
    std::vector<std::string> argv = {ts::bin("ehs-rig"), "run", scenario};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const ts::Output o = ts::run(argv, log, 30);
    EXPECT_NE(o.exit_code, 0) << extra[0] << " " << extra[1] << ": " << o.text;
    EXPECT_TRUE(has(o, extra[0])) << o.text;
    EXPECT_FALSE(has(o, "started")) << o.text;
  }
  const ts::Output filter =
      ts::run({ts::bin("ehs-filter"), "--scenario", scenario, "--domain", "-1"}, log, 30);
  EXPECT_NE(filter.exit_code, 0) << filter.text;
  EXPECT_TRUE(has(filter, "DDS domain id -1 is not a non-negative integer")) << filter.text;
}

// duration_s: 2e5 is in the schema's range but its samples cannot be held
// by ehs-rig: refused before anything starts, with the limit (it used to end
// in std::bad_alloc).
TEST(InputDefects, EhsRigRefusesADurationWhoseSamplesCannotFitInMemory) {
  const ts::ScopedDir tmp;
  const std::string scenario = ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", 2e5);
  const ts::Output o = ts::run({ts::bin("ehs-rig"), "run", scenario}, tmp.path + "/rig.log", 30);
  EXPECT_EQ(o.exit_code, 2) << o.text;
  EXPECT_TRUE(has(o, "duration_s")) << o.text;
  EXPECT_TRUE(has(o, "200000 s is 2e+08 samples")) << o.text;
  EXPECT_TRUE(has(o, "at most")) << o.text;
  EXPECT_FALSE(has(o, "bad_alloc")) << o.text;
  EXPECT_FALSE(has(o, "started")) << o.text;
}

TEST(InputDefects, TheMemoryLimitIsTheSamplesTimesTheirSize) {
  config::Scenario s;
  s.set_sample_time_s(1e-3);
  s.set_duration_s(10.0);  // 10 000 samples
  const std::uint64_t need = 10'000 * rig_bytes_per_sample();
  EXPECT_NO_THROW(check_run_fits_in_memory(s, "f", need));
  EXPECT_THROW(check_run_fits_in_memory(s, "f", need - 1), config::ConfigError);
}

// A run whose supervisor ends in a latched fault (here an operator's estop
// in the middle) exits kExitRunFaulted, not 0.
TEST(InputDefects, EhsRigRunEndingWithALatchedFaultExitsNonZero) {
  const ts::ScopedDir tmp;
  const std::string scenario = ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", 4.0);
  const std::string log = tmp.path + "/rig.log";
  ChildProcess rig("ehs-rig", {ts::bin("ehs-rig"), "run", scenario, "--domain", "228"}, log);
  const auto up_by = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (ts::read_text(log).find("all four services active") == std::string::npos) {
    ASSERT_TRUE(rig.running()) << ts::read_text(log);
    ASSERT_LT(std::chrono::steady_clock::now(), up_by) << ts::read_text(log);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const ts::Output stop = ehsctl(tmp.path, {"--domain", "228", "estop"});
  EXPECT_EQ(stop.exit_code, 0) << stop.text;
  while (rig.running()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::string text = ts::read_text(log);
  ASSERT_TRUE(WIFEXITED(rig.status())) << text;
  EXPECT_EQ(WEXITSTATUS(rig.status()), kExitRunFaulted) << text;
  EXPECT_NE(text.find("the run ended with a latched fault"), std::string::npos) << text;
}

}  // namespace
}  // namespace ehs::services
