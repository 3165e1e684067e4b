// ehs-rig: the launcher of the distributed rig on this machine.
//
//   ehs-rig run SCENARIO [--controller narc] [--gains stable] [--noise] [--rig FILE]
//               [--domain N] [--qos FILE] [--out trace.csv] [--keep DIR] [--record FILE]
//   ehs-rig table1 [--gains stable] [--rig FILE] [--domain N] [--parallel 4] [--json]
//                  [--record-dir DIR] [--duration S]
//
// `run` starts ehs-supervisor, ehs-controller, ehs-filter and ehs-plant (and
// fast-discovery-server when the rig config asks for it), runs the scenario,
// stops everything, prints the metrics and timing statistics; a process that
// dies is named with the reason and the exit status is non-zero. `table1` runs
// the paper's Table 1 through the rig (lockstep unless --rig says otherwise)
// and prints it as `ehs-sim table1` does. --record / --record-dir add
// ehs-recorder to each run (docs/recording.md); --record-dir also draws the
// figures, as `ehs-sim table1 --record-dir` does.

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "common/output_file.h"
#include "config/config_loader.h"
#include "controller/control_law_factory.h"
#include "services/app/cli_checks.h"
#include "services/app/cpu_affinity.h"
#include "services/app/rig_config.h"
#include "services/app/exit_codes.h"
#include "services/app/service_config.h"
#include "services/launcher/domain_pool.h"
#include "services/launcher/rig_runner.h"
#include "services/launcher/run_guardian.h"
#include "services/launcher/stale_shm.h"
#include "services/launcher/secure_rig.h"
#include "services/launcher/work_dir.h"
#include "recording/report/table1_figures.h"
#include "run/tracking_metrics.h"
#include "services/timing/topic_monitor.h"
#include "services/topics/conversions.h"
#include "sim/table1.h"
#include "sim/trace_writer.h"

namespace {

namespace svc = ehs::services;

constexpr unsigned kMaxDomainId = 232;  // table1's rigs: consecutive domains from the base
constexpr unsigned kMaxParallel = 18;  // one rig per case of Table 1
// How long the run guardian lets the services stop cleanly (SIGTERM) after
// ehs-rig died before it kills them: the launcher's own stop grace.
constexpr std::chrono::milliseconds kGuardianGrace{5000};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ehs-rig: run the distributed EHS rig (four processes over Fast DDS) on this machine"};
  app.require_subcommand(1);
  std::string scenario_file, law = ehs::control::default_law_name(), gains = "stable", rig_file = svc::kDefaultRigFile;
  std::string qos, out_file, keep, record_file, record_dir;
  int domain = -1;
  bool noise = false, json = false;
  unsigned parallel = 4;  // lockstep rigs wait on wake-ups: 4 fill 2 cores (docs/benchmarks.md)
  double timeout_s = 0;
  double case_duration_s = 0;
  bool secure = false;
  std::string keystore, protection;

  auto* run = app.add_subcommand("run", "Run one scenario through the rig");
  run->add_option("scenario", scenario_file, "Scenario file (a path, or a name in configs/)")
      ->required();
  run->add_option("--controller", law, "Control law: " + ehs::control::known_law_names())
      ->capture_default_str()
      ->check(CLI::IsMember(ehs::control::control_law_names()));
  run->add_flag("--noise", noise, "Switch the standard sensor noise on");
  run->add_option("--out", out_file, "Per-sample trace CSV (the format of ehs-sim run --out)");
  run->add_option("--keep", keep, "Keep the run's files (configs, records, logs) in this directory");
  run->add_option("--record", record_file,
                  "Record every topic with ehs-recorder into this file (for ehs-report)");
  auto* table1 = app.add_subcommand("table1", "The paper's Table 1 through the rig");
  table1->add_option("--record-dir", record_dir,
                     "Write each case's recording and the figures (PNG) into this directory");
  table1->add_option("--duration", case_duration_s,
                     "Run every case for this many plant seconds instead of its own (quick looks)")
      ->check(CLI::PositiveNumber);
  table1->add_flag("--json", json, "Print JSON instead of the table");
  table1->add_option("--parallel", parallel, "Rigs run at once (each on its own domain)")
      ->capture_default_str()->check(CLI::Range(1u, kMaxParallel));
  for (CLI::App* sub : {run, table1}) {
    sub->add_option("--gains", gains, "Gains preset (stable, paper) or a ControllerConfig file")
        ->capture_default_str();
    sub->add_option("--rig", rig_file, "Rig config file")->capture_default_str();
    sub->add_option("--domain", domain, "DDS domain id (overrides the rig config)")
        ->check(svc::domain_id_check());
    sub->add_option("--qos", qos, "Fast DDS XML profile file (overrides the rig config)");
    sub->add_option("--timeout", timeout_s,
                    "Give up on a run after this many seconds (0: start-up timeout + 2 x duration "
                    "+ a margin)")
        ->check(svc::finite_range(0.0, svc::kMaxWallTimeS));
    sub->add_flag("--secure", secure,
                  "DDS-Security on (a throw-away keystore unless --keystore or the rig file names one)");
    sub->add_option("--keystore", keystore, "DDS-Security on, with this keystore (ehs-pki)");
    sub->add_option("--protection", protection, "Payload protection under --secure")
        ->check(CLI::IsMember({"none", "sign", "encrypt"}));
  }
  CLI11_PARSE(app, argc, argv);
  // A closed output (`ehs-rig run ... | head -3`) must not kill the launcher
  // in the middle of a run: writes fail instead, the run ends cleanly.
  std::signal(SIGPIPE, SIG_IGN);

