#include "dashboard_cli/dashboard_view.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "controller/control_law_factory.h"
#include "controller/model_coefficients.h"
#include "supervisor/mode.h"
#include "services/topics/command_source.h"

namespace ehs::dashboard {
namespace {

constexpr const char* kClear = "\x1b[H\x1b[2J";
constexpr const char* kBold = "\x1b[1m";
constexpr const char* kRed = "\x1b[1;31m";
constexpr const char* kGreen = "\x1b[1;32m";
constexpr const char* kYellow = "\x1b[1;33m";
constexpr const char* kReset = "\x1b[0m";
// Sparkline levels, lowest first (plain ASCII, any terminal shows them).
constexpr const char* kLevels = "_.-~=+*#";
constexpr int kLevelCount = 8;
constexpr double kMmPerM = 1e3;
constexpr double kMpaPerPa = 1e-6;

// Formats are literals at every call; the warning cannot see through the helper.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
#pragma GCC diagnostic pop

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  return fmt("%.9g", v);
}

std::string u64(unsigned long long v) { return std::to_string(v); }

const char* mode_colour(msg::SupervisorMode m) {
  switch (m) {
    case msg::MODE_RUNNING: return kGreen;
    case msg::MODE_FAULT:
    case msg::MODE_ESTOP: return kRed;
    default: return kYellow;
  }
}

std::string lines_of_history(const std::string& h, const std::string& indent) {
  std::string out;
  std::istringstream in(h);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) out += indent + line + "\n";
  }
  return out;
}

std::string history_json(const std::string& h) {
  std::string out = "[";
  std::istringstream in(h);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    out += (first ? "" : ",") + json_string(line);
    first = false;
  }
  return out + "]";
}

std::string stats_json(const msg::TimingStats& s) {
  return "{\"service\":" + json_string(s.service().to_string()) + ",\"topic\":" + json_string(s.topic().to_string()) +
         ",\"received\":" + u64(s.received()) + ",\"on_time\":" + u64(s.on_time()) +
         ",\"late\":" + u64(s.late()) + ",\"too_late\":" + u64(s.too_late()) +
         ",\"lost\":" + u64(s.lost()) + ",\"duplicate\":" + u64(s.duplicate()) +
         ",\"rejected\":" + u64(s.rejected()) + ",\"watchdog_misses\":" + u64(s.watchdog_misses()) +
         ",\"deadline_misses\":" + u64(s.deadline_misses()) +
         ",\"offered_deadline_misses\":" + u64(s.offered_deadline_misses()) +
         ",\"liveliness_lost\":" + u64(s.liveliness_lost()) + ",\"overruns\":" + u64(s.overruns()) +
         ",\"foreign\":" + u64(s.foreign()) +
         ",\"foreign_writer\":" + json_string(s.foreign_writer().to_string()) +
         ",\"out_of_sequence\":" + u64(s.out_of_sequence()) +
         ",\"latency_p50_us\":" + num(s.latency_p50_us()) +
         ",\"latency_p99_us\":" + num(s.latency_p99_us()) +
         ",\"latency_p999_us\":" + num(s.latency_p999_us()) +
         ",\"latency_max_us\":" + num(s.latency_max_us()) + "}";
}

// The tracking of one sample, all from its valve request.
struct Tracking {
  double xd_m;
  double x1_m;     // the position the controller answered
  double error_m;  // xd - x1
};

Tracking tracking(const msg::ValveRequest& r) {
  const double x1 = r.xd() + r.z1();  // z1 = x1 - xd
  return {r.xd(), x1, r.xd() - x1};
}

constexpr const char* kThetaNames[9] = {"a1", "a2", "a_g3", "a3", "a4", "a5", "a6", "a7", "a8"};

// The nominal theta of the controller's model and the law's projection box.
struct EstimateScale {
  std::array<double, 9> nominal{};
  double bound_fraction = 0.0;
  bool adapts = false;  // the law has parameter estimates at all
};

