// Whatever arrives (NaN, Inf, huge values, wrong seq and times, random
// commands, a flapping controller), the valve command stays finite and within
// the saturation, and every command gets exactly one answer.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "supervisor/supervisor.h"

namespace ehs::supervisor {
namespace {

double wild(std::mt19937_64& rng, double typical) {
  std::uniform_int_distribution<int> pick(0, 9);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  switch (pick(rng)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return uni(rng) < 0 ? -std::numeric_limits<double>::infinity()
                                : std::numeric_limits<double>::infinity();
    case 2: return uni(rng) * std::numeric_limits<double>::max();
    case 3: return uni(rng) * 1e6 * typical;
    default: return uni(rng) * typical;
  }
}

void run_random(const config::SupervisorConfig& config, double limit, std::uint64_t seed) {
  Supervisor sup(config, limit);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::uniform_int_distribution<int> kind(0, kCommandKindCount - 1);
  const char* laws[] = {"pid", "drc", "narc", "bogus"};
  double t = 0.0;
  std::uint64_t seq = 0;
  std::uint64_t id = 0;
  for (int i = 0; i < 40000; ++i) {
    SupervisorInput in;
    t += uni(rng) < 0.9 ? 0.001 : (uni(rng) < 0.5 ? 0.0 : 0.02);
    in.t = t;
    seq += uni(rng) < 0.9 ? 1 : 0;
    if (uni(rng) < 0.95) {
      plant::SensorSample m;
      m.seq = uni(rng) < 0.95 ? seq : seq - std::min<std::uint64_t>(seq, 3);
      m.t = uni(rng) < 0.95 ? t : wild(rng, 10.0);
      m.x1 = uni(rng) < 0.8 ? 0.3 * (2 * uni(rng) - 1) : wild(rng, 0.3);
      m.x2 = uni(rng) < 0.8 ? 0.5 * (2 * uni(rng) - 1) : wild(rng, 0.5);
      m.p1 = uni(rng) < 0.8 ? 1.1e7 * uni(rng) : wild(rng, 1e7);
      m.p2 = uni(rng) < 0.8 ? 1.1e7 * uni(rng) : wild(rng, 1e7);
      in.measurement = m;
    }
    if (uni(rng) < 0.9) {
      const std::uint64_t s = uni(rng) < 0.9 ? seq : seq + 5 - static_cast<std::uint64_t>(10 * uni(rng));
      in.request = ValveRequest{uni(rng) < 0.7 ? 12.0 * (2 * uni(rng) - 1) : wild(rng, 20.0), s,
                                uni(rng) < 0.9 ? t : t + wild(rng, 0.01)};
    }
    if (uni(rng) < 0.05) {
      in.command = ModeCommand{++id, static_cast<CommandKind>(kind(rng)), laws[i % 4], {}};
    }
    in.controller_alive = uni(rng) < 0.98;

    const SupervisorOutput out = sup.step(in);
    ASSERT_TRUE(std::isfinite(out.u_ma)) << "step " << i;
    ASSERT_LE(std::fabs(out.u_ma), limit) << "step " << i;
    ASSERT_EQ(out.ack.has_value(), in.command.has_value()) << "step " << i;
    if (out.ack) {
      ASSERT_EQ(out.ack->request_id, in.command->request_id);
      ASSERT_FALSE(out.ack->reason.empty());
    }
    if (out.mode == Mode::kInit || out.mode == Mode::kStandby || out.mode == Mode::kArmed ||
        out.mode == Mode::kEstop) {
      ASSERT_EQ(out.u_ma, 0.0) << "step " << i << " mode " << to_string(out.mode);
    }
    ASSERT_EQ(out.fault_reason.empty(), !is_latched(out.mode));
  }
  // The random walk visited the modes that command the valve.
  EXPECT_GT(sup.counters().requests_accepted, 0u);
  EXPECT_GT(sup.counters().commands_accepted, 0u);
}

TEST(SupervisorProperty, OutputNeverExceedsTheSaturationDefaultConfig) {
  run_random(config::SupervisorConfig(), 10.0, 1);
}

TEST(SupervisorProperty, OutputNeverExceedsTheSaturationPositionHoldSlewAndHold) {
  config::SupervisorConfig c;
  c.set_safe_state(config::SupervisorConfig::POSITION_HOLD);
  c.mutable_fallback_hold()->set_current_limit_ma(50.0);  // above the valve limit on purpose
  c.mutable_slew_rate()->set_enabled(true);
  c.mutable_miss_policy()->set_escalation(config::MissPolicy::HOLD);
  c.mutable_stroke()->set_braking_current_ma(100.0);
  run_random(c, 3.7, 2);
}

TEST(SupervisorProperty, OutputNeverExceedsTheSaturationLimitersOff) {
  config::SupervisorConfig c;
  c.mutable_stroke()->set_enabled(false);
  c.mutable_pressure()->set_enabled(false);
  c.mutable_request()->set_out_of_range_factor(1e6);
  run_random(c, 10.0, 3);
}

// Forced RUNNING with every request fresh but wild in value: saturation alone
// must hold.
TEST(SupervisorProperty, ForcedRunningWithWildRequests) {
  Supervisor sup(config::SupervisorConfig(), 10.0);
  sup.force_running("narc");
  std::mt19937_64 rng(4);
  for (std::uint64_t k = 0; k < 20000; ++k) {
    SupervisorInput in;
    in.t = static_cast<double>(k) * 0.001;
    plant::SensorSample m;
    m.seq = k;
    m.t = in.t;
    m.p1 = 3e6;
    m.p2 = 3e6;
    in.measurement = m;
    in.request = ValveRequest{wild(rng, 15.0), k, in.t};
    const auto out = sup.step(in);
    ASSERT_TRUE(std::isfinite(out.u_ma));
    ASSERT_LE(std::fabs(out.u_ma), 10.0);
  }
}

}  // namespace
}  // namespace ehs::supervisor
