// The limiters, validators and monitors on their own.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "supervisor/current_saturation.h"
#include "supervisor/fallback_position_hold.h"
#include "supervisor/measurement_monitor.h"
#include "supervisor/miss_monitor.h"
#include "supervisor/pressure_limiter.h"
#include "supervisor/request_validator.h"
#include "supervisor/slew_rate_limiter.h"
#include "supervisor/stroke_limiter.h"

namespace ehs::supervisor {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(CurrentSaturation, ClampsToTheLimitAndMapsNaNToNull) {
  const CurrentSaturation sat(10.0);
  EXPECT_EQ(sat.enforce(3.25).u_ma, 3.25);
  EXPECT_FALSE(sat.enforce(3.25).limited);
  EXPECT_EQ(sat.enforce(10.0).u_ma, 10.0);
  EXPECT_FALSE(sat.enforce(-10.0).limited);
  EXPECT_EQ(sat.enforce(10.5).u_ma, 10.0);
  EXPECT_TRUE(sat.enforce(10.5).limited);
  EXPECT_EQ(sat.enforce(-1e300).u_ma, -10.0);
  EXPECT_EQ(sat.enforce(kInf).u_ma, 10.0);
  EXPECT_EQ(sat.enforce(-kInf).u_ma, -10.0);
  EXPECT_EQ(sat.enforce(kNaN).u_ma, 0.0);
  EXPECT_TRUE(sat.enforce(kNaN).limited);
}

TEST(CurrentSaturation, RefusesALimitThatIsNotPositive) {
  EXPECT_THROW(CurrentSaturation{0.0}, std::invalid_argument);
  EXPECT_THROW(CurrentSaturation{-1.0}, std::invalid_argument);
  EXPECT_THROW(CurrentSaturation{kNaN}, std::invalid_argument);
  EXPECT_THROW(CurrentSaturation{kInf}, std::invalid_argument);
}

TEST(SlewRateLimiter, OffByDefault) {
  const SlewRateLimiter slew{config::SlewRateLimit()};
  EXPECT_EQ(slew.enforce(10.0, -10.0, 1e-3).u_ma, 10.0);
  EXPECT_FALSE(slew.enforce(10.0, -10.0, 1e-3).limited);
}

TEST(SlewRateLimiter, LimitsTheChangePerSample) {
  config::SlewRateLimit c;
  c.set_enabled(true);
  c.set_max_rate_ma_per_s(1000.0);  // 1 mA per 1 ms sample
  const SlewRateLimiter slew(c);
  EXPECT_DOUBLE_EQ(slew.enforce(5.0, 0.0, 1e-3).u_ma, 1.0);
  EXPECT_TRUE(slew.enforce(5.0, 0.0, 1e-3).limited);
  EXPECT_DOUBLE_EQ(slew.enforce(-5.0, 2.0, 2e-3).u_ma, 0.0);
  EXPECT_EQ(slew.enforce(0.5, 0.0, 1e-3).u_ma, 0.5);
  EXPECT_FALSE(slew.enforce(0.5, 0.0, 1e-3).limited);
  EXPECT_EQ(slew.enforce(5.0, 2.0, 0.0).u_ma, 2.0);   // no time, no change
  EXPECT_EQ(slew.enforce(5.0, 2.0, -1.0).u_ma, 2.0);
  EXPECT_EQ(slew.enforce(kNaN, 2.0, 1e-3).u_ma, 0.0);
}

config::StrokeLimit stroke_config() {
  config::StrokeLimit c;  // defaults: +-0.24 m, 10 m/s^2, 5 ms, 5 mA
  return c;
}

TEST(StrokeLimiter, LeavesTheCommandAloneAwayFromTheLimits) {
  const StrokeLimiter s(stroke_config());
  EXPECT_EQ(s.enforce(7.5, 0.0, 0.2).u_ma, 7.5);
  EXPECT_FALSE(s.enforce(-7.5, 0.1, -0.2).limited);
  // The nominal sine (50 mm, 0.1 Hz: v <= 31 mm/s) is far from any limit.
  EXPECT_FALSE(s.enforce(10.0, 0.05, 0.0314).limited);
}

TEST(StrokeLimiter, RefusesPushingOutInTheBandAndBrakesAtTheLimit) {
  const StrokeLimiter s(stroke_config());
  // v = 0.2 m/s: stop distance = 0.2*0.005 + 0.04/20 = 0.003 m; band 2 mm.
  EXPECT_FALSE(s.enforce(4.0, 0.2349, 0.2).limited);        // stops at 0.2379
  EXPECT_EQ(s.enforce(4.0, 0.2351, 0.2).u_ma, 0.0);         // 0.2381: in the band
  EXPECT_EQ(s.enforce(-1.0, 0.2351, 0.2).u_ma, -1.0);       // pulling in is fine
  const LimitedValue braked = s.enforce(4.0, 0.2371, 0.2);  // 0.2401: past the limit
  EXPECT_TRUE(braked.limited);
  EXPECT_EQ(braked.u_ma, -5.0);
  EXPECT_EQ(s.enforce(-8.0, 0.2371, 0.2).u_ma, -8.0);       // braking harder passes
  // Mirrored at the lower limit.
  EXPECT_FALSE(s.enforce(-4.0, -0.2349, -0.2).limited);
  EXPECT_EQ(s.enforce(-4.0, -0.2351, -0.2).u_ma, 0.0);
  EXPECT_EQ(s.enforce(-4.0, -0.2371, -0.2).u_ma, 5.0);
}

TEST(StrokeLimiter, AtTheLimitNothingPushesFurtherOut) {
  const StrokeLimiter s(stroke_config());
  EXPECT_EQ(s.enforce(3.0, 0.245, 0.0).u_ma, 0.0);
  EXPECT_EQ(s.enforce(-3.0, 0.245, 0.0).u_ma, -3.0);  // pulling back in is fine
  EXPECT_EQ(s.enforce(3.0, 0.245, -0.01).u_ma, 0.0);  // moving in, still no push out
  EXPECT_EQ(s.enforce(3.0, 0.239, 0.0).u_ma, 0.0);    // parked in the band
  EXPECT_EQ(s.enforce(3.0, 0.2379, 0.0).u_ma, 3.0);   // just inside it
  EXPECT_EQ(s.enforce(-3.0, -0.245, 0.0).u_ma, 0.0);
  EXPECT_EQ(s.enforce(3.0, -0.245, 0.0).u_ma, 3.0);
}

TEST(StrokeLimiter, AWindowNarrowerThanTheBrakingDistanceBrakesTheWayItMoves) {
  config::StrokeLimit c;
  c.set_min_position_m(-0.001);
  c.set_max_position_m(0.001);
  const StrokeLimiter s(c);
  EXPECT_EQ(s.enforce(2.0, -0.001, 0.3).u_ma, -5.0);
  EXPECT_EQ(s.enforce(-2.0, 0.001, -0.3).u_ma, 5.0);
}

TEST(StrokeLimiter, NonFiniteInputsGiveNull) {
  const StrokeLimiter s(stroke_config());
  EXPECT_EQ(s.enforce(3.0, kNaN, 0.0).u_ma, 0.0);
  EXPECT_EQ(s.enforce(3.0, 0.0, kInf).u_ma, 0.0);
  EXPECT_EQ(s.enforce(kNaN, 0.0, 0.0).u_ma, 0.0);
}

TEST(StrokeLimiter, CanBeSwitchedOff) {
  config::StrokeLimit c;
  c.set_enabled(false);
  EXPECT_EQ(StrokeLimiter(c).enforce(3.0, 0.3, 1.0).u_ma, 3.0);
}

TEST(PressureLimiter, ForbidsFeedingAnOverPressuredChamber) {
  const PressureLimiter p{config::PressureLimit()};  // 9.5 MPa max, 0 min
  EXPECT_FALSE(p.enforce(5.0, 3e6, 3e6).limited);
  EXPECT_EQ(p.enforce(5.0, 9.5e6, 3e6).u_ma, 0.0);   // p1 high: no u > 0
  EXPECT_EQ(p.enforce(-5.0, 9.5e6, 3e6).u_ma, -5.0);  // draining chamber 1 is fine
  EXPECT_EQ(p.enforce(-5.0, 3e6, 9.6e6).u_ma, 0.0);  // p2 high: no u < 0
  EXPECT_EQ(p.enforce(5.0, 3e6, 9.6e6).u_ma, 5.0);
  EXPECT_EQ(p.enforce(5.0, 9.6e6, 9.6e6).u_ma, 0.0);
  EXPECT_EQ(p.enforce(-5.0, 9.6e6, 9.6e6).u_ma, 0.0);
}

TEST(PressureLimiter, ForbidsDrainingACavitatingChamber) {
  const PressureLimiter p{config::PressureLimit()};
  EXPECT_EQ(p.enforce(-5.0, -1e3, 3e6).u_ma, 0.0);  // p1 below min: no u < 0
  EXPECT_EQ(p.enforce(5.0, -1e3, 3e6).u_ma, 5.0);
  EXPECT_EQ(p.enforce(5.0, 3e6, -1e3).u_ma, 0.0);   // p2 below min: no u > 0
  EXPECT_FALSE(p.enforce(5.0, 0.0, 3e6).limited);   // at the minimum is allowed
  EXPECT_EQ(p.enforce(5.0, kNaN, 3e6).u_ma, 0.0);
}

TEST(RequestValidator, RejectsByReasonInOrder) {
  RequestValidator v(config::RequestValidation(), 10.0);  // 1.5 ms, factor 1.5
  EXPECT_EQ(v.check({1.0, 5, 0.005}, 0.005), std::nullopt);
  EXPECT_EQ(v.check({kNaN, 6, 0.006}, 0.006), RequestRejection::kNonFinite);
  EXPECT_EQ(v.check({1.0, 6, kInf}, 0.006), RequestRejection::kNonFinite);
  EXPECT_EQ(v.check({15.01, 6, 0.006}, 0.006), RequestRejection::kOutOfRange);
  EXPECT_EQ(v.check({1.0, 5, 0.005}, 0.006), RequestRejection::kDuplicate);
  EXPECT_EQ(v.check({1.0, 4, 0.004}, 0.006), RequestRejection::kOutOfOrder);
  EXPECT_EQ(v.check({1.0, 6, 0.004}, 0.006), RequestRejection::kStale);
  EXPECT_EQ(v.check({1.0, 6, 0.008}, 0.006), RequestRejection::kFuture);
  // None of the rejected ones moved the newest seq: 6 is still acceptable.
  EXPECT_EQ(v.check({14.9, 6, 0.005}, 0.006), std::nullopt);  // one sample old, saturated later
  EXPECT_EQ(v.check({1.0, 6, 0.006}, 0.006), RequestRejection::kDuplicate);
}

TEST(MeasurementMonitor, KeepsTheNewestValidSampleAndTimesOut) {
  MeasurementMonitor m(0.005);
  EXPECT_FALSE(m.valid_at(0.0));
  plant::SensorSample s;
  s.seq = 10;
  s.t = 0.010;
  s.x1 = 0.1;
  EXPECT_EQ(m.update(s), std::nullopt);
  EXPECT_EQ(m.update(s), std::nullopt);  // the same sample again is fine
  plant::SensorSample bad = s;
  bad.seq = 11;
  bad.t = 0.011;
  bad.p2 = kNaN;
  EXPECT_EQ(m.update(bad), MeasurementRejection::kNonFinite);
  plant::SensorSample old = s;
  old.seq = 9;
  EXPECT_EQ(m.update(old), MeasurementRejection::kOutOfOrder);
  EXPECT_EQ(m.newest()->seq, 10u);
  EXPECT_TRUE(m.valid_at(0.0149));
  EXPECT_FALSE(m.valid_at(0.0151));
}

TEST(MissMonitor, HoldsThenSafeThenEscalates) {
  config::MissPolicy c;
  c.set_tolerated_misses(2);
  c.set_escalate_after_misses(4);
  MissMonitor m(c);
  EXPECT_EQ(m.record(true), MissPhase::kFresh);
  EXPECT_EQ(m.record(false), MissPhase::kHoldLast);
  EXPECT_EQ(m.record(false), MissPhase::kHoldLast);
  EXPECT_EQ(m.record(false), MissPhase::kSafe);
  EXPECT_EQ(m.record(false), MissPhase::kEscalate);
  EXPECT_EQ(m.consecutive(), 4u);
  EXPECT_EQ(m.record(true), MissPhase::kFresh);
  EXPECT_EQ(m.consecutive(), 0u);
  EXPECT_EQ(m.record(false), MissPhase::kHoldLast);
  m.reset();
  EXPECT_EQ(m.consecutive(), 0u);
}

TEST(FallbackPositionHold, PullsBackWithDampingWithinItsLimit) {
  const FallbackPositionHold h{config::FallbackHold()};  // 150 mA/m, 0.2 mA s/m, 2 mA
  EXPECT_DOUBLE_EQ(h.command(0.1, 0.1, 0.0), 0.0);
  EXPECT_NEAR(h.command(0.1, 0.09, 0.0), 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(h.command(0.1, 0.1, 1.0), -0.2);
  EXPECT_DOUBLE_EQ(h.command(0.1, 0.0, 0.0), 2.0);   // clipped to its own limit
  EXPECT_DOUBLE_EQ(h.command(-0.2, 0.0, 0.0), -2.0);
}

}  // namespace
}  // namespace ehs::supervisor