EstimateScale estimate_scale(const msg::ValveRequest& r, const config::ControllerConfig& c) {
  EstimateScale s;
  const auto coefficients = control::ModelCoefficients::from(c.nominal_model());
  std::size_t i = 0;
  for (const auto* v : {&coefficients.ag, &coefficients.ah1, &coefficients.ah2}) {
    for (const double a : *v) s.nominal[i++] = a;
  }
  if (const control::ControlLawEntry* law = control::find_law_id(r.law())) {
    if (law->robust_gains != nullptr) {
      s.adapts = true;
      s.bound_fraction = law->robust_gains(c)->parameter_bound_fraction();
    }
  }
  return s;
}

std::string estimates_text(const msg::ValveRequest& r, const config::ControllerConfig& c) {
  const EstimateScale scale = estimate_scale(r, c);
  if (!scale.adapts) return "estimates: none (" + law_text(static_cast<msg::ControlLawId>(r.law())) + ")\n";
  std::string out = "estimates / nominal, bounds " + fmt("%.2f", 1.0 - scale.bound_fraction) +
                    " .. " + fmt("%.2f", 1.0 + scale.bound_fraction) + ":";
  for (std::size_t i = 0; i < 9; ++i) {
    const double theta = r.theta()[i];
    out += std::string(i % 3 == 0 ? "\n  " : "  ") + kThetaNames[i] + " ";
    out += scale.nominal[i] != 0.0 ? fmt("%.4f", theta / scale.nominal[i])
                                   : fmt("%.4g", theta) + " (nominal 0)";
  }
  return out + "\n  dhat " + fmt("%+.4g", r.dhat()) + " m/s^2\n";
}

// One line per input topic that heard a writer other than its paired one,
// and one per topic whose paired writer sent samples out of sequence.
std::string foreign_lines(const Snapshot& snap) {
  std::string out;
  for (const auto& [key, s] : snap.stats) {
    if (s.foreign() > 0) {
      out += "  " + s.foreign_writer().to_string() + ": " + u64(s.foreign()) +
             " samples ignored by " + s.service().to_string() + "\n";
    }
    if (s.out_of_sequence() > 0) {
      out += "  out of sequence on " + s.topic().to_string() + ": " + u64(s.out_of_sequence()) +
             " samples rejected by " + s.service().to_string() +
             " (a jump beyond the window or a stamp far from the plant time)\n";
    }
  }
  return out;
}

std::string stats_table(const Snapshot& snap) {
  std::string out = "  service         topic                   on-time     late too-late     lost"
                    "   p50 us   p99 us  p99.9 us   max us\n";
  for (const auto& [key, s] : snap.stats) {
    char b[256];
    std::snprintf(b, sizeof b, "  %-15s %-20s %10llu %8llu %8llu %8llu %8.0f %8.0f %9.0f %8.0f\n",
                  s.service().c_str(), s.topic().c_str(),
                  static_cast<unsigned long long>(s.on_time()),
                  static_cast<unsigned long long>(s.late()),
                  static_cast<unsigned long long>(s.too_late()),
                  static_cast<unsigned long long>(s.lost()), s.latency_p50_us(),
                  s.latency_p99_us(), s.latency_p999_us(), s.latency_max_us());
    out += b;
  }
  if (snap.stats.empty()) out += "  (no timing statistics yet)\n";
  return out + foreign_lines(snap);
}

}  // namespace

void ErrorTrend::add(double error_m) {
  values_.push_back(error_m);
  while (values_.size() > length_) values_.pop_front();
}

double ErrorTrend::max_abs() const {
  double m = 0.0;
  for (double v : values_) m = std::max(m, std::fabs(v));
  return m;
}

std::string ErrorTrend::sparkline() const {
  const double m = max_abs();
  std::string out;
  for (double v : values_) {
    int level = 0;
    if (m > 0.0) {
      level = static_cast<int>(std::fabs(v) / m * (kLevelCount - 1) + 0.5);
      level = std::clamp(level, 0, kLevelCount - 1);
    }
    out += kLevels[level];
  }
  return out;
}

// The names come from the registries (supervisor/mode.h, controller/control_law_factory.h),
// whose values are those of the wire enums.
std::string mode_name(msg::SupervisorMode m) {
  const auto v = static_cast<int>(m);
  if (v < 0 || v >= supervisor::kModeCount) return "UNKNOWN";
  return std::string(supervisor::to_string(static_cast<supervisor::Mode>(v)));
}

