#include "services/app/rig_config.h"

#include <arpa/inet.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>

#include "config/config_loader.h"
#include "idl/ehs_options.pb.h"
#include "services/app/cpu_affinity.h"

namespace ehs::services {
namespace {

namespace pb = google::protobuf;

std::string fmt(double v) { return config::config_value_text(v); }

// Where a field path was written, from a second parse that records locations
// (config::load_file has already accepted the text, so this parse succeeds).
class Locations {
 public:
  explicit Locations(const std::string& path) {
    std::ifstream in(path);
    if (!in) return;
    std::ostringstream ss;
    ss << in.rdbuf();
    pb::TextFormat::Parser parser;
    parser.WriteLocationsTo(&tree_);
    ok_ = parser.ParseFromString(ss.str(), &parsed_);
  }

  // Line (1-based) of `field` inside the sub-message reached by `path`, or 0.
  int line(std::initializer_list<const char*> path, const char* field) const {
    if (!ok_) return 0;
    const pb::Message* msg = &parsed_;
    const pb::TextFormat::ParseInfoTree* tree = &tree_;
    for (const char* step : path) {
      const pb::FieldDescriptor* f = msg->GetDescriptor()->FindFieldByName(step);
      if (f == nullptr || tree == nullptr) return 0;
      tree = tree->GetTreeForNested(f, -1);
      msg = &msg->GetReflection()->GetMessage(*msg, f);
    }
    if (tree == nullptr) return 0;
    const pb::FieldDescriptor* f = msg->GetDescriptor()->FindFieldByName(field);
    if (f == nullptr) return 0;
    const auto loc = tree->GetLocation(f, -1);
    return loc.line >= 0 ? loc.line + 1 : 0;
  }

  // Line of `field` inside element `index` of the top-level repeated message
  // field `repeated`, or 0; a missing field gives the element's own line.
  int line_in_element(const char* repeated, int index, const char* field) const {
    if (!ok_) return 0;
    const pb::FieldDescriptor* r = parsed_.GetDescriptor()->FindFieldByName(repeated);
    if (r == nullptr || index >= parsed_.GetReflection()->FieldSize(parsed_, r)) return 0;
    const pb::TextFormat::ParseInfoTree* tree = tree_.GetTreeForNested(r, index);
    const pb::FieldDescriptor* f = r->message_type()->FindFieldByName(field);
    if (tree != nullptr && f != nullptr) {
      const auto loc = tree->GetLocation(f, f->is_repeated() ? 0 : -1);
      if (loc.line >= 0) return loc.line + 1;
    }
    const auto own = tree_.GetLocation(r, index);
    return own.line >= 0 ? own.line + 1 : 0;
  }

 private:
  config::RigConfig parsed_;
  pb::TextFormat::ParseInfoTree tree_;
  bool ok_ = false;
};

struct Checker {
  const std::string& origin;
  const Locations* where;  // may be null (no file)

  int line(std::initializer_list<const char*> path, const char* field) const {
    return where ? where->line(path, field) : 0;
  }
  int affinity_line(int index, const char* field) const {
    return where ? where->line_in_element("cpu_affinity", index, field) : 0;
  }

  void cpu_affinity(const config::RigConfig& rig) const {
    for (int i = 0; i < rig.cpu_affinity_size(); ++i) {
      const config::CpuAffinity& a = rig.cpu_affinity(i);
      const std::string at = "cpu_affinity[" + std::to_string(i) + "]";
      if (!is_pinnable_service(a.service())) {
        throw config::ConfigError(origin, affinity_line(i, "service"), at + ".service",
                                  "value \"" + a.service() + "\" is not a service of the rig (" +
                                      pinnable_services_text() + ")");
      }
      if (a.cpus_size() == 0) {
        throw config::ConfigError(origin, affinity_line(i, "cpus"), at + ".cpus",
                                  a.service() + " names no CPU");
      }
      for (const std::uint32_t cpu : a.cpus()) {
        if (cpu >= kMaxCpu) {
          throw config::ConfigError(origin, affinity_line(i, "cpus"), at + ".cpus",
                                    "CPU " + std::to_string(cpu) + " is above the highest CPU number " +
                                        std::to_string(kMaxCpu - 1));
        }
      }
      for (int j = 0; j < i; ++j) {
        if (rig.cpu_affinity(j).service() == a.service()) {
          throw config::ConfigError(origin, affinity_line(i, "service"), at + ".service",
                                    a.service() + " is already pinned by cpu_affinity[" +
                                        std::to_string(j) + "]");
        }
      }
    }
  }

