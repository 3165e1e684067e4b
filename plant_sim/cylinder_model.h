#pragma once
// State derivative of the true plant (model doc section 1), a pure function:
//
//   x1' = x2
//   x2' = (A1*p1 - A2*p2 - fL - Ff(x2)) / m                                 (1)
//   p1' = be/(V01 + A1*x1) * ( Q1 - A1*x2 - Ct*(p1 - p2))                     (2)
//   p2' = be/(V02 - A2*x1) * (-Q2 + A2*x2 + Ct*(p1 - p2))
//   Q1  = g*xv*[s(xv)*sqrt(Ps - p1) + s(-xv)*sqrt(p1 - Pr)]  = g*xv*R1        (3)
//   Q2  = g*xv*[s(xv)*sqrt(p2 - Pr) + s(-xv)*sqrt(Ps - p2)]  = g*xv*R2
//   xv'' = wn^2*(u - xv) - 2*zeta*wn*xv'        (valve lag; off: xv = u)
//
// with the friction Ff of friction.h, s(v) = 1 for v >= 0 else 0, and the
// spool xv in mA equivalent.
//
// Physical limits, as the derivative sees them (HydraulicPlant also clamps
// the state after every sub-step; docs/plant-model.md):
// - Pressures: a negative square-root argument counts as 0 (so a pressure past
//   its bound gives no flow through that edge); the forces and leakage use p
//   clamped to [Pr, Ps]; at a bound, a pressure rate that would push further
//   out is set to 0 (the relief valve / cavitation holds it there).
// - End stops at +-x_max: a velocity into the stop is treated as 0 (the stop
//   is inelastic) and so is an acceleration into it when the piston rests
//   there (the stop supplies the reaction force). The volumes use x1 clamped
//   to the stroke, so they stay positive in RK4's intermediate stages.
//
// Away from the limits this is exactly eq. (1)-(3); reduced_g_xb3_rate()
// gives the left side g(x)*xb3' of the reduced form (4) from it.

#include <algorithm>
#include <cmath>

#include "plant_sim/plant_parameters.h"
#include "plant_sim/plant_state.h"

