// Issue 11, finding 4: ehs-rig's children and temporary run folders do not
// outlive it, whatever ends it. This test process is a child subreaper, so
// every orphan of ehs-rig is reparented to it: "no process left" is then
// exact (waitpid(-1) says there is no child at all), not a guess by name.
// Domains 225-227.
#include <sys/prctl.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "integration_helpers.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;

// Long enough that the run is still going when it is interrupted.
constexpr double kLongRunS = 60.0;
// A lockstep run of a couple of seconds (the SIGPIPE comes at its start).
constexpr double kShortRunS = 2.0;
// The guardian's grace for a clean stop plus a margin (ehs_rig_main.cpp).
constexpr auto kCleanupLimit = std::chrono::seconds(12);

class Orphans : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
    tmpdir_ = dir_.path + "/tmp";
    std::filesystem::create_directories(tmpdir_);
    // ehs-rig makes its temporary run folder here.
    old_tmpdir_ = std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "";
    setenv("TMPDIR", tmpdir_.c_str(), 1);
  }
  void TearDown() override {
    if (old_tmpdir_.empty()) {
      unsetenv("TMPDIR");
    } else {
      setenv("TMPDIR", old_tmpdir_.c_str(), 1);
    }
    prctl(PR_SET_CHILD_SUBREAPER, 0);
  }

  // Reaps every descendant that ends; true once none is left (ECHILD).
  static bool wait_no_descendant(std::chrono::steady_clock::time_point deadline) {
    for (;;) {
      const pid_t r = waitpid(-1, nullptr, WNOHANG);
      if (r < 0 && errno == ECHILD) return true;
      if (r > 0) continue;
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  static std::vector<std::string> entries(const std::string& dir) {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path());
    return out;
  }
  static std::string listing(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& e : v) s += " " + e;
    return s;
  }
  std::string rig_command(int domain, double duration_s) const {
    return ts::bin("ehs-rig") + " run " +
           ts::scenario_file(dir_.path, "condition1_nominal.pbtxt", duration_s) + " --domain " +
           std::to_string(domain);
  }

  ts::ScopedDir dir_;
  std::string tmpdir_;
  std::string old_tmpdir_;
};

TEST_F(Orphans, EhsRigKilledWithSigkillLeavesNoProcessAndNoFolder) {
  const std::string log = dir_.path + "/rig.log";
  auto rig = std::make_unique<ChildProcess>(
      "ehs-rig",
      std::vector<std::string>{ts::bin("ehs-rig"), "run",
                               ts::scenario_file(dir_.path, "condition1_nominal.pbtxt", kLongRunS),
                               "--domain", "225"},
      log);
  const auto up_by = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (ts::read_text(log).find("all four services active") == std::string::npos) {
    ASSERT_TRUE(rig->running()) << ts::read_text(log);
    ASSERT_LT(std::chrono::steady_clock::now(), up_by) << ts::read_text(log);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(entries(tmpdir_).size(), 1u) << "the run folder";
  rig->signal(SIGKILL);
  while (rig->running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_TRUE(wait_no_descendant(std::chrono::steady_clock::now() + kCleanupLimit))
      << "processes of the rig outlived ehs-rig";
  EXPECT_TRUE(entries(tmpdir_).empty()) << "left behind:" << listing(entries(tmpdir_));
}

// `ehs-rig run ... 2>&1 | head -3`: head leaves after the third progress
// line, the next one used to kill ehs-rig with SIGPIPE in the middle of the
// run. pipefail: the pipeline's status is ehs-rig's.
TEST_F(Orphans, EhsRigWhoseOutputIsClosedFinishesAndLeavesNoProcessAndNoFolder) {
  const std::string log = dir_.path + "/pipeline.log";
  const ts::Output out =
      ts::run({"/bin/bash", "-c",
               "set -o pipefail; " + rig_command(226, kShortRunS) +
                   " 2>&1 | head -3; echo \"status $?\""},
              log, 120);
  EXPECT_NE(out.text.find("status 0"), std::string::npos) << out.text;
  EXPECT_TRUE(wait_no_descendant(std::chrono::steady_clock::now() + kCleanupLimit));
  EXPECT_TRUE(entries(tmpdir_).empty()) << "left behind:" << listing(entries(tmpdir_));
}

}  // namespace
}  // namespace ehs::services
