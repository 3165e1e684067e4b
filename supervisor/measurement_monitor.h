#pragma once
// Keeps the newest valid plant measurement and says whether it is recent
// enough to act on. A sample with a NaN or Inf field, or with a seq below the
// newest valid one, is rejected (counted by the caller) and the previous one
// kept; the same seq again is the same sample (the supervisor ticks without a
// new one) and is not an error. The measurement is valid at `now` when the
// newest valid sample is no older than measurement_timeout_s.

#include <cstdint>
#include <optional>

#include "plant_sim/sensor_sample.h"

namespace ehs::supervisor {

enum class MeasurementRejection : std::uint8_t { kNonFinite, kOutOfOrder };

class MeasurementMonitor {
 public:
  explicit MeasurementMonitor(double timeout_s) : timeout_s_(timeout_s) {}

  // nullopt: accepted (or the same sample again).
  std::optional<MeasurementRejection> update(const plant::SensorSample& sample);

  bool valid_at(double now_s) const {
    return newest_ && now_s - newest_->t <= timeout_s_;
  }

  const std::optional<plant::SensorSample>& newest() const { return newest_; }
  // A new run of the plant: no measurement until its first sample.
  void reset() { newest_.reset(); }

 private:
  double timeout_s_;
  std::optional<plant::SensorSample> newest_;
};

}  // namespace ehs::supervisor
