// Issue 11, finding 4: ehs-rig's children and temporary run folders do not
// outlive it, whatever ends it. This test process is a child subreaper, so
// every orphan of ehs-rig is reparented to it: "no process left" is then
// exact (waitpid(-1) says there is no child at all), not a guess by name.
// Stale Fast DDS shared memory (no file of a dead process is left, none of
// a live rig's is touched). Domains 225-227 and 229.
#include <sys/prctl.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "integration_helpers.h"
#include "services/launcher/stale_shm.h"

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

namespace ehs::services {
namespace {

std::set<std::string> fastdds_files() {
  std::set<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm")) {
    const std::string n = e.path().filename();
    if (n.rfind("fastrtps_", 0) == 0 || n.rfind("fast_datasharing_", 0) == 0 ||
        n.rfind("sem.fastrtps_", 0) == 0) {
      out.insert(n);
    }
  }
  return out;
}

long started_pid(const std::string& log, const std::string& service) {
  const std::string key = "started " + service + " (pid ";
  const auto at = log.find(key);
  return at == std::string::npos ? -1 : std::stol(log.substr(at + key.size()));
}

// Starts `ehs-rig run` for duration_s on `domain` (the default rig file, or
// `rig_text`); returns once all four services are active.
std::unique_ptr<ChildProcess> start_rig(const std::string& dir, int domain, double duration_s,
                                        const std::string& log, const std::string& rig_text = "") {
  const std::string sub = dir + "/" + std::to_string(domain);
  std::filesystem::create_directories(sub);
  std::vector<std::string> argv = {ts::bin("ehs-rig"), "run",
                                   ts::scenario_file(sub, "condition1_nominal.pbtxt", duration_s),
                                   "--domain", std::to_string(domain)};
  if (!rig_text.empty()) {
    ts::write_text(sub + "/rig.pbtxt", rig_text);
    argv.insert(argv.end(), {"--rig", sub + "/rig.pbtxt"});
  }
  auto rig = std::make_unique<ChildProcess>("ehs-rig", argv, log);
  const auto up_by = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (ts::read_text(log).find("all four services active") == std::string::npos) {
    if (!rig->running() || std::chrono::steady_clock::now() > up_by) {
      ADD_FAILURE() << "the rig did not come up:\n" << ts::read_text(log);
      return rig;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return rig;
}

// The shared-memory files of a rig whose processes all died by SIGKILL stay
// in /dev/shm (fastdds shm clean finds only the transport's). The next rig
// removes them before it starts and runs; the files of a live rig are never
// touched. Run inside /work/isolated (a private /dev/shm).
TEST(StaleSharedMemory, ARigStartsCleanlyAfterAnotherWasKilledWithSigkill) {
  const ts::ScopedDir tmp;
  const std::set<std::string> before = fastdds_files();
  // A live rig, which must survive every clean below.
  const std::string live_log = tmp.path + "/live.log";
  auto live = start_rig(tmp.path, 229, kLongRunS, live_log);
  const std::set<std::string> live_files = fastdds_files();

  // The killed rig uses data-sharing too, whose pools fastdds shm clean
  // does not know; the default rig leaves the transport's files only.
  const std::string killed_log = tmp.path + "/killed.log";
  auto killed = start_rig(tmp.path, 227, kLongRunS, killed_log,
                          "clock: LOCKSTEP\ntransport: DATA_SHARING\nlocalhost_only: true\n");
  const std::string text = ts::read_text(killed_log);
  // The services first (no parent-death signal gives them a clean stop),
  // then the launcher.
  for (const char* s : {"ehs-plant", "ehs-filter", "ehs-controller", "ehs-supervisor"}) {
    const long pid = started_pid(text, s);
    ASSERT_GT(pid, 0) << text;
    ::kill(static_cast<pid_t>(pid), SIGKILL);
  }
  killed->signal(SIGKILL);
  while (killed->running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the kernel reaps them
  std::set<std::string> stale;
  for (const std::string& f : fastdds_files()) {
    if (!before.count(f) && !live_files.count(f)) stale.insert(f);
  }
  bool any_datasharing = false;
  bool any_transport = false;
  for (const std::string& f : stale) {
    any_datasharing |= f.rfind("fast_datasharing_", 0) == 0;
    any_transport |= f.rfind("fastrtps_", 0) == 0;
  }
  ASSERT_TRUE(any_datasharing) << "the killed rig left no data-sharing pool to clean";
  ASSERT_TRUE(any_transport) << "the killed rig left no transport segment to clean";

  const std::string next_log = tmp.path + "/next.log";
  const ts::Output next = ts::run(
      {ts::bin("ehs-rig"), "run", ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", 1.0),
       "--domain", "227"},
      next_log, 120);
  EXPECT_EQ(next.exit_code, 0) << next.text;
  EXPECT_NE(next.text.find("stale Fast DDS shared-memory files of dead processes"),
            std::string::npos)
      << next.text;
  const std::set<std::string> after = fastdds_files();
  for (const std::string& f : stale) {
    EXPECT_FALSE(after.count(f)) << f << " was left";
  }
  for (const std::string& f : live_files) {
    if (!before.count(f)) {
      EXPECT_TRUE(after.count(f)) << "a live rig's " << f << " was removed";
    }
  }
  EXPECT_TRUE(live->running()) << ts::read_text(live_log);
  live->stop(std::chrono::milliseconds(5000));
}

TEST(StaleSharedMemory, TheOwnerPidBitsOfADataSharingPool) {
  EXPECT_EQ(datasharing_owner_pid_bits("fast_datasharing_01.0f.7f.01.72.73.4f.25.00.00.00.00_0.0.3.3"),
            0x7372);
  EXPECT_EQ(datasharing_owner_pid_bits("fastrtps_port7411"), -1);
  EXPECT_EQ(datasharing_owner_pid_bits("fast_datasharing_01.0f"), -1);
  EXPECT_EQ(datasharing_owner_pid_bits("fast_datasharing_01.0f.7f.01.zz.73.4f.25.00.00.00.00_0"),
            -1);
}

}  // namespace
}  // namespace ehs::services
