#pragma once
// Holds one instance of every law and runs the active one (ros2_control style:
// all loaded, one active). A switch happens at a sample boundary and is
// bumpless: the incoming law takes over from the current measurement,
// reference and the last applied current (ControlLaw::take_over). A law that
// was active before keeps its internal state (e.g. NARC's estimates) unless
// the switch asks to restart it from nominal.

#include <memory>
#include <vector>

#include "controller/control_law.h"
#include "controller/control_law_factory.h"
#include "idl/ehs_config.pb.h"

namespace ehs::control {

class ControlLawSwitcher {
 public:
  // current_limit_ma: what every law saturates its output to
  // (config/current_limit.h law_current_limit_ma).
  ControlLawSwitcher(const config::ControllerConfig& config, double current_limit_ma,
                     double sample_time_s, LawId initial);

  ControlOutput update(const FilteredState& x, const ReferenceSample& ref, double dt_s) {
    return laws_[index(active_)]->update(x, ref, dt_s);
  }

  void switch_to(LawId law, const FilteredState& x, const ReferenceSample& ref,
                 double u_applied_ma, bool keep_state);

  LawId active() const { return active_; }
  void reset();
  // A new run of the plant (a restarted plant, from t = 0 again; issue 11,
  // finding 3): every law back to the state ehs-sim builds at t = 0. NARC's
  // estimates (theta-hat), its observer and disturbance estimate, PID's
  // integrator: all were adapted along the old run's trajectory and describe
  // its state, not the new run's, so the new run starts from nominal, as any
  // run does, and is the run ehs-sim computes. The active law stays (the
  // supervisor names it; a switch is the operator's).
  void start_run() { reset(); }

 private:
  static std::size_t index(LawId id) { return static_cast<std::size_t>(id); }
  std::vector<std::unique_ptr<ControlLaw>> laws_;  // in id order (control_laws())
  LawId active_;
};

}  // namespace ehs::control
