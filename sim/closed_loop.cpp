#include "sim/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "controller/control_law_factory.h"
#include "controller/control_law_switcher.h"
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
  const double limit = scenario.controller().current_limit_ma();

  plant::HydraulicPlant plant(scenario.plant(), scenario.load());
  plant::SensorModel sensors(scenario.sensor());
  control::SensorFilter filter(scenario.filter(), dt);
  control::ReferenceGenerator reference(scenario.reference());
  control::ControlLawSwitcher law(scenario.controller(), dt, control::parse_law(law_name));
  supervisor::Supervisor guard(scenario.supervisor(), limit);
  guard.force_running(std::string(law_name));
  supervisor::SupervisorInput guard_in;
  run::TrackingMetricsAccumulator metrics(reference.fundamental_hz(), options.settle_time_s, limit);

  // Scheduled switches, as sample indices (a switch acts at a sample boundary).
  struct Switch {
    std::uint64_t k;
    control::LawId law;
    bool keep_estimates;
  };
  std::vector<Switch> switches;
  for (const auto& sw : scenario.law_switch()) {
    switches.push_back({static_cast<std::uint64_t>(std::llround(sw.time_s() / dt)),
                        control::parse_law(sw.law()), sw.keep_estimates()});
  }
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
    while (next_switch < switches.size() && switches[next_switch].k <= k) {
      const Switch& sw = switches[next_switch++];
      law.switch_to(sw.law, s.filtered, s.reference, u_previous, sw.keep_estimates);
    }
    s.control = law.update(s.filtered, s.reference, dt);
    guard_in.t = t;
    guard_in.measurement = s.sensor;
    guard_in.request = supervisor::ValveRequest{s.control.u_ma, k, t};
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
  return r;
}

}  // namespace ehs::sim