std::string law_text(msg::ControlLawId id) {
  const control::ControlLawEntry* e = control::find_law_id(static_cast<std::uint32_t>(id));
  return e != nullptr ? std::string(e->name) : "unknown";
}

std::string command_name(msg::ModeCommandKind k) {
  const auto v = static_cast<int>(k);
  if (v < 0 || v >= supervisor::kCommandKindCount) return "unknown";
  return std::string(supervisor::to_string(static_cast<supervisor::CommandKind>(v)));
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(c));
          out += b;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string status_text(const msg::SupervisorStatus& s) {
  std::string out;
  out += "mode:        " + mode_name(s.mode()) + (s.safe_state() ? " (valve safe)" : "") + "\n";
  out += "active law:  " + law_text(s.active_law()) + "\n";
  out += "since:       " + s.mode_reason().to_string() + "\n";
  if (!s.fault_reason().size() == 0) out += "fault:       " + s.fault_reason().to_string() + "\n";
  out += "last sample: " + u64(s.last_sample_seq()) + " at t=" + fmt("%.3f", s.last_sample_time_s()) +
         " s\n";
  out += "commands:    " + u64(s.commands_forwarded()) + " forwarded, " + u64(s.commands_limited()) +
         " limited, " + u64(s.safe_commands()) + " safe\n";
  out += "requests:    " + u64(s.missed_requests()) + " missed, " + u64(s.held_commands()) +
         " held, rejected " + u64(s.rejected_non_finite()) + " non-finite / " +
         u64(s.rejected_out_of_range()) + " out of range / " + u64(s.rejected_other()) + " other\n";
  out += "limits:      stroke " + u64(s.stroke_limited()) + ", pressure " + u64(s.pressure_limited()) +
         " samples\n";
  out += "operator:    " + u64(s.commands_accepted()) + " accepted, " + u64(s.commands_rejected()) +
         " rejected; law switches " + std::to_string(s.law_switches()) + "\n";
  if (s.foreign_samples() > 0) {
    out += "foreign:     " + u64(s.foreign_samples()) + " samples ignored, " +
           s.foreign_writer().to_string() + "\n";
  }
  if (s.out_of_sequence() > 0) {
    out += "sequence:    " + u64(s.out_of_sequence()) +
           " samples out of sequence rejected (a jump beyond the window or a stamp far from the "
           "plant time)\n";
  }
  return out;
}

std::string status_json(const msg::SupervisorStatus& s) {
  return "{\"mode\":" + json_string(mode_name(s.mode())) +
         ",\"active_law\":" + json_string(law_text(s.active_law())) +
         ",\"safe_state\":" + (s.safe_state() ? "true" : "false") +
         ",\"mode_reason\":" + json_string(s.mode_reason().to_string()) +
         ",\"fault_reason\":" + json_string(s.fault_reason().to_string()) +
         ",\"last_sample_seq\":" + u64(s.last_sample_seq()) +
         ",\"last_sample_time_s\":" + num(s.last_sample_time_s()) +
         ",\"commands_forwarded\":" + u64(s.commands_forwarded()) +
         ",\"commands_limited\":" + u64(s.commands_limited()) +
         ",\"safe_commands\":" + u64(s.safe_commands()) +
         ",\"law_switches\":" + std::to_string(s.law_switches()) +
         ",\"consecutive_misses\":" + std::to_string(s.consecutive_misses()) +
         ",\"missed_requests\":" + u64(s.missed_requests()) +
         ",\"held_commands\":" + u64(s.held_commands()) +
         ",\"rejected_non_finite\":" + u64(s.rejected_non_finite()) +
         ",\"rejected_out_of_range\":" + u64(s.rejected_out_of_range()) +
         ",\"rejected_other\":" + u64(s.rejected_other()) +
         ",\"stroke_limited\":" + u64(s.stroke_limited()) +
         ",\"pressure_limited\":" + u64(s.pressure_limited()) +
         ",\"commands_accepted\":" + u64(s.commands_accepted()) +
         ",\"commands_rejected\":" + u64(s.commands_rejected()) +
         ",\"faults_latched\":" + u64(s.faults_latched()) +
         ",\"foreign_samples\":" + u64(s.foreign_samples()) +
         ",\"foreign_writer\":" + json_string(s.foreign_writer().to_string()) +
         ",\"out_of_sequence\":" + u64(s.out_of_sequence()) + "}";
}

