#include "controller/adaptive_robust_controller.h"

#include <algorithm>
#include <cmath>

#include "controller/smooth_step.h"

namespace ehs::control {
namespace {

Vec3 diag(const config::Diag3& d) { return {d.c0(), d.c1(), d.c2()}; }

SlidingModeObserverParams observer_params(const config::RobustGains& g) {
  SlidingModeObserverParams p;
  p.beta = g.observer_beta();
  p.exponent_gain = g.observer_exponent_gain();
  p.exponent_cap = g.observer_exponent_cap();
  p.filter_tau_rad_s = g.observer_filter_tau_rad_s();
  return p;
}

}  // namespace

AdaptiveRobustController::AdaptiveRobustController(Variant variant,
                                                   const config::RobustGains& gains,
                                                   const config::PlantParams& nominal_model,
                                                   double current_limit_ma, double sample_time_s)
    : variant_(variant),
      nominal_(ModelCoefficients::from(nominal_model)),
      k1_(gains.k1()),
      k2_(gains.h1() * gains.h1() / (4.0 * gains.delta()) + gains.eta2()),
      gamma_g_(diag(gains.gamma_g())),
      gamma_h1_(diag(gains.gamma_h1())),
      gamma_h2_(diag(gains.gamma_h2())),
      limit_ma_(current_limit_ma),
      observer_(observer_params(gains), sample_time_s),
      blend_time_s_(gains.take_over_blend_s()) {
  const double f = gains.parameter_bound_fraction();
  boxes_.g = ParameterBox::around(nominal_.ag, f);
  boxes_.h1 = ParameterBox::around(nominal_.ah1, f);
  boxes_.h2 = ParameterBox::around(nominal_.ah2, f);
  robust_.eta3 = gains.eta3();
  robust_.eps_g = gains.eps_g();
  robust_.eps_h1 = gains.eps_h1();
  robust_.eps_h2 = gains.eps_h2();
  robust_.eps_d = gains.eps_d();
  robust_.eps_e = gains.eps_e();
  robust_.k1_plus_k2 = k1_ + k2_;
  robust_.h1 = gains.h1();
  robust_.h2 = gains.h2();
  robust_.euclidean = gains.euclidean_robust_gain();
  if (variant_ == Variant::kDrc) gamma_g_ = gamma_h1_ = gamma_h2_ = Vec3{};
  reset();
}

void AdaptiveRobustController::reset() {
  ag_ = nominal_.ag;
  ah1_ = nominal_.ah1;
  ah2_ = nominal_.ah2;
  dde_.reset();
  observer_.reset();
  u_prev_ = 0.0;
  blend_active_ = false;
}

ReferenceSample AdaptiveRobustController::blended(const ReferenceSample& ref, double t) {
  const double tb = blend_time_s_;
  const SmoothStep m = smooth_step7((t - blend_t0_) / tb);
  if (m.s >= 1.0) {
    blend_active_ = false;
    return ref;
  }
  // delta = p q with p = e0 + e1 (t - t0), q = 1 - s(tau); derivatives in t.
  const double p = blend_e0_ + blend_e1_ * (t - blend_t0_);
  const double q = 1.0 - m.s, q1 = -m.ds / tb, q2 = -m.d2s / (tb * tb),
               q3 = -m.d3s / (tb * tb * tb);
  ReferenceSample r = ref;
  r.xd += p * q;
  r.xd1 += blend_e1_ * q + p * q1;
  r.xd2 += 2.0 * blend_e1_ * q1 + p * q2;
  r.xd3 += 3.0 * blend_e1_ * q2 + p * q3;
  return r;
}

ControlOutput AdaptiveRobustController::update(const FilteredState& x,
                                               const ReferenceSample& desired, double dt_s) {
  const ReferenceSample ref = blend_active_ ? blended(desired, x.t) : desired;
  const double xb3 = nominal_.xb3(x.p1, x.p2);
  const double dhat = dde_.estimate();

  // Steps 1 and 2.
  const double z1 = x.x1 - ref.xd;
  const double z1dot = x.x2 - ref.xd1;
  const double z2 = z1dot + k1_ * z1;
  const double xb3d = ref.xd2 - z1 - k1_ * z1dot - k2_ * z2 - dhat;
  const double z3 = xb3 - xb3d;

  // Computable part of xb3d' (the observer supplies xb3').
  const double xb3dot_hat = observer_.update(xb3);
  const double big_d = (k1_ + k1_ * k1_ * k2_) * z1 - (1.0 + k1_ * k2_) * z2 + xb3dot_hat;

  // Step 3. The valve branch s(u) follows the numerator (the denominator is positive).
  Regressors r = regressors(nominal_, x.x1, x.x2, x.p1, x.p2, true);
  const double g_hat = dot(ag_, r.gbar);
  const double gdot_hat = dot(ag_, r.gbar_dot);
  const Vec3 phi_g = {0.5 * r.gbar_dot[0] * z3 - r.gbar[0] * big_d,
                      0.5 * r.gbar_dot[1] * z3 - r.gbar[1] * big_d,
                      0.5 * r.gbar_dot[2] * z3 - r.gbar[2] * big_d};
  const double u1 = -dot(ah2_, r.h2bar) - 0.5 * gdot_hat * z3 + g_hat * big_d;
  const double k3 = robust_gain(robust_, boxes_, r, phi_g, u_prev_);
  const double u2 = -z2 - k3 * z3;
  const double numerator = u1 + u2;
  if (numerator < 0.0) r = regressors(nominal_, x.x1, x.x2, x.p1, x.p2, false);
  const double denominator = dot(ah1_, r.h1bar);

  double u_raw;
  if (denominator > 0.0 && std::isfinite(numerator)) {
    u_raw = numerator / denominator;
  } else {
    // No valve authority in the model (both orifices at zero pressure drop):
    // push toward the side the numerator asks for, bounded by the limit.
    u_raw = numerator >= 0.0 ? limit_ma_ : -limit_ma_;
  }
  const double u = std::clamp(u_raw, -limit_ma_, limit_ma_);

  // Adaptation with projection, using the applied u (NARC only; DRC has zero rates).
  if (variant_ == Variant::kNarc) {
    const Vec3 tau_h1 = {z3 * r.h1bar[0] * u, z3 * r.h1bar[1] * u, z3 * r.h1bar[2] * u};
    const Vec3 tau_h2 = {z3 * r.h2bar[0], z3 * r.h2bar[1], z3 * r.h2bar[2]};
    const Vec3 tau_g = {z3 * phi_g[0], z3 * phi_g[1], z3 * phi_g[2]};
    projected_step(ah1_, gamma_h1_, tau_h1, dt_s, boxes_.h1);
    projected_step(ah2_, gamma_h2_, tau_h2, dt_s, boxes_.h2);
    projected_step(ag_, gamma_g_, tau_g, dt_s, boxes_.g);
  }

  dde_.advance(ref.xd2, xb3);
  u_prev_ = u;

  ControlOutput out;
  out.u_ma = u;
  out.u_unsaturated_ma = u_raw;
  ControlTelemetry& t = out.telemetry;
  t.z1 = z1;
  t.z2 = z2;
  t.z3 = z3;
  t.dhat = dhat;
  t.k3 = k3;
  t.xb3dot_hat = xb3dot_hat;
  t.theta = {ag_[0], ag_[1], ag_[2], ah1_[0], ah1_[1], ah1_[2], ah2_[0], ah2_[1], ah2_[2]};
  return out;
}

void AdaptiveRobustController::take_over(const FilteredState& x, const ReferenceSample& ref,
                                         double u_applied_ma) {
  // The estimator and observer restart from the current acceleration so the
  // first update sees no artificial disturbance step; u_prev keeps k3 continuous.
  // The parameter estimates are kept (reset() first to restart from nominal).
  const double xb3 = nominal_.xb3(x.p1, x.p2);
  blend_active_ = true;
  blend_t0_ = x.t;
  blend_e0_ = x.x1 - ref.xd;
  blend_e1_ = x.x2 - ref.xd1;
  const ReferenceSample start = blended(ref, x.t);
  dde_.reset(start.xd2 - xb3);
  observer_.reset_to(xb3);
  u_prev_ = u_applied_ma;
}

}  // namespace ehs::control
