#pragma once
// A 1 kHz script for the Supervisor facade with injected time: sample k has
// t = k*T, the measurement taken from `plant`, and optionally the request
// answering it and a mode command.

#include <cstdint>
#include <optional>
#include <string>

#include "supervisor/supervisor.h"

namespace ehs::supervisor::test {

inline constexpr double kSampleTime = 0.001;
inline constexpr double kNominalP1 = 2.42e6;  // model doc section 1, at rest
inline constexpr double kNominalP2 = 3.54e6;

class SupervisorScript {
 public:
  explicit SupervisorScript(const config::SupervisorConfig& config = config::SupervisorConfig(),
                            double current_limit_ma = 10.0)
      : sup(config, current_limit_ma) {
    plant.p1 = kNominalP1;
    plant.p2 = kNominalP2;
  }

  double t() const { return static_cast<double>(k) * kSampleTime; }

  // One sample, with the request u (if any) answering it.
  SupervisorOutput sample(std::optional<double> u = std::nullopt,
                          std::optional<ModeCommand> command = std::nullopt) {
    SupervisorInput in;
    in.t = t();
    in.measurement = measurement();
    if (u) in.request = ValveRequest{*u, k, t()};
    in.command = std::move(command);
    in.controller_alive = alive;
    return step(in);
  }

  // One sample with this exact input, time and measurement from the script.
  SupervisorOutput sample_with(const std::optional<ValveRequest>& request) {
    SupervisorInput in;
    in.t = t();
    in.measurement = measurement();
    in.request = request;
    in.controller_alive = alive;
    return step(in);
  }

  SupervisorOutput command(CommandKind kind, std::optional<double> u = 0.0, std::string law = {}) {
    return sample(u, ModeCommand{next_id++, kind, std::move(law), {}});
  }

  // INIT -> STANDBY -> ARMED -> RUNNING, requests of u all along.
  SupervisorOutput bring_up(double u = 0.0) {
    sample(u);
    command(CommandKind::kArm, u);
    return command(CommandKind::kStart, u);
  }

  plant::SensorSample measurement() const {
    plant::SensorSample m = plant;
    m.seq = k;
    m.t = t();
    return m;
  }

  Supervisor sup;
  plant::SensorSample plant;  // x1, x2, p1, p2 of the next samples
  bool alive = true;
  std::uint64_t k = 0;
  std::uint64_t next_id = 1;
  SupervisorOutput last;

 private:
  SupervisorOutput step(const SupervisorInput& in) {
    last = sup.step(in);
    ++k;
    return last;
  }
};

}  // namespace ehs::supervisor::test
