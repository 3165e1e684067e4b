// ehsctl: operate and watch the distributed EHS rig (docs/ehsctl.md).
//
//   ehsctl [--domain N] [--rig FILE] [--json] [--timeout S] COMMAND
//   COMMAND: status | watch [--count N] [--period S] | arm | start | hold | stop
//            | estop | reset | switch pid|drc|narc [--reset-estimates] | faults | misses
//
// Exit codes: 0 done / accepted, 3 rejected (the reason is printed),
// 4 no supervisor answered within --timeout (or, secure, its handshake never
// finished in security.start_attempts fresh participants), 2 usage or configuration error,
// 1 anything else (the middleware refused).

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "config/config_error.h"
#include "config/config_loader.h"
#include "dashboard_cli/dashboard_client.h"
#include "dashboard_cli/dashboard_view.h"
#include "services/app/cli_checks.h"
#include "security/role_table.h"
#include "services/app/rig_config.h"
#include "services/pubsub/security_settings.h"
#include "services/topics/topic_names.h"
#include "services/topics/conversions.h"
#include "supervisor/mode.h"

namespace ehs::dashboard {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitRejected = 3;
constexpr int kExitNoSupervisor = 4;
constexpr std::size_t kTrendLength = 60;
// ModeCommand.client is a string<64> (idl/ehs_topics.idl); the supervisor echoes at most 63.
constexpr std::size_t kMaxClientChars = 63;
// --timeout: from a millisecond (the wait's resolution) to an hour.
constexpr double kMinTimeoutS = 1e-3;
constexpr double kMaxTimeoutS = 3600.0;
// watch: after the first status, gather the other topics for this long before the first screen.
constexpr std::chrono::milliseconds kFirstScreenWait{300};

struct Options {
  int domain = -1;
  std::string rig = services::kDefaultRigFile;
  std::string qos;
  bool json = false;
  double timeout_s = 5.0;
  int count = 0;          // watch: refreshes, 0 = until interrupted
  double period_s = 0.2;  // watch: refresh period (several times a second)
  std::string scenario;   // watch: the nominal model and gains the estimates are read against
  std::string law;
  bool reset_estimates = false;
  std::string keystore;  // DDS-Security on with this keystore
  std::string identity;  // the keystore identity (default: operator)
  std::string roles = security::kDefaultRoleTable;
  bool skip_role_check = false;  // tests only: send what the role may not
  std::string client;  // ModeCommand.client; default ehsctl@PID
};

// Under DDS-Security, a command the identity's role may not publish is
// refused here, naming the role (Fast DDS would refuse the writer anyway,
// with a message that says nothing of roles).
bool command_allowed(const std::string& cmd, const Options& o, const config::RigConfig& rig) {
  if (!rig.security().enabled() || o.skip_role_check) return true;
  const security::CertificateInfo id = services::check_security_material(rig, "ehsctl");
  const security::RoleTable table = security::load_role_table(o.roles);
  if (table.may_publish(id.role, services::topics::kModeCommand)) return true;
  std::fprintf(stderr,
               "ehsctl: `%s` refused: identity %s has role %s, which may not publish %s "
               "(%s); use an operator identity (--identity)\n",
               cmd.c_str(), id.common_name.c_str(), id.role.c_str(), services::topics::kModeCommand,
               o.roles.c_str());
  return false;
}

void print(const std::string& s) {
  std::fputs(s.c_str(), stdout);
  std::fflush(stdout);
}

// Why nothing answered, by what was missing (DashboardClient::Missing).
void no_supervisor(const Options& o, const config::RigConfig& rig, const DashboardClient& client,
                   const std::string& cmd) {
  using Missing = DashboardClient::Missing;
  switch (client.missing()) {
    case Missing::kCommandPath:
      std::fprintf(stderr,
                   "ehsctl: no supervisor answered within %.3g s on DDS domain %u: its status "
                   "came, but its command reader or its ack writer never matched this ehsctl; "
                   "`%s` was not sent\n",
                   o.timeout_s, rig.domain_id(), cmd.c_str());
      return;
    case Missing::kAck:
      std::fprintf(stderr,
                   "ehsctl: no supervisor answered within %.3g s on DDS domain %u: `%s` was sent "
                   "(%d time(s), one request id) but no ack came; it may have been executed: "
                   "check `ehsctl status` before sending it again\n",
                   o.timeout_s, rig.domain_id(), cmd.c_str(), client.sends());
      return;
    case Missing::kNothing:
    case Missing::kStatus:
      break;
  }
  std::fprintf(stderr,
               "ehsctl: no supervisor answered within %.3g s on DDS domain %u "
               "(is ehs-supervisor running with the same --domain and --rig?); DDS endpoints: %s\n",
               o.timeout_s, rig.domain_id(), client.discovery_summary().c_str());
}

std::chrono::milliseconds timeout_of(const Options& o) {
  return std::chrono::milliseconds(static_cast<long long>(o.timeout_s * 1e3));
}

// One attempt with one participant: the exit code, or kExitNoSupervisor
// (nothing printed: the caller says why).
int operate(DashboardClient& client, const std::string& cmd, const Options& o,
            const config::ControllerConfig& controller) {
  const auto timeout = timeout_of(o);
  // The mode commands by their names in supervisor/mode.h (values of ModeCommandKind).
  if (const auto kind = supervisor::parse_command_kind(cmd)) {
    const auto wire_kind = static_cast<msg::ModeCommandKind>(*kind);
    msg::ControlLawId law = msg::LAW_NARC;
    std::string what = cmd;
    if (*kind == supervisor::CommandKind::kSwitchLaw) {
      law = services::to_msg(control::parse_law(o.law));  // CLI11 checked the name
      what += " " + o.law + (o.reset_estimates ? " --reset-estimates" : "");
    }
    const auto ack = client.command(wire_kind, law, o.reset_estimates, timeout);
    if (!ack) return kExitNoSupervisor;
    print(o.json ? ack_json(what, *ack) + "\n" : ack_text(what, *ack));
    return ack->accepted() ? kExitOk : kExitRejected;
  }

  if (!client.wait_for_supervisor(timeout)) return kExitNoSupervisor;
  if (cmd == "status") {
    const Snapshot s = client.snapshot();
    print(o.json ? status_json(*s.status) + "\n" : status_text(*s.status));
    return kExitOk;
  }
  if (cmd == "faults") {
    const Snapshot s = client.snapshot();
    print(o.json ? faults_json(*s.status) + "\n" : faults_text(*s.status));
    return kExitOk;
  }
  if (cmd == "misses") {
    std::this_thread::sleep_for(kFirstScreenWait);  // the durable timing stats of every service
    const Snapshot s = client.snapshot();
    print(o.json ? misses_json(s) + "\n" : misses_text(s));
    return kExitOk;
  }
  // watch
  const bool ansi = !o.json && isatty(STDOUT_FILENO) != 0;
  ErrorTrend trend(kTrendLength);
  std::this_thread::sleep_for(kFirstScreenWait);
  const auto period = std::chrono::duration<double>(o.period_s);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; o.count == 0 || i < o.count; ++i) {
    const Snapshot s = client.snapshot();
    if (s.request) trend.add(s.request->z1());
    print(o.json ? watch_json(s, controller) + "\n" : watch_text(s, trend, ansi, controller));
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  return kExitOk;
}

int run(const std::string& cmd, const Options& o) {
  config::RigConfig rig = services::load_rig_config(config::resolve_config_path(o.rig));
  if (o.domain >= 0) {
    rig.set_domain_id(static_cast<std::uint32_t>(o.domain));
    services::validate_rig_config(rig, "--domain");
  }
  if (!o.qos.empty()) rig.set_qos_profile_file(o.qos);
  rig.set_transport(rig.ehsctl_transport());  // ehs_rig.proto, ehsctl_transport
  // Longer than a command lives (ehs_rig.proto, ehsctl_participant_lease_s).
  rig.mutable_timing()->set_participant_lease_s(rig.timing().ehsctl_participant_lease_s());
  if (!o.keystore.empty()) {
    rig.mutable_security()->set_enabled(true);
    rig.mutable_security()->set_keystore(o.keystore);
  }
  if (!o.identity.empty()) rig.mutable_security()->set_identity(o.identity);
  // Before joining the domain: the material (file and reason) and the role.
  if (rig.security().enabled()) services::check_security_material(rig, "ehsctl");
  const bool is_command = cmd != "status" && cmd != "watch" && cmd != "faults" && cmd != "misses";
  if (is_command && !command_allowed(cmd, o, rig)) return kExitRejected;
  const std::string qos_file = config::resolve_config_path(rig.qos_profile_file());
  if (access(qos_file.c_str(), R_OK) != 0) {
    throw config::ConfigError(qos_file, 0, "qos_profile_file", "cannot read the QoS profile file");
  }
  // Loaded (and checked) before joining the domain.
  const config::ControllerConfig controller =
      o.scenario.empty() ? config::ControllerConfig() : config::load_scenario(o.scenario).controller();
  // Under DDS-Security a handshake with the supervisor that never finishes
  // (Fast DDS 2.9.1, docs/security.md "Known limits") is met as the services
  // meet it: a fresh participant, up to security.start_attempts in all.
  const std::uint32_t attempts = rig.security().enabled() ? rig.security().start_attempts() : 1;
  for (std::uint32_t attempt = 1;; ++attempt) {
    {
      DashboardClient client(rig, qos_file, cmd == "watch",
                             o.client.empty()
                                 ? "ehsctl@" + std::to_string(static_cast<long long>(getpid()))
                                 : o.client);
      const int rc = operate(client, cmd, o, controller);
      if (rc != kExitNoSupervisor) return rc;
      if (!client.supervisor_handshake_stalled()) {
        no_supervisor(o, rig, client, cmd);
        return kExitNoSupervisor;
      }
    }
    if (attempt >= attempts) {
      std::fprintf(stderr,
                   "ehsctl: no supervisor answered: the DDS-Security handshake with %s never "
                   "finished in %u attempt(s) of %.3g s (Fast DDS 2.9.1's handshake race, "
                   "docs/security.md \"Known limits\"; security.start_attempts in the rig file)\n",
                   services::topics::kServiceSupervisor, attempts,
                   rig.security().handshake_timeout_s());
      return kExitNoSupervisor;
    }
    std::fprintf(stderr,
                 "ehsctl: the DDS-Security handshake with %s did not finish within %.3g s; "
                 "joining again with a fresh participant (attempt %u of %u)\n",
                 services::topics::kServiceSupervisor, rig.security().handshake_timeout_s(),
                 attempt + 1, attempts);
  }
}

}  // namespace
}  // namespace ehs::dashboard

