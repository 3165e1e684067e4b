#include "sim/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "config/current_limit.h"
#include "controller/control_law_factory.h"
#include "controller/control_law_switcher.h"
#include "controller/law_schedule.h"
#include "controller/reference_generator.h"
#include "controller/sensor_filter.h"
#include "plant_sim/hydraulic_plant.h"
#include "plant_sim/sensor_model.h"
#include "supervisor/supervisor.h"

namespace ehs::sim {

RunResult run_closed_loop(const config::Scenario& scenario, std::string_view law_name,
                          const RunOptions& options) {
  const double dt = scenario.sample_time_s();
  const auto steps = static_cast<std::uint64_t>(std::llround(scenario.duration_s() / dt));
  const double limit = config::hard_current_limit_ma(scenario);

  plant::HydraulicPlant plant(scenario.plant(), scenario.load());
  plant::SensorModel sensors(scenario.sensor());
  control::SensorFilter filter(scenario.filter(), dt);
  control::ReferenceGenerator reference(scenario.reference());
  control::ControlLawSwitcher law(scenario.controller(), config::law_current_limit_ma(scenario), dt,
                                  control::parse_law(law_name));
  supervisor::Supervisor guard(scenario.supervisor(), limit);
  guard.force_running(std::string(law_name));
  supervisor::SupervisorInput guard_in;
  run::TrackingMetricsAccumulator metrics(reference.fundamental_hz(), options.settle_time_s, limit);

  const std::vector<control::ScheduledSwitch> switches = control::law_schedule(scenario);
  std::size_t next_switch = 0;
  double u_previous = 0.0;

  LoopSample s;
  for (std::uint64_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    s.k = k;
    s.t = t;
    s.truth = plant.state();
    s.sensor = sensors.sample(s.truth, t, k);
    s.filtered = filter.filter(s.sensor);
    s.reference = reference.at(t);
    // A scheduled switch goes through the supervisor as an operator's `switch`
    // would, in the step of the same sample (the rig's RigSupervisor does the same).
    guard_in.command.reset();
    if (next_switch < switches.size() && switches[next_switch].k == k) {
      const control::ScheduledSwitch& sw = switches[next_switch++];
      law.switch_to(sw.law, s.filtered, s.reference, u_previous, sw.keep_estimates);
      guard_in.command = supervisor::ModeCommand{0, supervisor::CommandKind::kSwitchLaw,
                                                 std::string(control::law_name(sw.law)), {},
                                                 /*scheduled=*/true};
    }
    s.control = law.update(s.filtered, s.reference, dt);
    guard_in.t = t;
    guard_in.measurement = s.sensor;
    guard_in.request = supervisor::ValveRequest{s.control.u_ma, k, t};
    // (A refusal, outside RUNNING, leaves the supervisor's law as it was; its
    // output does not depend on the law, so the trace is the rig's either way.)
    s.u_applied_ma = guard.step(guard_in).u_ma;
    metrics.add(t, s.reference.xd, s.truth.x1, s.u_applied_ma);
    if (options.on_sample) {
      s.load_force_n = plant.load_force_n();
      s.true_xb3 = plant.true_xb3();
      options.on_sample(s);
    }
    plant.step(s.u_applied_ma, dt);
    u_previous = s.u_applied_ma;
  }

  RunResult r;
  r.scenario = scenario.name();
  r.law = std::string(law_name);
  r.metrics = metrics.result();
  r.active_law = guard.state().active_law;
  return r;
}

}  // namespace ehs::sim
