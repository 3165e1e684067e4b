#pragma once
// Holds one instance of every law and runs the active one (ros2_control style:
// all loaded, one active). A switch happens at a sample boundary and is
// bumpless: the incoming law takes over from the current measurement,
// reference and the last applied current (ControlLaw::take_over). A law that
// was active before keeps its internal state (e.g. NARC's estimates) unless
// the switch asks to restart it from nominal.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "controller/control_law.h"
#include "idl/ehs_config.pb.h"

namespace ehs::control {

class ControlLawSwitcher {
 public:
  // Throws std::invalid_argument if `initial` is not a known law.
  ControlLawSwitcher(const config::ControllerConfig& config, double sample_time_s,
                     std::string_view initial);

  ControlOutput update(const FilteredState& x, const ReferenceSample& ref, double dt_s) {
    return active_->update(x, ref, dt_s);
  }

  // Throws std::invalid_argument naming an unknown law (the active law is unchanged).
  void switch_to(std::string_view law, const FilteredState& x, const ReferenceSample& ref,
                 double u_applied_ma, bool keep_state);

  std::string_view active() const { return active_->name(); }
  void reset();

 private:
  std::vector<std::unique_ptr<ControlLaw>> laws_;
  ControlLaw* active_ = nullptr;
  ControlLaw* find(std::string_view name) const;
};

}  // namespace ehs::control