  void cross_fields(const config::RigConfig& rig) const {
    const config::RigTiming& t = rig.timing();
    if (t.too_late_threshold_s() < t.late_threshold_s()) {
      throw config::ConfigError(origin, line({"timing"}, "too_late_threshold_s"),
                                "timing.too_late_threshold_s",
                                "value " + fmt(t.too_late_threshold_s()) +
                                    " must not be below late_threshold_s = " +
                                    fmt(t.late_threshold_s()));
    }
    // An announcement period at or above its lease would let a live writer or
    // participant be taken for dead.
    auto announce_below = [&](const char* announcement, double a, const char* lease, double l) {
      if (a < l) return;
      throw config::ConfigError(origin, line({"timing"}, announcement),
                                std::string("timing.") + announcement,
                                "value " + fmt(a) + " must be below " + lease + " = " + fmt(l));
    };
    announce_below("liveliness_announcement_s", t.liveliness_announcement_s(),
                   "liveliness_lease_s", t.liveliness_lease_s());
    announce_below("participant_announcement_s", t.participant_announcement_s(),
                   "participant_lease_s", t.participant_lease_s());
    announce_below("participant_announcement_s", t.participant_announcement_s(),
                   "ehsctl_participant_lease_s", t.ehsctl_participant_lease_s());
    if (rig.discovery().mode() == config::RigDiscovery::SERVER) {
      in_addr parsed{};
      if (inet_pton(AF_INET, rig.discovery().server_address().c_str(), &parsed) != 1) {
        throw config::ConfigError(origin, line({"discovery"}, "server_address"),
                                  "discovery.server_address",
                                  "value \"" + rig.discovery().server_address() +
                                      "\" is not an IPv4 address (dotted quad)");
      }
    }
    if (rig.qos_profile_file().empty()) {
      throw config::ConfigError(origin, line({}, "qos_profile_file"), "qos_profile_file",
                                "must name the Fast DDS XML profile file");
    }
  }
};

}  // namespace

std::int64_t to_ns(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1e9)); }

std::string seconds_text(double seconds) { return fmt(seconds) + " s"; }

config::RigConfig load_rig_config(const std::string& path) {
  const std::string resolved = config::resolve_config_path(path);
  config::RigConfig rig;
  config::load_file(resolved, &rig);
  const Locations where(resolved);
  Checker c{resolved, &where};
  c.cross_fields(rig);
  c.cpu_affinity(rig);
  return rig;
}

void validate_rig_config(const config::RigConfig& rig, const std::string& origin) {
  config::validate(rig, origin);
  Checker c{origin, nullptr};
  c.cross_fields(rig);
  c.cpu_affinity(rig);
}

void check_rig_against_scenario(const config::RigConfig& rig, const config::Scenario& scenario,
                                const std::string& origin) {
  const double period = scenario.sample_time_s();
  const config::RigTiming& t = rig.timing();
  if (t.watchdog_period_s() < period) {
    throw config::ConfigError(origin, 0, "timing.watchdog_period_s",
                              "value " + fmt(t.watchdog_period_s()) +
                                  " is shorter than the scenario's sample time " + fmt(period) +
                                  " s: every sample would be a miss");
  }
  if (t.deadline_s() < period) {
    throw config::ConfigError(origin, 0, "timing.deadline_s",
                              "value " + fmt(t.deadline_s()) +
                                  " is shorter than the scenario's sample time " + fmt(period) +
                                  " s: every sample would miss its deadline");
  }
}

}  // namespace ehs::services