int main(int argc, char** argv) {
  using ehs::dashboard::Options;
  Options o;
  CLI::App app{"ehsctl: operate and watch the distributed EHS rig (docs/ehsctl.md)"};
  app.require_subcommand(1);
  app.add_option("--domain", o.domain, "DDS domain id (overrides the rig config)")
      ->check(ehs::services::domain_id_check());
  app.add_option("--rig", o.rig, "Rig config file: transport and discovery, as the services")
      ->capture_default_str();
  app.add_option("--qos", o.qos, "Fast DDS XML profile file (overrides the rig config)");
  app.add_option("--keystore", o.keystore, "DDS-Security on, with this keystore (docs/security.md)");
  app.add_option("--identity", o.identity, "DDS-Security identity in the keystore (default: operator)");
  app.add_option("--roles", o.roles, "Role table for the local check of commands")
      ->capture_default_str();
  // Tests only (tests/security): skip the local role check to show that the
  // rig itself refuses the command. Hidden from --help.
  app.add_flag("--test-skip-role-check", o.skip_role_check)->group("");
  app.add_option("--client", o.client,
                 "Name the commands carry into the fault history (default ehsctl@PID)")
      ->check(CLI::Validator(
          [](std::string& s) {
            return s.empty() || s.size() > ehs::dashboard::kMaxClientChars
                       ? "1 to " + std::to_string(ehs::dashboard::kMaxClientChars) + " characters"
                       : std::string();
          },
          "NAME"));
  app.add_flag("--json", o.json, "Print JSON (one object per line) for scripts");
  app.add_option("--timeout", o.timeout_s, "Seconds to wait for the supervisor")
      ->capture_default_str()
      ->check(ehs::services::finite_range(ehs::dashboard::kMinTimeoutS, ehs::dashboard::kMaxTimeoutS));
  app.fallthrough();
  app.add_subcommand("status", "Mode, active law, fault and counters");
  CLI::App* watch = app.add_subcommand("watch", "Live view, several refreshes a second");
  watch->add_option("--count", o.count, "Stop after this many refreshes (0 = until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  watch->add_option("--period", o.period_s, "Seconds between refreshes")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 60.0));
  watch->add_option("--scenario", o.scenario,
                    "The rig's scenario: estimates are shown as ratios to its controller's nominal "
                    "model, with its bounds (default: the schema's nominal model and gains)");
  app.add_subcommand("arm", "STANDBY -> ARMED");
  app.add_subcommand("start", "ARMED or HOLD -> RUNNING (needs fresh controller requests)");
  app.add_subcommand("hold", "RUNNING -> HOLD (safe state, not latched)");
  app.add_subcommand("stop", "-> STANDBY (valve null)");
  app.add_subcommand("estop", "Emergency stop: valve null, latched until reset");
  app.add_subcommand("reset", "Clear a latched FAULT or ESTOP (then arm and start)");
  CLI::App* sw = app.add_subcommand("switch", "Switch the control law bumplessly");
  sw->add_option("law", o.law, ehs::control::known_law_names())
      ->required()
      ->check(CLI::IsMember(ehs::control::control_law_names()));
  sw->add_flag("--reset-estimates", o.reset_estimates,
               "Restart the incoming law from nominal (default: keep its estimates)");
  app.add_subcommand("faults", "Latched fault history");
  app.add_subcommand("misses", "Deadline-miss, watchdog and lost-sample counters");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return ehs::dashboard::kExitUsage;
  }
  const std::string cmd = app.get_subcommands().front()->get_name();
  try {
    return ehs::dashboard::run(cmd, o);
  } catch (const ehs::config::ConfigError& e) {
    std::fprintf(stderr, "ehsctl: configuration error: %s\n", e.what());
    return ehs::dashboard::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ehsctl: %s\n", e.what());
    return ehs::dashboard::kExitFailure;
  }
}
