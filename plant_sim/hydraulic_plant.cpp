#include "plant_sim/hydraulic_plant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plant_sim/cylinder_model.h"

namespace ehs::plant {
namespace {

// Largest |lambda|*h allowed on the friction mode (rate (b + Fc/v_s)/m). RK4
// is stable up to 2.78 on the real axis; 1 keeps its local error small too.
constexpr double kMaxFrictionStepRatio = 1.0;

// A remainder of dt this small relative to h is rounding, not a sub-step.
constexpr double kSubstepCountTolerance = 1e-9;

// Bisections locating a spool zero crossing inside a sub-step: 2^-30 of h
// leaves a kink too short to matter.
constexpr int kCrossingBisections = 30;

double effective_substep(const PlantParameters& p) {
  double h = p.substep_s;
  const double friction_rate = p.friction.max_slope() * p.inv_mass;
  if (friction_rate > 0.0) h = std::min(h, kMaxFrictionStepRatio / friction_rate);
  return h;
}

// Time in (0, h) where the spool passes zero between states a and b, from the
// cubic Hermite interpolant of its values and rates (accurate to O(h^4)),
// found by bisection (the signs at the ends differ).
double spool_zero_crossing(const PlantState& a, const PlantState& b, double h) {
  const double x0 = a.spool_ma;
  const double x1 = b.spool_ma;
  const double m0 = h * a.spool_rate_ma_per_s;
  const double m1 = h * b.spool_rate_ma_per_s;
  const auto at = [&](double s) {
    const double s2 = s * s;
    const double s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * x1 +
           (s3 - s2) * m1;
  };
  double lo = 0.0;
  double hi = 1.0;
  const bool lo_nonneg = x0 >= 0.0;
  for (int i = 0; i < kCrossingBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    if ((at(mid) >= 0.0) == lo_nonneg) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi) * h;
}

// *sum += 2 k (RK4's weights of its middle stages).
inline void add_twice(const PlantDerivative& k, PlantDerivative* sum) {
  sum->x1 += 2.0 * k.x1;
  sum->x2 += 2.0 * k.x2;
  sum->p1 += 2.0 * k.p1;
  sum->p2 += 2.0 * k.p2;
  sum->spool_ma += 2.0 * k.spool_ma;
  sum->spool_rate += 2.0 * k.spool_rate;
}

// After every sub-step: pressures into [Pr, Ps], the piston within the stops.
inline void enforce_limits(const PlantParameters& p, PlantState* s) {
  s->p1 = std::clamp(s->p1, p.pr, p.ps);
  s->p2 = std::clamp(s->p2, p.pr, p.ps);
  // Inelastic end stops: the piston stays at the stop and loses the velocity into it.
  if (s->x1 >= p.x_max) {
    s->x1 = p.x_max;
    s->x2 = std::min(s->x2, 0.0);
  } else if (s->x1 <= -p.x_max) {
    s->x1 = -p.x_max;
    s->x2 = std::max(s->x2, 0.0);
  }
}

// One classical RK4 step from s, followed by enforce_limits. fL = f_steps +
// sines, whose value at t is f_smooth0; *f_smooth1 gets their value at t + h.
// kLag == p.valve_lag and kSines == load.has_sines(). Each stage forms the
// next stage's state in the same pass (derivative_and_stage), the last one
// the result s + h/6 (k1 + 2 k2 + 2 k3) + h/6 k4. Always inlined into the
// sub-step loop, where the state then stays in registers.
template <bool kLag, bool kSines>
[[gnu::always_inline]] inline PlantState rk4(const PlantParameters& p, const LoadForce& load,
                                             const PlantState& s, double u_ma, double t,
                                             double h, double f_steps, double f_smooth0,
                                             double* f_smooth1) {
  const double half = 0.5 * h;
  const double w = h / 6.0;
  const double f_smooth_mid = kSines ? load.smooth_at(t + half) : 0.0;
  *f_smooth1 = kSines ? load.smooth_at(t + h) : 0.0;
  const double f0 = f_steps + f_smooth0;
  const double fm = f_steps + f_smooth_mid;
  const double f1 = f_steps + *f_smooth1;

  // sum = k1 + 2 k2 + 2 k3, accumulated as the stages go so that only the
  // running sum stays live (16 SSE registers hold little more than one state).
  PlantState s2, s3, s4, r;
  PlantDerivative sum = derivative_and_stage<kLag>(p, s, u_ma, f0, s, half, &s2);
  const PlantDerivative k2 = derivative_and_stage<kLag>(p, s2, u_ma, fm, s, half, &s3);
  add_twice(k2, &sum);
  const PlantDerivative k3 = derivative_and_stage<kLag>(p, s3, u_ma, fm, s, h, &s4);
  add_twice(k3, &sum);
  PlantState base;
  base.x1 = s.x1 + w * sum.x1;
  base.x2 = s.x2 + w * sum.x2;
  base.p1 = s.p1 + w * sum.p1;
  base.p2 = s.p2 + w * sum.p2;
  base.spool_ma = s.spool_ma + w * sum.spool_ma;
  base.spool_rate_ma_per_s = s.spool_rate_ma_per_s + w * sum.spool_rate;
  derivative_and_stage<kLag>(p, s4, u_ma, f1, base, w, &r);
  enforce_limits(p, &r);
  return r;
}

// The sub-step from s of length h whose full RK4 step `full` crossed spool
// zero, redone as two steps meeting at the crossing. Rare (a few sub-steps
// per reversal), so kept out of line, away from the common path's registers.
template <bool kLag, bool kSines>
[[gnu::noinline]] PlantState rk4_split(const PlantParameters& p, const LoadForce& load,
                                       const PlantState& s, const PlantState& full, double u_ma,
                                       double t, double h, double f_steps, double f_smooth0,
                                       double* f_smooth1) {
  const double tau = spool_zero_crossing(s, full, h);
  double f_smooth_tau = 0.0;
  const PlantState mid = rk4<kLag, kSines>(p, load, s, u_ma, t, tau, f_steps, f_smooth0,
                                           &f_smooth_tau);
  return rk4<kLag, kSines>(p, load, mid, u_ma, t + tau, h - tau, f_steps, f_smooth_tau,
                           f_smooth1);
}

}  // namespace

HydraulicPlant::HydraulicPlant(const config::PlantParams& params, const config::LoadProfile& load)
    : params_(PlantParameters::from_config(params)),
      load_(load),
      h_(effective_substep(params_)),
      state_(params_.initial) {}

void HydraulicPlant::reset() {
  state_ = params_.initial;
  t_ = 0.0;
  t_compensation_ = 0.0;
}

double HydraulicPlant::true_xb3() const { return xb3(params_, state_); }

double HydraulicPlant::applied_current_ma(double u_ma) const {
  if (!std::isfinite(u_ma)) return 0.0;
  return std::clamp(u_ma, -params_.rated_current_ma, params_.rated_current_ma);
}

void HydraulicPlant::step(double requested_u_ma, double dt_s) {
  if (!(dt_s > 0.0)) throw std::invalid_argument("HydraulicPlant::step: dt must be > 0");
  const double u_ma = applied_current_ma(requested_u_ma);
  if (!params_.valve_lag) {
    // Without the lag the spool fields report the opening the flows see.
    state_.spool_ma = u_ma;
    state_.spool_rate_ma_per_s = 0.0;
  }
  // Break the interval at load steps so no RK4 sub-step straddles a jump of fL
  // (that would cost the method its order: an O(h) error per step).
  double t = t_;
  double left = dt_s;
  for (;;) {
    const double t_break = load_.next_step_after(t);
    if (!(t_break - t < left)) break;
    integrate(u_ma, t, t_break - t);
    left -= t_break - t;
    t = t_break;
  }
  integrate(u_ma, t, left);
  advance_clock(dt_s);
}

void HydraulicPlant::advance_clock(double dt_s) {
  // Compensated (Kahan) sum, so k steps of T land on k*T to the last bit and a
  // load step at a sample instant is not missed by a rounding error.
  const double y = dt_s - t_compensation_;
  const double t_new = t_ + y;
  t_compensation_ = (t_new - t_) - y;
  t_ = t_new;
}

void HydraulicPlant::integrate(double u_ma, double t0, double span) {
  // The valve lag and the load's sines are fixed per plant: choose the
  // inner loop once, without their tests in every RK4 stage.
  if (params_.valve_lag) {
    if (load_.has_sines()) {
      integrate_span<true, true>(u_ma, t0, span);
    } else {
      integrate_span<true, false>(u_ma, t0, span);
    }
  } else if (load_.has_sines()) {
    integrate_span<false, true>(u_ma, t0, span);
  } else {
    integrate_span<false, false>(u_ma, t0, span);
  }
}

template <bool kLag, bool kSines>
void HydraulicPlant::integrate_span(double u_ma, double t0, double span) {
  const double n_real = std::ceil(span / h_ - kSubstepCountTolerance);
  const int n = std::max(1, static_cast<int>(n_real));
  const double last = span - (n - 1) * h_;
  // No step of fL lies inside (t0, t0 + span): its stepped part is constant here.
  const double f_steps = load_.steps_at(t0);
  double f_smooth = load_.smooth_at(t0);
  // The state stays in registers over the sub-steps.
  PlantState x = state_;
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i * h_;
    const double h = i + 1 < n ? h_ : last;
    // One sub-step from t of length h, split where the spool crosses zero.
    double f_smooth1 = 0.0;
    PlantState next =
        rk4<kLag, kSines>(params_, load_, x, u_ma, t, h, f_steps, f_smooth, &f_smooth1);
    if (kLag && (next.spool_ma >= 0.0) != (x.spool_ma >= 0.0)) {
      // The spool crossed zero, where the slope of the flows in xv jumps (the
      // index function of eq. 3 switches edges). RK4 across that kink loses
      // its order, so the sub-step is split at the crossing.
      next = rk4_split<kLag, kSines>(params_, load_, x, next, u_ma, t, h, f_steps, f_smooth,
                                     &f_smooth1);
    }
    x = next;
    f_smooth = f_smooth1;
  }
  state_ = x;
}

}  // namespace ehs::plant
