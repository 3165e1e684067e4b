#include "controller/control_law_factory.h"

#include <stdexcept>

#include "controller/adaptive_robust_controller.h"
#include "controller/pid_controller.h"

namespace ehs::control {
namespace {

using Arc = AdaptiveRobustController;

std::unique_ptr<ControlLaw> make_pid(const config::ControllerConfig& c, double limit, double t) {
  return std::make_unique<PidController>(c.pid(), limit, t);
}
std::unique_ptr<ControlLaw> make_drc(const config::ControllerConfig& c, double limit, double t) {
  return std::make_unique<Arc>(Arc::Variant::kDrc, c.drc(), c.nominal_model(), limit, t);
}
std::unique_ptr<ControlLaw> make_narc(const config::ControllerConfig& c, double limit, double t) {
  return std::make_unique<Arc>(Arc::Variant::kNarc, c.narc(), c.nominal_model(), limit, t);
}
const config::RobustGains* drc_gains(const config::ControllerConfig& c) { return &c.drc(); }
const config::RobustGains* narc_gains(const config::ControllerConfig& c) { return &c.narc(); }

}  // namespace

const std::vector<ControlLawEntry>& control_laws() {
  static const std::vector<ControlLawEntry> laws = {
      {LawId::kPid, "pid", make_pid, nullptr},
      {LawId::kDrc, "drc", make_drc, drc_gains},
      {LawId::kNarc, "narc", make_narc, narc_gains},
  };
  return laws;
}

const ControlLawEntry* find_law(std::string_view name) {
  for (const ControlLawEntry& e : control_laws()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

const ControlLawEntry* find_law_id(std::uint32_t id) {
  for (const ControlLawEntry& e : control_laws()) {
    if (static_cast<std::uint32_t>(e.id) == id) return &e;
  }
  return nullptr;
}

const ControlLawEntry& law_entry(LawId id) {
  const ControlLawEntry* e = find_law_id(static_cast<std::uint32_t>(id));
  if (e == nullptr) throw std::logic_error("control law id without a row in control_laws()");
  return *e;
}

std::string known_law_names() {
  std::string known;
  for (const ControlLawEntry& e : control_laws()) {
    known += (known.empty() ? "" : ", ") + std::string(e.name);
  }
  return known;
}

std::vector<std::string> control_law_names() {
  std::vector<std::string> names;
  for (const ControlLawEntry& e : control_laws()) names.emplace_back(e.name);
  return names;
}

LawId parse_law(std::string_view name) {
  if (const ControlLawEntry* e = find_law(name)) return e->id;
  throw std::invalid_argument("unknown control law '" + std::string(name) +
                              "' (known: " + known_law_names() + ")");
}

std::unique_ptr<ControlLaw> make_control_law(LawId id, const config::ControllerConfig& config,
                                             double current_limit_ma, double sample_time_s) {
  return law_entry(id).make(config, current_limit_ma, sample_time_s);
}

}  // namespace ehs::control