  // Configure: everything is validated before any process starts, by the
  // services' own configure step (services/app/service_config.h).
  ehs::config::RigConfig rig;
  struct Throwaway {  // the throw-away keystore of --secure, removed on the way out
    std::string path;
    ~Throwaway() {
      if (!path.empty()) std::filesystem::remove_all(path);
    }
  } throwaway;
  std::string qos_file;
  std::string rig_path;
  try {
    svc::RigSetup setup = svc::configure_rig(rig_file, domain, qos);
    // Every service starts on this machine: its CPUs must be here.
    const std::string pinned = svc::unavailable_affinity_cpu(setup.rig);
    if (!pinned.empty()) throw ehs::config::ConfigError(rig_file, 0, "cpu_affinity", pinned);
    rig = std::move(setup.rig);
    qos_file = std::move(setup.qos_file);
    rig_path = std::move(setup.rig_path);
    if (secure || !keystore.empty()) rig.mutable_security()->set_enabled(true);
    if (!keystore.empty()) rig.mutable_security()->set_keystore(keystore);
    if (!protection.empty()) {
      ehs::config::RigSecurity::Protection p{};
      ehs::config::RigSecurity::Protection_Parse(
          protection == "none" ? "NONE" : protection == "sign" ? "SIGN" : "ENCRYPT", &p);
      rig.mutable_security()->set_protection(p);
    }
    if (rig.security().enabled()) {
      throwaway.path = svc::make_work_dir("");
      svc::prepare_secure_rig(rig, svc::own_directory(), throwaway.path + "/keystore");
    }
  } catch (const ehs::config::ConfigError& e) {
    std::cerr << "ehs-rig: configuration error: " << e.what() << "\n";
    return svc::kExitConfig;
  } catch (const std::runtime_error& e) {  // the throw-away keystore
    std::cerr << "ehs-rig: " << e.what() << "\n";
    return svc::kExitFailure;
  }

  // Before any thread: the children and temporary folders die with ehs-rig.
  std::optional<svc::RunGuardian> guardian;
  try {
    guardian.emplace(kGuardianGrace);
    // Private keys too: the throw-away keystore goes whatever ends ehs-rig.
    if (!throwaway.path.empty()) guardian->watch_dir(throwaway.path);
  } catch (const std::exception& e) {
    std::cerr << "ehs-rig: " << e.what() << "\n";
    return svc::kExitFailure;
  }
  // Shared-memory files of Fast DDS processes that died without closing them
  // (kill -9, a crash): removed before this rig's processes start.
  const svc::StaleShmReport stale = svc::clean_stale_fastdds_shm();
  if (!stale.removed.empty()) {
    std::cerr << "ehs-rig: removed " << stale.removed.size()
              << " stale Fast DDS shared-memory files of dead processes\n";
  }
  auto temporary_dir = [&guardian](const std::string& keep_dir) {
    const std::string dir = svc::make_work_dir(keep_dir);
    if (keep_dir.empty()) guardian->watch_dir(dir);
    return dir;
  };
  auto drop_dir = [&guardian](const std::string& dir) {
    svc::remove_work_dir(dir);
    guardian->release_dir(dir);
  };

