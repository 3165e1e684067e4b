// DDS-Security of the rig against intruders (issue 10, tests 1-7), with the
// real executables, each test on its own domain, every key made here by
// ehs-pki (a throw-away CA per suite). Runs are short: a secure handshake
// costs each participant tens of milliseconds. Each protection is shown to
// fail without it (the Insecure... controls).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "services/app/exit_codes.h"
#include "tests/services/integration_helpers.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;
namespace fs = std::filesystem;

constexpr double kRunS = 1.5;  // plant seconds of every secure run here

std::string pki_bin() { return ts::bin("ehs-pki"); }
std::string qos_file() { return config::resolve_config_path("qos/ehs_qos.xml"); }

void pki(const std::string& keystore, const std::vector<std::string>& args,
         const std::string& roles = "") {
  std::vector<std::string> argv = {pki_bin(), "--keystore", keystore};
  if (!roles.empty()) argv.insert(argv.end(), {"--roles", roles});
  argv.insert(argv.end(), args.begin(), args.end());
  const ts::Output o = ts::run(argv, keystore + ".log", 60);
  ASSERT_EQ(o.exit_code, 0) << o.text;
}

// The suite's keystores: the rig's (every identity the tests use), another
// CA's, and a forged permissions CA that grants the rig's observer everything.
class SecureRig : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(ts::make_temp_dir());
    const std::string ks = rig_ks();
    pki(ks, {"init"});
    const std::pair<const char*, const char*> ids[] = {
        {"plant", "plant"},         {"filter", "filter"},     {"controller", "controller"},
        {"supervisor", "supervisor"}, {"recorder", "recorder"}, {"observer", "launcher"},
        {"observer", "watcher"},     {"controller", "rogue-controller"}, {"operator", "op"}};
    for (const auto& [role, name] : ids) pki(ks, {"issue", role, name});
    // Permissions of their own making that allow everything the intruder tries.
    const std::string roles = *dir_ + "/forged_roles.pbtxt";
    std::string table;
    for (const char* role : {"observer", "supervisor"}) {
      table += std::string("role { role: \"") + role +
               "\" publish: \"ehs/valve_command\" publish: \"ehs/valve_request\" publish: "
               "\"ehs/mode_command\" subscribe: \"ehs/sensor_sample\" }\n";
    }
    ts::write_text(roles, table);
    // Another CA, with an identity named like the rig's supervisor.
    pki(other_ks(), {"init"});
    pki(other_ks(), {"issue", "supervisor", "supervisor"});
    pki(other_ks(), {"permissions"}, roles);
    // Forged: the watcher's real certificate, permissions signed by a CA of its own.
    const std::string forged = forged_ks();
    pki(forged, {"init"});
    fs::create_directories(forged + "/identities/watcher");
    fs::copy_file(ks + "/identities/watcher/cert.pem", forged + "/identities/watcher/cert.pem");
    pki(forged, {"permissions"}, roles);
    // Secure handshakes between many participants on a loaded 2-core host
    // take seconds; the services' startup timeout is not what is tested.
    write_local_rig(rig_file(), "timing { startup_timeout_s: 30 }\n");
  }
  static void TearDownTestSuite() {
    if (!::testing::Test::HasFailure()) fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string rig_ks() { return *dir_ + "/rig-ks"; }
  static std::string other_ks() { return *dir_ + "/other-ks"; }
  static std::string forged_ks() { return *dir_ + "/forged-ks"; }
  static std::string rig_file() { return *dir_ + "/rig.pbtxt"; }

  // The intruder's identity arguments.
  static std::vector<std::string> identity_args(const std::string& ks, const std::string& name,
                                                const std::string& access_ks = "") {
    const std::string acc = access_ks.empty() ? ks : access_ks;
    return {"--ca", ks + "/ca/ca.pem", "--cert", ks + "/identities/" + name + "/cert.pem", "--key",
            ks + "/identities/" + name + "/key.pem", "--permissions-ca", acc + "/ca/ca.pem",
            "--governance", acc + "/governance/encrypt.p7s", "--permissions", acc + "/permissions.p7s"};
  }
  // A stand-in for Fast DDS's stalled handshake (see named_as_stalled below):
  // the watcher's certificate with the forged permissions, named `name`.
  static std::vector<std::string> stalling_stand_in_args(const std::string& name) {
    std::vector<std::string> args = identity_args(rig_ks(), "watcher", forged_ks());
    args.insert(args.end(), {"--name", name});
    return args;
  }
  // A rig file at `path`: the local lockstep rig on shared memory (the
  // ehs-rig default), with `settings` (timing { ... }, security { ... }).
  static std::string write_local_rig(const std::string& path, const std::string& settings) {
    ts::write_text(path, "clock: LOCKSTEP\ntransport: SHARED_MEMORY\nlocalhost_only: true\n" + settings);
    return path;
  }
  static std::string* dir_;
};
std::string* SecureRig::dir_ = nullptr;