std::string watch_text(const Snapshot& snap, const ErrorTrend& trend, bool ansi,
                       const config::ControllerConfig& controller) {
  std::string out = ansi ? kClear : "----\n";
  const auto b = [&](const std::string& s) { return ansi ? kBold + s + kReset : s; };
  if (snap.status) {
    const msg::SupervisorStatus& s = *snap.status;
    const std::string mode = mode_name(s.mode());
    out += "EHS rig   mode " + (ansi ? mode_colour(s.mode()) + mode + kReset : mode) +
           (s.safe_state() ? "  (valve safe)" : "") + "   law " + b(law_text(s.active_law())) +
           "   sample " + u64(s.last_sample_seq()) + "  t=" + fmt("%.3f", s.last_sample_time_s()) +
           " s\n";
    out += "  " + s.mode_reason().to_string() + "\n";
    out += "fault:    " + (s.fault_reason().size() == 0 ? std::string("none") : s.fault_reason().to_string()) + "\n";
  } else {
    out += "EHS rig   no supervisor status yet\n";
  }
  if (snap.request) {
    const msg::ValveRequest& r = *snap.request;
    const Tracking k = tracking(r);
    out += "sample " + u64(r.stamp().seq()) + " (controller): xd " +
           fmt("%+9.4f", k.xd_m * kMmPerM) + " mm   x1 " + fmt("%+9.4f", k.x1_m * kMmPerM) +
           " mm   error xd-x1 " + fmt("%+8.4f", k.error_m * kMmPerM) + " mm   u_req " +
           fmt("%+7.3f", r.u_ma()) + " mA\n";
    out += estimates_text(r, controller);
  }
  if (snap.sensor) {
    out += "sample " + u64(snap.sensor->stamp().seq()) + " (plant):      x1 " +
           fmt("%+9.4f", snap.sensor->x1() * kMmPerM) + " mm   p1 " +
           fmt("%.3f", snap.sensor->p1() * kMpaPerPa) + " MPa   p2 " +
           fmt("%.3f", snap.sensor->p2() * kMpaPerPa) + " MPa" +
           (snap.request ? "" : "   (no valve requests)") + "\n";
  }
  if (snap.command) {
    out += "sample " + u64(snap.command->stamp().seq()) + " (valve):      u " +
           fmt("%+7.3f", snap.command->u_ma()) + " mA" +
           (snap.command->limited() ? " (limited)" : "") + "  [" +
           services::command_source_name(snap.command->source()) + "]\n";
  }
  out += "error trend (max |e| " + fmt("%.4f", trend.max_abs() * kMmPerM) + " mm): " +
         trend.sparkline() + "\n";
  out += stats_table(snap);
  return out;
}

std::string watch_json(const Snapshot& snap, const config::ControllerConfig& controller) {
  std::string out = "{\"status\":" + (snap.status ? status_json(*snap.status) : "null");
  if (snap.request) {
    const msg::ValveRequest& r = *snap.request;
    const Tracking k = tracking(r);
    const EstimateScale scale = estimate_scale(r, controller);
    out += ",\"request_seq\":" + u64(r.stamp().seq()) + ",\"xd\":" + num(k.xd_m) +
           ",\"x1\":" + num(k.x1_m) + ",\"error\":" + num(k.error_m) +
           ",\"u_request_ma\":" + num(r.u_ma()) + ",\"dhat\":" + num(r.dhat()) + ",\"theta\":[";
    for (int i = 0; i < 9; ++i) out += (i ? "," : "") + num(r.theta()[static_cast<std::size_t>(i)]);
    out += "],\"theta_nominal\":[";
    for (std::size_t i = 0; i < 9; ++i) out += (i ? "," : "") + num(scale.nominal[i]);
    out += "],\"theta_bound_fraction\":" + num(scale.bound_fraction);
  }
  if (snap.sensor) {
    out += ",\"sensor_seq\":" + u64(snap.sensor->stamp().seq()) + ",\"sensor_x1\":" +
           num(snap.sensor->x1()) + ",\"p1\":" + num(snap.sensor->p1()) +
           ",\"p2\":" + num(snap.sensor->p2());
  }
  if (snap.command) {
    out += ",\"u_ma\":" + num(snap.command->u_ma()) + ",\"source\":" +
           json_string(services::command_source_name(snap.command->source()));
  }
  out += ",\"timing\":[";
  bool first = true;
  for (const auto& [key, s] : snap.stats) {
    out += (first ? "" : ",") + stats_json(s);
    first = false;
  }
  return out + "]}";
}