  try {
    if (run->parsed()) {
      svc::RigRunRequest req;
      try {
        req.scenario = svc::configure_scenario(scenario_file, gains, noise);
        svc::check_rig_against_scenario(rig, req.scenario, rig_path);
        svc::check_run_fits_in_memory(req.scenario, scenario_file, svc::physical_memory_bytes());
      } catch (const ehs::config::ConfigError& e) {
        std::cerr << "ehs-rig: configuration error: " << e.what() << "\n";
        return svc::kExitConfig;
      }
      req.law = law;
      req.rig = rig;
      req.qos_file = qos_file;
      req.bin_dir = svc::own_directory();
      req.work_dir = temporary_dir(keep);
      req.process_group = guardian->process_group();
      req.timeout_s = timeout_s;
      req.record_file = record_file;
      svc::RigRunResult r;
      try {
        r = svc::run_rig(req);
      } catch (const svc::RigFailure& e) {
        std::cerr << "ehs-rig: run failed: " << e.what() << "\n  (files kept in " << req.work_dir
                  << ")\n";
        guardian->release_dir(req.work_dir);
        return svc::kExitFailure;
      }
      if (!out_file.empty()) {
        ehs::write_file(out_file, [&r](std::ostream& out) {
          ehs::sim::TraceWriter writer(out);
          for (const auto& s : r.samples) writer.write(s);
        });
      }
      std::printf("%s\n%s\n", ehs::run::metrics_line(req.scenario.name(), law, r.metrics).c_str(),
                  ehs::run::exact_metrics_line(r.metrics).c_str());
      std::printf("%s clock, %zu samples in %.2f s wall time (%.0f samples/s)\n",
                  rig.clock() == ehs::config::RigConfig::LOCKSTEP ? "lockstep" : "real-time",
                  r.samples.size(), r.wall_time_s,
                  static_cast<double>(r.samples.size()) / r.wall_time_s);
      for (const auto& st : r.stats) std::printf("  %s\n", svc::describe(st).c_str());
      if (!r.supervisor_detail.empty()) {
        std::printf("  supervisor: %s\n", r.supervisor_detail.c_str());
      }
      if (keep.empty()) drop_dir(req.work_dir);
      if (r.fault_latched) {
        std::cerr << "ehs-rig: the run ended with a latched fault: " << r.supervisor_detail
                  << "\n";
        return svc::kExitRunFaulted;
      }
      return svc::kExitOk;
    }
    if (table1->parsed()) {
      auto cases = ehs::sim::table1_cases(gains);
      if (case_duration_s > 0) {
        for (auto& c : cases) c.scenario.set_duration_s(case_duration_s);
      }
      for (const auto& c : cases) {
        svc::check_run_fits_in_memory(c.scenario, "--duration", svc::physical_memory_bytes());
      }
      std::vector<std::string> files;
      if (!record_dir.empty()) {
        std::filesystem::create_directories(record_dir);
        files = ehs::recording::report::table1_recording_files(cases, record_dir);
      }
      std::atomic<unsigned> faulted{0};
      svc::DomainPool domains(rig.domain_id(), parallel, kMaxDomainId);
      const auto entries = ehs::sim::run_table1(
          cases,
          [&](const ehs::run::Table1Case& c) {
            svc::RigRunRequest req;
            req.scenario = c.scenario;
            req.law = c.law;
            req.rig = rig;
            const svc::DomainPool::Lease held(domains, domains.take());
            req.rig.set_domain_id(held.domain());
            req.qos_file = qos_file;
            req.bin_dir = svc::own_directory();
            req.work_dir = temporary_dir("");
            req.process_group = guardian->process_group();
            req.timeout_s = timeout_s;
            req.verbose = false;
            if (!files.empty()) {
              req.record_file = files[static_cast<std::size_t>(&c - cases.data())];
            }
            svc::RigRunResult r;
            try {
              r = svc::run_rig(req);
            } catch (const svc::RigFailure& e) {  // the run names itself; its files stay
              guardian->release_dir(req.work_dir);
              throw svc::RigFailure(c.scenario.name() + " " + c.law + (c.noisy ? " with noise" : "") +
                                    " failed: " + e.what() + "\n  (files kept in " + req.work_dir + ")");
            }
            drop_dir(req.work_dir);
            if (r.fault_latched) {
              ++faulted;
              std::cerr << "ehs-rig: " << c.scenario.name() << " " << c.law
                        << " ended with a latched fault: " << r.supervisor_detail << "\n";
            }
            return r.metrics;
          },
          parallel);
      if (!record_dir.empty()) ehs::recording::report::write_table1_figures(cases, files, record_dir);
      if (json) {
        ehs::sim::print_table1_json(std::cout, entries);
      } else {
        ehs::sim::print_table1(std::cout, entries);
      }
      return faulted > 0 ? svc::kExitRunFaulted : svc::kExitOk;
    }
  } catch (const ehs::config::ConfigError& e) {
    std::cerr << "ehs-rig: configuration error: " << e.what() << "\n";
    return svc::kExitConfig;
  } catch (const std::exception& e) {
    std::cerr << "ehs-rig: " << e.what() << "\n";
    return svc::kExitFailure;
  }
  return svc::kExitOk;
}
