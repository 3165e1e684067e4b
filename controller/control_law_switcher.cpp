#include "controller/control_law_switcher.h"

#include "controller/control_law_factory.h"

namespace ehs::control {

ControlLawSwitcher::ControlLawSwitcher(const config::ControllerConfig& config,
                                       double sample_time_s, std::string_view initial) {
  for (std::string_view name : control_law_names()) {
    laws_.push_back(make_control_law(name, config, sample_time_s));
  }
  require_known_law(initial);
  active_ = find(initial);
}

ControlLaw* ControlLawSwitcher::find(std::string_view name) const {
  for (const auto& law : laws_) {
    if (law->name() == name) return law.get();
  }
  return nullptr;
}

void ControlLawSwitcher::switch_to(std::string_view law, const FilteredState& x,
                                   const ReferenceSample& ref, double u_applied_ma,
                                   bool keep_state) {
  require_known_law(law);
  ControlLaw* next = find(law);
  if (!keep_state) next->reset();
  next->take_over(x, ref, u_applied_ma);
  active_ = next;
}

void ControlLawSwitcher::reset() {
  for (auto& law : laws_) law->reset();
}

}  // namespace ehs::control
