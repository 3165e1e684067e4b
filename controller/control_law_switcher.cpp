#include "controller/control_law_switcher.h"

namespace ehs::control {

ControlLawSwitcher::ControlLawSwitcher(const config::ControllerConfig& config,
                                       double current_limit_ma, double sample_time_s,
                                       LawId initial)
    : active_(initial) {
  for (const ControlLawEntry& e : control_laws()) {
    laws_.push_back(e.make(config, current_limit_ma, sample_time_s));
  }
}

void ControlLawSwitcher::switch_to(LawId law, const FilteredState& x, const ReferenceSample& ref,
                                   double u_applied_ma, bool keep_state) {
  ControlLaw& next = *laws_[index(law)];
  if (!keep_state) next.reset();
  next.take_over(x, ref, u_applied_ma);
  active_ = law;
}

void ControlLawSwitcher::reset() {
  for (auto& law : laws_) law->reset();
}

}  // namespace ehs::control
