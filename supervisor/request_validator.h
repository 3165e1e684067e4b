#pragma once
// Checks each valve request before the supervisor may use it
// (RequestValidation in idl/ehs_supervisor.proto). A request is rejected, in
// this order of checks, when:
//   non-finite    u or t is NaN or Inf
//   out of range  |u| > out_of_range_factor * current limit (a broken sender)
//   duplicate     seq equals the newest accepted seq
//   out of order  seq is below the newest accepted seq
//   stale         now - t > max_age_s
//   future        t - now > max_age_s
// Only an accepted request becomes the newest; a rejected one changes nothing.

#include <cstdint>
#include <optional>
#include <string_view>

#include "idl/ehs_supervisor.pb.h"
#include "supervisor/valve_request.h"

namespace ehs::supervisor {

enum class RequestRejection : std::uint8_t {
  kNonFinite,
  kOutOfRange,
  kDuplicate,
  kOutOfOrder,
  kStale,
  kFuture,
};
inline constexpr int kRequestRejectionCount = 6;

// "non-finite", "out of range", "duplicate", "out of order", "stale", "future".
std::string_view to_string(RequestRejection reason);

class RequestValidator {
 public:
  RequestValidator(const config::RequestValidation& config, double current_limit_ma);

  // nullopt: accepted (and remembered as the newest); otherwise why not.
  std::optional<RequestRejection> check(const ValveRequest& request, double now_s);

  double max_age_s() const { return max_age_s_; }
  // A new run of the plant: its seq begins again, nothing is the newest.
  void restart() { newest_seq_.reset(); }

 private:
  double max_age_s_;
  double max_abs_u_ma_;
  std::optional<std::uint64_t> newest_seq_;
};

}  // namespace ehs::supervisor