struct Intruder {
  Intruder(const std::string& name, int domain, const std::vector<std::string>& extra,
           const std::string& dir)
      : log(dir + "/intruder-" + name + ".log") {
    std::vector<std::string> argv = {EHS_INTRUDER_BIN, "--domain", std::to_string(domain), "--qos",
                                     qos_file()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    p = std::make_unique<ChildProcess>("intruder-" + name, argv, log);
  }
  // Until its participant and endpoints exist.
  void wait_running() const {
    for (int i = 0; i < 3000 && ts::read_text(log).find("intruder: running") == std::string::npos; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  // Stops it and returns its report.
  std::string report() {
    p->stop(std::chrono::milliseconds(3000));
    return ts::read_text(log);
  }
  std::string log;
  std::unique_ptr<ChildProcess> p;
};

// Line "intruder: <endpoint>: ..." of a report.
std::string line_of(const std::string& report, const std::string& endpoint) {
  const std::string key = "intruder: " + endpoint + ": ";
  const auto at = report.find(key);
  if (at == std::string::npos) return "(no line for " + endpoint + ")\n" + report;
  return report.substr(at + key.size(), report.find('\n', at) - at - key.size());
}

// ehs-sim's trace of the same scenario, and the rig's equality with it.
void expect_equals_sim(const std::string& dir, const std::string& scenario, const std::string& rig_csv,
                       bool noisy = false) {
  std::vector<std::string> a = {ts::sim_bin(), "run", "--scenario", scenario, "--controller", "narc",
                                "--out", dir + "/sim.csv"};
  if (noisy) a.push_back("--noise");
  const ts::Output sim = ts::run(a, dir + "/sim.log");
  ASSERT_EQ(sim.exit_code, 0) << sim.text;
  const std::string want = ts::read_text(dir + "/sim.csv");
  ASSERT_GT(want.size(), 1000u);
  EXPECT_TRUE(want == ts::read_text(rig_csv)) << "the secure rig's trace differs from ehs-sim's";
}

ts::Output rig_run(const std::string& dir, const std::string& scenario, int domain,
                   const std::vector<std::string>& extra) {
  std::vector<std::string> a = {ts::bin("ehs-rig"), "run", scenario, "--controller", "narc",
                                "--domain", std::to_string(domain), "--out", dir + "/rig.csv"};
  a.insert(a.end(), extra.begin(), extra.end());
  return ts::run(a, dir + "/rig.log", 120);
}

// Tests 1-4 and 6: intruders of every kind on the domain of a secure
// lockstep run (encrypted payloads): none ever matches a rig endpoint, the
// valid identities' forbidden writers are refused locally, and the run is
// ehs-sim's bit for bit.
TEST_F(SecureRig, IntrudersOfEveryKindMoveNothing) {
  const ts::ScopedDir tmp;
  const int domain = 180;
  const std::string scenario = ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", kRunS);
  Intruder none("none", domain, {}, tmp.path);
  Intruder other("other-ca", domain, identity_args(other_ks(), "supervisor"), tmp.path);
  Intruder forged("forged", domain, identity_args(rig_ks(), "watcher", forged_ks()), tmp.path);
  Intruder observer("observer", domain, identity_args(rig_ks(), "watcher"), tmp.path);
  std::vector<std::string> ctl_args = identity_args(rig_ks(), "rogue-controller");
  ctl_args.insert(ctl_args.end(), {"--writers", "ehs/valve_command"});  // it may request
  Intruder controller("controller", domain, ctl_args, tmp.path);
  for (Intruder* i : {&none, &other, &forged, &observer, &controller}) i->wait_running();
  const ts::Output rig =
      rig_run(tmp.path, scenario, domain, {"--keystore", rig_ks(), "--rig", rig_file()});
  std::map<std::string, std::string> r;
  for (Intruder* i : {&none, &other, &forged, &observer, &controller}) r[i->log] = i->report();
  ASSERT_EQ(rig.exit_code, 0) << rig.text;
  expect_equals_sim(tmp.path, scenario, tmp.path + "/rig.csv");

  // 1, 2: no credentials, another CA: never matched, whatever they send.
  for (Intruder* i : {&none, &other}) {
    const std::string& rep = r[i->log];
    EXPECT_EQ(line_of(rep, "ehs/valve_command writer").rfind("matched 0,", 0), 0u) << rep;
    EXPECT_EQ(line_of(rep, "ehs/valve_request writer").rfind("matched 0,", 0), 0u) << rep;
    EXPECT_EQ(line_of(rep, "ehs/sensor_sample reader"), "matched 0, received 0") << rep;
    const std::string mode = line_of(rep, "ehs/mode_command writer");
    EXPECT_EQ(mode.rfind("matched 0, sent ", 0), 0u) << rep;
    EXPECT_NE(mode, "matched 0, sent 0") << "the intruder sent no mode command at all: " << rep;
  }
  // 3: a valid observer: its writers refused locally.
  const std::string& obs = r[observer.log];
  for (const char* w : {"ehs/valve_command writer", "ehs/valve_request writer", "ehs/mode_command writer"}) {
    EXPECT_EQ(line_of(obs, w), "refused locally") << obs;
  }
  // (Its reader is allowed; that the rig accepts an observer is
  // EhsctlObserverCannotCommandTheSupervisor's status reads.)
  EXPECT_NE(line_of(obs, "ehs/sensor_sample reader"), "refused locally") << obs;
  // 3, tampered: the observer with permissions of its own making passes its
  // own check, and the rig refuses it.
  const std::string& forg = r[forged.log];
  EXPECT_EQ(line_of(forg, "ehs/mode_command writer").rfind("matched 0, sent ", 0), 0u) << forg;
  EXPECT_NE(line_of(forg, "ehs/mode_command writer"), "matched 0, sent 0") << forg;
  EXPECT_EQ(line_of(forg, "ehs/valve_command writer"), "matched 0, sent 0") << forg;
  EXPECT_EQ(line_of(forg, "ehs/sensor_sample reader"), "matched 0, received 0") << forg;
  // 4: a valid controller may request but never command the valve.
  const std::string& ctl = r[controller.log];
  EXPECT_EQ(line_of(ctl, "ehs/valve_command writer"), "refused locally") << ctl;
  EXPECT_EQ(line_of(ctl, "ehs/sensor_sample reader"), "refused locally") << ctl;
}

// The control of the test above: the same intruder without credentials
// against the insecure rig is matched and hears the loop.
TEST_F(SecureRig, InsecureRigIsMatchedByTheIntruder) {
  const ts::ScopedDir tmp;
  const int domain = 181;
  const std::string scenario = ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", kRunS);
  Intruder none("none", domain, {}, tmp.path);
  none.wait_running();
  const ts::Output rig = rig_run(tmp.path, scenario, domain, {});
  const std::string rep = none.report();
  EXPECT_EQ(line_of(rep, "ehs/valve_command writer").rfind("matched 1,", 0), 0u) << rep;
  EXPECT_EQ(line_of(rep, "ehs/mode_command writer").rfind("matched 1,", 0), 0u) << rep;
  EXPECT_EQ(line_of(rep, "ehs/sensor_sample reader").rfind("matched 1, received ", 0), 0u) << rep;
  EXPECT_NE(line_of(rep, "ehs/sensor_sample reader"), "matched 1, received 0") << rep;
  // And it moved the rig: a failed run, or one that is not ehs-sim's.
  if (rig.exit_code == 0) {
    const ts::Output sim = ts::run({ts::sim_bin(), "run", "--scenario", scenario, "--controller",
                                    "narc", "--out", tmp.path + "/sim.csv"},
                                   tmp.path + "/sim.log");
    ASSERT_EQ(sim.exit_code, 0) << sim.text;
    EXPECT_FALSE(ts::read_text(tmp.path + "/sim.csv") == ts::read_text(tmp.path + "/rig.csv"))
        << "the intruder did not disturb the insecure rig: " << rig.text;
  }
}

// Test 6 at the other protection levels and conditions, with ehs-rig's
// throw-away keystore (--secure).
// (Under protection none a rig with transport DATA_SHARING keeps
// data-sharing; the shipped SHARED_MEMORY one uses the transport.)
TEST_F(SecureRig, SecureLockstepEqualsEhsSimAtEveryProtectionLevel) {
  const struct {
    const char* condition;
    const char* protection;
    bool noisy;
    int domain;
  } cases[] = {{"condition2_sudden_load.pbtxt", "sign", false, 182},
               {"condition3_variation_load.pbtxt", "none", true, 183}};
  for (const auto& c : cases) {
    const ts::ScopedDir tmp;
    const std::string scenario = ts::scenario_file(tmp.path, c.condition, kRunS, c.noisy);
    const ts::Output rig = rig_run(tmp.path, scenario, c.domain,
                                   {"--secure", "--protection", c.protection, "--rig", rig_file()});
    ASSERT_EQ(rig.exit_code, 0) << rig.text;
    expect_equals_sim(tmp.path, scenario, tmp.path + "/rig.csv");
  }
}

// With payloads encrypted the loop cannot use data-sharing; on one host
// (transport SHARED_MEMORY) its samples travel by the shared-memory
// transport alone (services/pubsub/locator_preference.h). Fast DDS 2.9.1
// sent each of them over UDP loopback as well: 5.4 datagrams per lockstep
// step, against the discovery's few hundred per run now.
TEST_F(SecureRig, EncryptedLoopTravelsBySharedMemoryAlone) {
  const ts::ScopedDir tmp;
  constexpr double kSeconds = 3;
  const auto steps = static_cast<unsigned long long>(kSeconds * 1000);
  const std::string scenario = ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", kSeconds);
  const unsigned long long before = ts::udp_datagrams_received();
  const ts::Output rig = rig_run(tmp.path, scenario, 191,
                                 {"--keystore", rig_ks(), "--protection", "encrypt", "--rig",
                                  rig_file()});
  const unsigned long long datagrams = ts::udp_datagrams_received() - before;
  ASSERT_EQ(rig.exit_code, 0) << rig.text;
  EXPECT_LT(datagrams, steps) << datagrams << " UDP datagrams in a run of " << steps << " steps";
  expect_equals_sim(tmp.path, scenario, tmp.path + "/rig.csv");
}

// Fast DDS 2.9.1 can leave the handshake of one pair of participants
// unfinished for ever (docs/security.md, "Known limits"); a service still
// waiting for an input that sees it exits with code 7, and ehs-rig starts
// the rig again (retry_stalled_handshakes, unit-tested in rig_runner_test).
// A participant with the rig's identity CA and permissions signed by another
// CA never finishes its handshake either (Fast DDS refuses the permissions
// without an "unauthorized" event), so it stands in for the race; the plant
// waits for a third sensor reader (min_sensor_readers), so the services are
// still waiting when the handshake is due. Named like a rig process, it ends
// every start with code 7; named otherwise (the control), the watch ignores
// it and the run ends only at the start-up timeout (code 3), unless the real
// race struck between two services in every start.
// Whether a line "... DDS-Security handshake with A, B not finished ..." of
// the text names `peer`.
bool named_as_stalled(const std::string& text, const std::string& peer) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const auto at = line.find("DDS-Security handshake with ");
    const auto end = line.find(" not finished", at);
    if (at != std::string::npos && end != std::string::npos &&
        line.substr(at, end - at).find(peer) != std::string::npos) {
      return true;
    }
  }
  return false;
}

TEST_F(SecureRig, AStalledHandshakeWithARigProcessStartsTheRigAgain) {
  const ts::ScopedDir tmp;
  const int domain = 190;
  const std::string scenario = ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", kRunS);
  const std::string rig = write_local_rig(tmp.path + "/rig.pbtxt",
                                          "timing { startup_timeout_s: 10 min_sensor_readers: 3 }\n"
                                          "security { handshake_timeout_s: 2.5 start_attempts: 2 }\n");
  for (const char* name : {"ehs-recorder", "security-intruder"}) {
    const bool rig_process = std::string(name) == "ehs-recorder";
    Intruder peer(name, domain, stalling_stand_in_args(name), tmp.path);
    peer.wait_running();
    const ts::Output o = rig_run(tmp.path, scenario, domain, {"--keystore", rig_ks(), "--rig", rig});
    EXPECT_NE(o.exit_code, 0) << o.text;
    EXPECT_EQ(named_as_stalled(o.text, name), rig_process) << o.text;
    if (rig_process) {
      EXPECT_NE(o.text.find("starting the services again with fresh participants (start 2 of 2"),
                std::string::npos) << o.text;
      EXPECT_NE(o.text.find("never finished in 2 start(s)"), std::string::npos) << o.text;
    } else {
      // The stand-in is ignored: the last start ends at the start-up
      // timeout (3). Or a real Fast DDS stall between two of the rig's own
      // services (issue 10's race) hit every start, seen in CI: then the run
      // ends as a stalled one (7), with only rig processes named (checked
      // above for the stand-in).
      const bool timed_out = o.text.find("exited with status 3") != std::string::npos;
      const bool services_stalled = o.text.find("never finished in 2 start(s)") != std::string::npos &&
                                    named_as_stalled(o.text, "ehs-");
      EXPECT_TRUE(timed_out || services_stalled) << o.text;
    }
  }
}

// The plant before sample 0 (waiting for its readers, or held for ehs-rig's
// go: --hold-start) watches its handshakes too. Unwatched, a plant whose
// handshake with the recorder had stalled waited for a go that never came,
// and the run failed on the services' start-up timeout (exit 3) where ehs-rig
// would have started it again. The stand-in above, named ehs-recorder.
TEST_F(SecureRig, AHeldPlantWhoseHandshakeStallsExitsToBeStartedAgain) {
  const ts::ScopedDir tmp;
  const int domain = 192;
  const std::string scenario = ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", kRunS);
  const std::string rig = write_local_rig(
      tmp.path + "/rig.pbtxt", "timing { startup_timeout_s: 10 }\nsecurity { handshake_timeout_s: 2.5 }\n");
  Intruder peer("ehs-recorder", domain, stalling_stand_in_args("ehs-recorder"), tmp.path);
  peer.wait_running();
  const ts::Output o = ts::run({ts::bin("ehs-plant"), "--scenario", scenario, "--rig", rig,
                                "--domain", std::to_string(domain), "--keystore", rig_ks(),
                                "--hold-start"},
                               tmp.path + "/plant.log", 60);
  EXPECT_EQ(o.exit_code, kExitHandshakeStalled) << o.text;
  EXPECT_TRUE(named_as_stalled(o.text, "ehs-recorder")) << o.text;
}

// ehsctl under the same race (docs/ehsctl.md, "On a secure rig"): the
// stand-in above, named ehs-supervisor, and no real supervisor. ehsctl sees
// the handshake with "ehs-supervisor" stall, joins again with a fresh
// participant (security.start_attempts in all) and says so; without this it
// waited its whole --timeout and said only "no supervisor answered".
TEST_F(SecureRig, EhsctlJoinsAgainWhenItsHandshakeWithTheSupervisorStalls) {
  const ts::ScopedDir tmp;
  const int domain = 191;
  const std::string rig =
      write_local_rig(tmp.path + "/rig.pbtxt", "security { handshake_timeout_s: 1.5 start_attempts: 2 }\n");
  std::vector<std::string> args = stalling_stand_in_args("ehs-supervisor");
  // Transports as a supervisor of this localhost_only rig has them: ehsctl
  // joins by loopback UDP alone (ehsctl_transport), which a stand-in on every
  // interface without the loopback never hears on a host with other interfaces.
  args.push_back("--localhost-only");
  Intruder peer("ehs-supervisor", domain, args, tmp.path);
  peer.wait_running();
  const auto t0 = std::chrono::steady_clock::now();
  const ts::Output o =
      ts::run({EHSCTL_BIN, "--domain", std::to_string(domain), "--rig", rig, "--keystore",
               rig_ks(), "--identity", "op", "--timeout", "30", "status"},
              tmp.path + "/ehsctl.log", 60);
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(o.exit_code, 4) << o.text;
  EXPECT_NE(o.text.find("the DDS-Security handshake with ehs-supervisor did not finish within "
                        "1.5 s; joining again with a fresh participant (attempt 2 of 2)"),
            std::string::npos)
      << o.text;
  EXPECT_NE(o.text.find("the DDS-Security handshake with ehs-supervisor never finished in 2 "
                        "attempt(s)"),
            std::string::npos)
      << o.text;
  EXPECT_LT(took_s, 25.0) << "gave up on the stall, not at --timeout";
  peer.report();
}

// Test 5: bad material is refused before joining, with the file and the reason.
TEST_F(SecureRig, BadMaterialRefusesToStartNamingFileAndReason) {
  const ts::ScopedDir tmp;
  const std::string scenario = ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", kRunS);
  auto copy_ks = [&](const std::string& name) {
    const std::string to = tmp.path + "/" + name;
    fs::copy(rig_ks(), to, fs::copy_options::recursive);
    return to;
  };
  const std::string tampered = copy_ks("tampered");
  {
    std::string doc = ts::read_text(tampered + "/permissions.p7s");
    const auto at = doc.find("<default>DENY</default>");
    ASSERT_NE(at, std::string::npos);
    doc.replace(at, 23, "<default>ALLOW</default>");
    ts::write_text(tampered + "/permissions.p7s", doc);
  }
  const std::string expired = copy_ks("expired");
  pki(expired, {"--days", "-1", "issue", "plant", "stale"});
  const std::string mismatch = copy_ks("mismatch");
  fs::copy_file(mismatch + "/identities/filter/key.pem", mismatch + "/identities/plant/key.pem",
                fs::copy_options::overwrite_existing);
  const struct {
    std::string keystore, identity, file, reason;
  } cases[] = {
      {tampered, "plant", tampered + "/permissions.p7s", "signature does not verify"},
      {expired, "stale", expired + "/identities/stale/cert.pem", "certificate expired on"},
      {mismatch, "plant", mismatch + "/identities/plant/key.pem", "private key does not match"},
      {rig_ks(), "nobody", rig_ks() + "/identities/nobody/cert.pem", "certificate missing"},
  };
  for (const auto& c : cases) {
    const ts::Output o = ts::run({ts::bin("ehs-plant"), "--scenario", scenario, "--domain", "184",
                                  "--keystore", c.keystore, "--identity", c.identity},
                                 tmp.path + "/plant.log", 30);
    EXPECT_EQ(o.exit_code, kExitConfig) << o.text;
    EXPECT_NE(o.text.find("ehs-plant: configuration error: " + c.file + ": " + c.reason),
              std::string::npos)
        << o.text;
    EXPECT_EQ(o.text.find("Cannot create participant"), std::string::npos) << o.text;
  }
  // The launcher, for itself, the same way (before any service starts).
  const ts::Output o = rig_run(tmp.path, scenario, 184, {"--keystore", tampered});
  EXPECT_EQ(o.exit_code, kExitConfig) << o.text;
  EXPECT_NE(o.text.find(tampered + "/permissions.p7s: signature does not verify"), std::string::npos)
      << o.text;
}

// Test 3 through ehsctl: an observer's `start` is refused locally naming its
// role; forced past that check (a test-only flag) its command never reaches
// the supervisor, while an operator's does. The four services started by
// hand, real time, the supervisor operated (it waits for ehsctl).
TEST_F(SecureRig, EhsctlObserverCannotCommandTheSupervisor) {
  const ts::ScopedDir tmp;
  const int domain = 185;
  const std::string scenario = ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", 60);
  const std::string own_rig = tmp.path + "/rig.pbtxt";
  ts::write_text(own_rig,
                 "clock: REAL_TIME\ntransport: SHARED_MEMORY\nlocalhost_only: true\n"
                 "supervisor_auto_run: false\n");
  const std::vector<std::string> common = {"--scenario", scenario, "--rig", own_rig, "--domain",
                                           std::to_string(domain), "--keystore", rig_ks(),
                                           "--duration", "60"};
  std::vector<std::unique_ptr<ChildProcess>> services;
  for (const char* s : {"ehs-supervisor", "ehs-controller", "ehs-filter", "ehs-plant"}) {
    services.push_back(std::make_unique<ChildProcess>(
        s, ts::service_argv(s, common, {}), tmp.path + "/" + s + ".log"));
  }
  auto ctl = [&](const std::string& identity, const std::vector<std::string>& cmd) {
    std::vector<std::string> a = {EHSCTL_BIN, "--domain", std::to_string(domain), "--rig", own_rig,
                                  "--keystore", rig_ks(), "--identity", identity, "--timeout", "10"};
    a.insert(a.end(), cmd.begin(), cmd.end());
    return ts::run(a, tmp.path + "/ehsctl.log", 30);
  };
  const ts::Output refused = ctl("watcher", {"start"});
  EXPECT_EQ(refused.exit_code, 3) << refused.text;
  EXPECT_NE(refused.text.find("`start` refused: identity watcher has role observer, which may not "
                              "publish ehs/mode_command"),
            std::string::npos)
      << refused.text;
  const ts::Output forced = ctl("watcher", {"--test-skip-role-check", "estop"});
  EXPECT_NE(forced.exit_code, 0) << forced.text;
  EXPECT_NE(forced.text.find("ehs/mode_command"), std::string::npos) << forced.text;
  const ts::Output before = ctl("watcher", {"--json", "status"});
  ASSERT_EQ(before.exit_code, 0) << before.text;
  EXPECT_NE(before.text.find("\"commands_accepted\":0,\"commands_rejected\":0"), std::string::npos)
      << before.text;
  // The operator's estop arrives (so the observer's would have, unprotected).
  const ts::Output op = ctl("op", {"estop"});
  EXPECT_EQ(op.exit_code, 0) << op.text;
  const ts::Output after = ctl("watcher", {"--json", "status"});
  EXPECT_NE(after.text.find("\"commands_accepted\":1,"), std::string::npos) << after.text;
  EXPECT_NE(after.text.find("\"mode\":\"ESTOP\""), std::string::npos) << after.text;
  // The fault history names the sender by the identity it authenticated
  // with (the certificate subject of its identity token), not only its claim.
  const ts::Output faults = ctl("watcher", {"faults"});
  EXPECT_NE(faults.text.find("(ehsctl, identity "), std::string::npos) << faults.text;
  EXPECT_NE(faults.text.find("CN=op"), std::string::npos) << faults.text;
  for (auto& s : services) s->stop(std::chrono::milliseconds(3000));
}

// The exact bytes of the doubles the plant and the filter published (the
// sensor's x1 and the filtered p1 of every sample, from the run's trace).
std::vector<std::string> known_payloads(const std::string& trace_csv) {
  std::ifstream in(trace_csv);
  std::string header;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  const auto col = [&](const char* n) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  const std::size_t x1 = col("x1_meas"), p1 = col("p1_filt");
  std::vector<std::string> out;
  constexpr int kSkip = 10;  // the first samples are exact zeros
  int k = 0;
  for (std::string line; std::getline(in, line); ++k) {
    if (k < kSkip) continue;
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    for (const std::size_t i : {x1, p1}) {
      if (i >= cells.size()) continue;
      const double v = std::stod(cells[i]);
      out.emplace_back(reinterpret_cast<const char*>(&v), sizeof v);  // little endian, as CDR here
    }
  }
  return out;
}

std::size_t occurrences(const std::string& haystack, const std::vector<std::string>& needles) {
  std::size_t n = 0;
  for (const std::string& s : needles) {
    if (haystack.find(s) != std::string::npos) ++n;
  }
  return n;
}

// Test 7: a capture of loopback UDP during an encrypted run holds none of
// the samples' bytes; the same capture of an insecure run holds them.
TEST_F(SecureRig, EncryptedPayloadsNeverAppearOnTheWire) {
  ASSERT_EQ(std::system("command -v tcpdump >/dev/null"), 0) << "tcpdump missing (scripts/setup.sh)";
  const ts::ScopedDir tmp;
  const std::string scenario = ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", 0.5);
  const std::string own_rig = tmp.path + "/udp.pbtxt";
  ts::write_text(own_rig, "clock: LOCKSTEP\ntransport: UDP\nlocalhost_only: true\n"
                           "timing { startup_timeout_s: 30 }\n");
  std::map<bool, std::size_t> hits;
  std::map<bool, std::size_t> known;
  for (const bool secure : {true, false}) {
    const std::string cap = tmp.path + (secure ? "/secure.pcap" : "/insecure.pcap");
    const std::string cap_log = cap + ".log";
    ChildProcess dump("tcpdump", {"timeout", "60", "tcpdump", "-i", "lo", "-U", "-n", "-w", cap, "udp"},
                      cap_log);
    for (int i = 0; i < 500 && ts::read_text(cap_log).find("listening on") == std::string::npos; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_NE(ts::read_text(cap_log).find("listening on"), std::string::npos) << ts::read_text(cap_log);
    std::vector<std::string> extra = {"--rig", own_rig};
    if (secure) extra.insert(extra.end(), {"--keystore", rig_ks(), "--protection", "encrypt"});
    const ts::Output rig = rig_run(tmp.path, scenario, secure ? 186 : 187, extra);
    dump.signal(SIGINT);  // tcpdump writes what it has and leaves
    dump.stop(std::chrono::milliseconds(3000));
    ASSERT_EQ(rig.exit_code, 0) << rig.text;
    const std::vector<std::string> payloads = known_payloads(tmp.path + "/rig.csv");
    known[secure] = payloads.size();
    hits[secure] = occurrences(ts::read_text(cap), payloads);
  }
  EXPECT_GT(known[true], 500u);
  EXPECT_EQ(hits[true], 0u) << "of " << known[true] << " known doubles, on the wire encrypted";
  EXPECT_GT(hits[false], known[false] / 2) << "the insecure capture should hold them (the test can fail)";
}

// The local rig (localhost_only) is not discovered by a participant in
// another network namespace joined by a veth pair; without localhost_only it is.
TEST(LocalhostOnly, TheLocalRigIsNotDiscoveredFromAnotherHost) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root (ip netns)";
  const ts::ScopedDir tmp;
  const std::string id = std::to_string(getpid() % 100000);
  const std::string ns = "ehs-peer-" + id, here = "ehsh" + id, there = "ehsp" + id;
  const auto sh = [](const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); };
  struct Cleanup {
    std::string ns, here;
    ~Cleanup() {
      std::system(("ip netns del " + ns + " >/dev/null 2>&1").c_str());
      std::system(("ip link del " + here + " >/dev/null 2>&1").c_str());
    }
  } cleanup{ns, here};
  ASSERT_EQ(sh("ip netns add " + ns), 0) << "ip netns add failed";
  ASSERT_EQ(sh("ip link add " + here + " type veth peer name " + there), 0);
  ASSERT_EQ(sh("ip link set " + there + " netns " + ns), 0);
  ASSERT_EQ(sh("ip addr add 10.201.7.1/24 dev " + here + " && ip link set " + here + " up"), 0);
  const std::string in_ns = "ip netns exec " + ns + " ";
  ASSERT_EQ(sh(in_ns + "ip addr add 10.201.7.2/24 dev " + there + " && " + in_ns + "ip link set " +
               there + " up && " + in_ns + "ip link set lo up && " + in_ns +
               "ip route add 224.0.0.0/4 dev " + there),
            0);
  const std::string scenario = ts::scenario_file(tmp.path, "condition1_nominal.pbtxt", kRunS);
  std::map<bool, std::string> seen;
  for (const bool local : {true, false}) {
    const std::string own_rig = tmp.path + "/rig.pbtxt";
    ts::write_text(own_rig, std::string("clock: LOCKSTEP\ntransport: SHARED_MEMORY\nlocalhost_only: ") +
                                 (local ? "true" : "false") + "\n");
    const int domain = local ? 188 : 189;
    ChildProcess supervisor("ehs-supervisor",
                            {ts::bin("ehs-supervisor"), "--scenario", scenario, "--rig", own_rig,
                             "--domain", std::to_string(domain), "--duration", "4"},
                            tmp.path + "/supervisor.log");
    const ts::Output peer = ts::run({"ip", "netns", "exec", ns, EHS_INTRUDER_BIN, "--domain",
                                     std::to_string(domain), "--qos", qos_file(), "--duration", "2.5"},
                                    tmp.path + "/peer.log", 30);
    supervisor.stop(std::chrono::milliseconds(3000));
    seen[local] = line_of(peer.text, "participants discovered");
  }
  EXPECT_EQ(seen[true], "0") << "the localhost-only rig was discovered from the veth peer";
  EXPECT_NE(seen[false], "0") << "control: without localhost_only the peer discovers it";
}

}  // namespace
}  // namespace ehs::services
