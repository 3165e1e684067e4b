#include "recording/report/event_log.h"

#include <array>
#include <cstdio>
#include <optional>
#include <ostream>

namespace ehs::recording::report {
namespace {

std::string mode_name(SupervisorMode m) {
  // "MODE_RUNNING" -> "RUNNING", as the supervisor and ehsctl print modes.
  const std::string& full = SupervisorMode_Name(m);
  const std::string prefix = "MODE_";
  return full.rfind(prefix, 0) == 0 ? full.substr(prefix.size()) : full;
}

std::string command_name(const ModeCommand& c) {
  std::string full = ModeCommandKind_Name(c.command());
  const std::string prefix = "CMD_";
  if (full.rfind(prefix, 0) == 0) full = full.substr(prefix.size());
  for (char& ch : full) ch = static_cast<char>(ch == '_' ? ' ' : std::tolower(ch));
  if (c.command() == CMD_SWITCH_LAW) full += " " + c.law();
  return full;
}

std::string lifecycle_name(LifecycleState s) {
  const std::string& full = LifecycleState_Name(s);
  const std::string prefix = "LIFECYCLE_";
  return full.rfind(prefix, 0) == 0 ? full.substr(prefix.size()) : full;
}

}  // namespace

std::vector<Event> events(const Recording& recording) {
  std::vector<Event> out;
  std::optional<SupervisorStatus> last_status;
  std::optional<bool> last_safe;
  for (const Record& r : recording.records) {
    if (r.has_mode_command()) {
      const ModeCommand& c = r.mode_command();
      out.push_back({c.t(), c.client().empty() ? "operator" : c.client(),
                     "command '" + command_name(c) + "' (request " +
                         std::to_string(c.request_id()) + ")"});
    } else if (r.has_mode_ack()) {
      const ModeAck& a = r.mode_ack();
      std::string what = "request " + std::to_string(a.request_id()) +
                         (a.accepted() ? " accepted" : " REJECTED");
      if (!a.reason().empty()) what += ": " + a.reason();
      what += " (mode " + mode_name(a.mode_after()) + ")";
      out.push_back({a.t(), "supervisor", what});
    } else if (r.has_status()) {
      const SupervisorStatus& s = r.status();
      if (!last_status) {
        out.push_back({s.t(), "supervisor",
                       "mode " + mode_name(s.mode()) + ", law " + s.active_law()});
      } else {
        if (s.mode() != last_status->mode()) {
          out.push_back({s.t(), "supervisor",
                         "mode " + mode_name(last_status->mode()) + " -> " + mode_name(s.mode())});
        }
        if (s.active_law() != last_status->active_law()) {
          out.push_back({s.t(), "supervisor",
                         "law " + last_status->active_law() + " -> " + s.active_law()});
        }
      }
      const std::string previous_fault = last_status ? last_status->fault_reason() : "";
      if (s.fault_reason() != previous_fault) {
        out.push_back({s.t(), "supervisor",
                       s.fault_reason().empty() ? "fault cleared" : "fault: " + s.fault_reason()});
      }
      last_status = s;
    } else if (r.has_command()) {
      const bool safe = r.command().safe_state();
      if (last_safe.has_value() ? safe != *last_safe : safe) {
        out.push_back({r.command().t(), "valve",
                       safe ? "safe state entered (seq " + std::to_string(r.command().seq()) + ")"
                            : "safe state left (seq " + std::to_string(r.command().seq()) + ")"});
      }
      last_safe = safe;
    } else if (r.has_service_state()) {
      const ServiceState& s = r.service_state();
      std::string what = lifecycle_name(s.state());
      if (s.pid() != 0) what += " (pid " + std::to_string(s.pid()) + ")";
      if (!s.detail().empty()) what += ": " + s.detail();
      out.push_back({s.t(), s.service(), what});
    }
  }
  return out;
}

void print_events(std::ostream& out, const Recording& recording, const std::vector<Event>& ev) {
  if (ev.empty()) {
    out << recording.path << ": no supervisor or service events";
    if (recording.header.source() == EHS_SIM) out << " (an ehs-sim run has no supervisor)";
    out << "\n";
    return;
  }
  std::array<char, 64> t{};
  for (const Event& e : ev) {
    std::snprintf(t.data(), t.size(), "t=%10.4f s  ", e.t);
    out << t.data() << e.source << ": " << e.what << "\n";
  }
}

}  // namespace ehs::recording::report