std::string faults_text(const msg::SupervisorStatus& s) {
  std::string out = "faults latched since start: " + u64(s.faults_latched()) + "\n";
  const std::string h = lines_of_history(s.fault_history().to_string(), "  ");
  out += h.empty() ? "  (none)\n" : h;
  out += "current: " + (s.fault_reason().size() == 0 ? std::string("none") : s.fault_reason().to_string()) + " [" +
         mode_name(s.mode()) + "]\n";
  return out;
}

std::string faults_json(const msg::SupervisorStatus& s) {
  return "{\"faults_latched\":" + u64(s.faults_latched()) +
         ",\"history\":" + history_json(s.fault_history().to_string()) +
         ",\"current\":" + json_string(s.fault_reason().to_string()) +
         ",\"mode\":" + json_string(mode_name(s.mode())) + "}";
}

std::string misses_text(const Snapshot& snap) {
  std::string out;
  if (snap.status) {
    const msg::SupervisorStatus& s = *snap.status;
    out += "supervisor: " + u64(s.missed_requests()) + " missed valve requests (" +
           std::to_string(s.consecutive_misses()) + " in a row now), " + u64(s.held_commands()) +
           " held, " + u64(s.safe_commands()) + " safe commands\n";
  }
  // deadline: requested by this input's reader; offered: by the service's loop output.
  out += "  service         topic                  watchdog deadline  offered liveliness     lost overruns\n";
  for (const auto& [key, s] : snap.stats) {
    char b[256];
    std::snprintf(b, sizeof b, "  %-15s %-20s %9llu %8llu %8llu %10llu %8llu %8llu\n",
                  s.service().c_str(), s.topic().c_str(),
                  static_cast<unsigned long long>(s.watchdog_misses()),
                  static_cast<unsigned long long>(s.deadline_misses()),
                  static_cast<unsigned long long>(s.offered_deadline_misses()),
                  static_cast<unsigned long long>(s.liveliness_lost()),
                  static_cast<unsigned long long>(s.lost()),
                  static_cast<unsigned long long>(s.overruns()));
    out += b;
  }
  if (snap.stats.empty()) out += "  (no timing statistics yet)\n";
  return out + foreign_lines(snap);
}

std::string misses_json(const Snapshot& snap) {
  std::string out = "{";
  if (snap.status) {
    const msg::SupervisorStatus& s = *snap.status;
    out += "\"missed_requests\":" + u64(s.missed_requests()) +
           ",\"consecutive_misses\":" + std::to_string(s.consecutive_misses()) +
           ",\"held_commands\":" + u64(s.held_commands()) +
           ",\"safe_commands\":" + u64(s.safe_commands()) + ",";
  }
  out += "\"timing\":[";
  bool first = true;
  for (const auto& [key, s] : snap.stats) {
    out += (first ? "" : ",") + stats_json(s);
    first = false;
  }
  return out + "]}";
}

std::string ack_text(const std::string& command, const msg::ModeAck& a) {
  return std::string(a.accepted() ? "accepted" : "rejected") + ": " + command + ": " +
         a.reason().to_string() + " (mode now " + mode_name(a.mode_after()) + ")\n";
}

std::string ack_json(const std::string& command, const msg::ModeAck& a) {
  return "{\"command\":" + json_string(command) + ",\"request_id\":" + u64(a.request_id()) +
         ",\"accepted\":" + (a.accepted() ? "true" : "false") +
         ",\"reason\":" + json_string(a.reason().to_string()) +
         ",\"mode_after\":" + json_string(mode_name(a.mode_after())) + "}";
}

}  // namespace ehs::dashboard