namespace ehs::plant {

// The bracketed square roots of eq. (3) for an opening xv (mA equivalent).
struct ValveRoots {
  double r1 = 0.0;  // sqrt(Pa)
  double r2 = 0.0;  // sqrt(Pa)
};

// Any pressures: a negative argument (a pressure past its bound, as RK4's
// intermediate stages can produce) counts as 0. s(xv) picks the metering
// edges: supply->1 and 2->return when extending, supply->2 and 1->return when
// retracting.
inline ValveRoots valve_roots(const PlantParameters& p, double p1, double p2, double xv) {
  if (xv >= 0.0) return {std::sqrt(std::max(p.ps - p1, 0.0)), std::sqrt(std::max(p2 - p.pr, 0.0))};
  return {std::sqrt(std::max(p1 - p.pr, 0.0)), std::sqrt(std::max(p.ps - p2, 0.0))};
}

// valve_roots() for pressures strictly inside (Pr, Ps), where no argument can
// be negative: one square root per edge without the max, which the compiler
// would otherwise turn into a branch around each root and a merge through
// memory, on the integrator's critical chain.
inline ValveRoots valve_roots_inside(const PlantParameters& p, double p1, double p2, double xv) {
  const bool extending = xv >= 0.0;
  return {std::sqrt(extending ? p.ps - p1 : p1 - p.pr),
          std::sqrt(extending ? p2 - p.pr : p.ps - p2)};
}

// The valve opening the flows see: the spool state with the lag, else u itself.
inline double valve_opening(const PlantParameters& p, const PlantState& s, double u_ma) {
  return p.valve_lag ? s.spool_ma : u_ma;
}

// The derivative at s and, in the same pass, the RK4 stage state
// base + a*derivative, with the valve lag fixed at compile time (kLag ==
// p.valve_lag). The integrator is bound by the latency of the chain from one
// stage's pressures to the next's (docs/plant-model.md), so the stage
// pressures are formed as sums of products whose factors, except the square
// roots R and the velocity v, are known early:
//
//   p1 + a*p1' = ((base.p1 - a*c1*Ct*(p1 - p2)) - (a*c1*A1)*v) + (a*c1*g*xv)*R1,  c1 = be/V1
//
// (resp. for p2), and the limits are tested only where they can act. Each
// stage then waits for a subtraction, a square root, a multiplication and an
// addition of the pressure. The derivative itself is eq. (1)-(3) in the
// textbook order; the stage states differ from base + a*derivative in the
// last bits only. Always inlined: called four times per RK4 step, and a call
// would spill the whole state to memory on the critical chain.
template <bool kLag>
[[gnu::always_inline]] inline PlantDerivative derivative_and_stage(
    const PlantParameters& p, const PlantState& s, double u_ma, double fl_n,
    const PlantState& base, double a, PlantState* stage) {
  const double xv = kLag ? s.spool_ma : u_ma;
  // Forces and leakage see the pressures clamped to [Pr, Ps]; a pressure at a
  // bound is rare, so the clamp is a branch, not a min/max on every stage.
  const bool p1_at_bound = !(s.p1 < p.ps && s.p1 > p.pr);
  const bool p2_at_bound = !(s.p2 < p.ps && s.p2 > p.pr);
  // The roots straight from the state (not from the clamped copies below):
  // one operation less on the critical path of every RK4 stage.
  // (__builtin_expect: lay the inside case out as the straight path.)
  const bool any_at_bound = __builtin_expect(p1_at_bound || p2_at_bound, 0);
  const ValveRoots r = any_at_bound ? valve_roots(p, s.p1, s.p2, xv)
                                    : valve_roots_inside(p, s.p1, s.p2, xv);
  double p1 = s.p1;
  double p2 = s.p2;
  if (p1_at_bound) p1 = std::clamp(p1, p.pr, p.ps);
  if (p2_at_bound) p2 = std::clamp(p2, p.pr, p.ps);

  // End stops: only when the piston is at one can they change v, acc or x1.
  const bool at_top = s.x1 >= p.x_max;
  const bool at_bottom = s.x1 <= -p.x_max;
  double v = s.x2;
  double x1 = s.x1;
  if (__builtin_expect(at_top || at_bottom, 0)) {
    if ((at_top && v > 0.0) || (at_bottom && v < 0.0)) v = 0.0;
    x1 = at_top ? p.x_max : -p.x_max;
  }
  double acc = (p.a1 * p1 - p.a2 * p2 - fl_n - p.friction.force(v)) * p.inv_mass;
  if ((at_top && v == 0.0 && acc > 0.0) || (at_bottom && v == 0.0 && acc < 0.0)) acc = 0.0;

  const double c1 = p.beta_e / (p.v01 + p.a1 * x1);
  const double c2 = p.beta_e / (p.v02 - p.a2 * x1);
  const double gxv = p.g * xv;
  const double leak = p.ct * (p1 - p2);

  PlantDerivative d;
  d.x1 = v;
  d.x2 = acc;
  d.p1 = c1 * (gxv * r.r1 - p.a1 * v - leak);
  d.p2 = c2 * (-gxv * r.r2 + p.a2 * v + leak);
  const double ac1 = a * c1;
  const double ac2 = a * c2;
  stage->p1 = ((base.p1 - ac1 * leak) - (ac1 * p.a1) * v) + (ac1 * gxv) * r.r1;
  stage->p2 = ((base.p2 + ac2 * leak) + (ac2 * p.a2) * v) - (ac2 * gxv) * r.r2;
  // At a bound, a rate that would push the pressure further out is 0 (the
  // relief valve / cavitation holds it there).
  if (p1_at_bound && ((p1 >= p.ps && d.p1 > 0.0) || (p1 <= p.pr && d.p1 < 0.0))) {
    d.p1 = 0.0;
    stage->p1 = base.p1;
  }
  if (p2_at_bound && ((p2 >= p.ps && d.p2 > 0.0) || (p2 <= p.pr && d.p2 < 0.0))) {
    d.p2 = 0.0;
    stage->p2 = base.p2;
  }
  if constexpr (kLag) {
    d.spool_ma = s.spool_rate_ma_per_s;
    d.spool_rate = p.wn2 * (u_ma - s.spool_ma) - p.two_zeta_wn * s.spool_rate_ma_per_s;
  }
  stage->x1 = base.x1 + a * d.x1;
  stage->x2 = base.x2 + a * d.x2;
  stage->spool_ma = base.spool_ma + a * d.spool_ma;
  stage->spool_rate_ma_per_s = base.spool_rate_ma_per_s + a * d.spool_rate;
  return d;
}

// The derivative alone (derivative_and_stage without a stage to form).
template <bool kLag>
inline PlantDerivative derivatives_with_lag(const PlantParameters& p, const PlantState& s,
                                            double u_ma, double fl_n) {
  PlantState unused;
  return derivative_and_stage<kLag>(p, s, u_ma, fl_n, s, 0.0, &unused);
}

// Full derivative at state s, valve current u (mA) and load force fL (N).
inline PlantDerivative derivatives(const PlantParameters& p, const PlantState& s, double u_ma,
                                   double fl_n) {
  return p.valve_lag ? derivatives_with_lag<true>(p, s, u_ma, fl_n)
                     : derivatives_with_lag<false>(p, s, u_ma, fl_n);
}

// xb3 = (A1*p1 - A2*p2)/m, the acceleration the chamber pressures produce (eq. 4).
inline double xb3(const PlantParameters& p, const PlantState& s) {
  return (p.a1 * s.p1 - p.a2 * s.p2) * p.inv_mass;
}

// g(x) = (V01 + A1*x1)*(V02 - A2*x1) of eq. (4), m^6.
inline double reduced_g(const PlantParameters& p, double x1) {
  return (p.v01 + p.a1 * x1) * (p.v02 - p.a2 * x1);
}

// g(x)*xb3' from the full derivative d at s: the left side of eq. (4), which
// equals h1(x)*xv + h2(x) wherever the limits are inactive. m^6/s^3.
inline double reduced_g_xb3_rate(const PlantParameters& p, const PlantState& s,
                                 const PlantDerivative& d) {
  return reduced_g(p, s.x1) * (p.a1 * d.p1 - p.a2 * d.p2) * p.inv_mass;
}

}  // namespace ehs::plant
