#include "supervisor/measurement_monitor.h"

#include <cmath>

namespace ehs::supervisor {

std::optional<MeasurementRejection> MeasurementMonitor::update(const plant::SensorSample& s) {
  if (!std::isfinite(s.t) || !std::isfinite(s.x1) || !std::isfinite(s.x2) ||
      !std::isfinite(s.p1) || !std::isfinite(s.p2)) {
    return MeasurementRejection::kNonFinite;
  }
  if (newest_ && s.seq < newest_->seq) return MeasurementRejection::kOutOfOrder;
  newest_ = s;
  return std::nullopt;
}

}  // namespace ehs::supervisor
