#include "recording/report/event_log.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <optional>
#include <ostream>
#include <utility>

#include "services/topics/conversions.h"
#include "supervisor/mode.h"

namespace ehs::recording::report {
namespace {

std::string mode_name(msg::SupervisorMode m) {
  const auto v = static_cast<int>(m);
  if (v < 0 || v >= supervisor::kModeCount) return "mode " + std::to_string(v);
  return std::string(supervisor::to_string(static_cast<supervisor::Mode>(v)));
}

std::string law_name(msg::ControlLawId id) { return std::string(services::law_name(id)); }

std::string command_name(const msg::ModeCommand& c) {
  const auto v = static_cast<int>(c.command());
  if (v < 0 || v >= supervisor::kCommandKindCount) return "command " + std::to_string(v);
  const auto kind = static_cast<supervisor::CommandKind>(v);
  std::string out(supervisor::to_string(kind));
  if (kind == supervisor::CommandKind::kSwitchLaw) out += " " + law_name(c.law());
  return out;
}

std::string lifecycle_name(msg::LifecycleState s) {
  switch (s) {
    case msg::LIFECYCLE_CONFIGURED: return "CONFIGURED";
    case msg::LIFECYCLE_ACTIVE: return "ACTIVE";
    case msg::LIFECYCLE_INACTIVE: return "INACTIVE";
    case msg::LIFECYCLE_FINISHED: return "FINISHED";
    case msg::LIFECYCLE_FAILED: return "FAILED";
  }
  return "state " + std::to_string(static_cast<int>(s));
}

// Control topics carry no plant time: an event gets the newest sample time of
// a sensor sample before it in the file.
class PlantClock {
 public:
  explicit PlantClock(const Recording& r) {
    double newest = 0.0;
    for (const auto& d : r.all<msg::SensorSample>()) {
      newest = std::max(newest, d.msg.stamp().sample_time_s());
      at_.emplace_back(d.index, newest);
    }
  }
  double at(std::size_t index) const {
    const auto it = std::upper_bound(at_.begin(), at_.end(), std::make_pair(index, 1e300));
    return it == at_.begin() ? 0.0 : std::prev(it)->second;
  }

 private:
  std::vector<std::pair<std::size_t, double>> at_;
};

}  // namespace

std::vector<Event> events(const Recording& recording) {
  const PlantClock clock(recording);
  std::vector<std::pair<std::size_t, Event>> out;  // file index, event
  for (const auto& d : recording.all<msg::ModeCommand>()) {
    const msg::ModeCommand& c = d.msg;
    out.push_back({d.index, {clock.at(d.index), c.client().size() == 0 ? "operator" : c.client().to_string(),
                             "command '" + command_name(c) + "' (request " +
                                 std::to_string(c.request_id()) + ")"}});
  }
  for (const auto& d : recording.all<msg::ModeAck>()) {
    const msg::ModeAck& a = d.msg;
    std::string what = "request " + std::to_string(a.request_id()) +
                       (a.accepted() ? " accepted" : " REJECTED");
    if (a.reason().size() != 0) what += ": " + a.reason().to_string();
    what += " (mode " + mode_name(a.mode_after()) + ")";
    out.push_back({d.index, {clock.at(d.index), "supervisor", what}});
  }
  std::optional<msg::SupervisorStatus> last;
  for (const auto& d : recording.all<msg::SupervisorStatus>()) {
    const msg::SupervisorStatus& s = d.msg;
    const double t = s.last_sample_time_s();
    auto add = [&](std::string what) { out.push_back({d.index, {t, "supervisor", std::move(what)}}); };
    if (!last) {
      add("mode " + mode_name(s.mode()) + ", law " + law_name(s.active_law()));
    } else {
      if (s.mode() != last->mode()) add("mode " + mode_name(last->mode()) + " -> " + mode_name(s.mode()));
      if (s.active_law() != last->active_law()) {
        add("law " + law_name(last->active_law()) + " -> " + law_name(s.active_law()));
      }
    }
    const std::string previous_fault = last ? last->fault_reason().to_string() : "";
    if (s.fault_reason().to_string() != previous_fault) {
      add(s.fault_reason().size() == 0 ? "fault cleared" : "fault: " + s.fault_reason().to_string());
    }
    last = s;
  }
  std::optional<bool> last_safe;
  for (const auto& d : recording.all<msg::ValveCommand>()) {
    const bool safe = d.msg.source() == msg::COMMAND_SAFE_NULL ||
                      d.msg.source() == msg::COMMAND_POSITION_HOLD;  // a safe state, by either kind
    if (last_safe.has_value() ? safe != *last_safe : safe) {
      const std::string seq = std::to_string(d.msg.stamp().seq());
      out.push_back({d.index, {d.msg.stamp().sample_time_s(), "valve",
                               safe ? "safe state entered (seq " + seq + ")"
                                    : "safe state left (seq " + seq + ")"}});
    }
    last_safe = safe;
  }
  for (const auto& d : recording.all<msg::ServiceState>()) {
    const msg::ServiceState& s = d.msg;
    std::string what = lifecycle_name(s.state());
    if (s.pid() != 0) what += " (pid " + std::to_string(s.pid()) + ")";
    if (s.detail().size() != 0) what += ": " + s.detail().to_string();
    out.push_back({d.index, {clock.at(d.index), s.service().to_string(), what}});
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Event> events;
  events.reserve(out.size());
  for (auto& e : out) events.push_back(std::move(e.second));
  return events;
}

void print_events(std::ostream& out, const Recording& recording, const std::vector<Event>& ev) {
  if (ev.empty()) {
    out << recording.path << ": no supervisor or service events";
    if (recording.info.source == kSourceSim) out << " (an ehs-sim run has no supervisor)";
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
