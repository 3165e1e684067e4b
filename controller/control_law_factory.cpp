#include "controller/control_law_factory.h"

#include <stdexcept>
#include <string>

#include "controller/adaptive_robust_controller.h"
#include "controller/pid_controller.h"

namespace ehs::control {

const std::vector<std::string_view>& control_law_names() {
  static const std::vector<std::string_view> names = {"pid", "drc", "narc"};
  return names;
}

std::unique_ptr<ControlLaw> make_control_law(std::string_view name,
                                             const config::ControllerConfig& config,
                                             double sample_time_s) {
  const double limit = config.current_limit_ma();
  if (name == "pid") return std::make_unique<PidController>(config.pid(), limit, sample_time_s);
  using Arc = AdaptiveRobustController;
  if (name == "drc") {
    return std::make_unique<Arc>(Arc::Variant::kDrc, config.drc(), config.nominal_model(), limit,
                                 sample_time_s);
  }
  if (name == "narc") {
    return std::make_unique<Arc>(Arc::Variant::kNarc, config.narc(), config.nominal_model(),
                                 limit, sample_time_s);
  }
  require_known_law(name);
  return nullptr;  // not reached: require_known_law threw
}

void require_known_law(std::string_view name) {
  for (auto n : control_law_names()) {
    if (n == name) return;
  }
  std::string known;
  for (auto n : control_law_names()) known += (known.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown control law '" + std::string(name) + "' (known: " + known +
                              ")");
}

}  // namespace ehs::control
