#include "supervisor/request_validator.h"

#include <cmath>

namespace ehs::supervisor {

std::string_view to_string(RequestRejection reason) {
  switch (reason) {
    case RequestRejection::kNonFinite: return "non-finite";
    case RequestRejection::kOutOfRange: return "out of range";
    case RequestRejection::kDuplicate: return "duplicate";
    case RequestRejection::kOutOfOrder: return "out of order";
    case RequestRejection::kStale: return "stale";
    case RequestRejection::kFuture: return "future";
  }
  return "?";
}

RequestValidator::RequestValidator(const config::RequestValidation& config,
                                   double current_limit_ma)
    : max_age_s_(config.max_age_s()),
      max_abs_u_ma_(config.out_of_range_factor() * current_limit_ma) {}

std::optional<RequestRejection> RequestValidator::check(const ValveRequest& r, double now_s) {
  if (!std::isfinite(r.u_ma) || !std::isfinite(r.t)) return RequestRejection::kNonFinite;
  if (std::fabs(r.u_ma) > max_abs_u_ma_) return RequestRejection::kOutOfRange;
  if (newest_seq_ && r.seq == *newest_seq_) return RequestRejection::kDuplicate;
  if (newest_seq_ && r.seq < *newest_seq_) return RequestRejection::kOutOfOrder;
  if (now_s - r.t > max_age_s_) return RequestRejection::kStale;
  if (r.t - now_s > max_age_s_) return RequestRejection::kFuture;
  newest_seq_ = r.seq;
  return std::nullopt;
}

}  // namespace ehs::supervisor
