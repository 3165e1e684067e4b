// The steady supervisor step (RUNNING, fresh valid requests, no command)
// allocates nothing, and the output it reuses from step to step always
// carries the current state's strings (they are copied only when a row fires).
//
// Its own executable: it replaces the global operator new to count calls.

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <random>

#include "supervisor/supervisor.h"

namespace {
bool g_counting = false;
std::size_t g_allocations = 0;
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace ehs::supervisor {
namespace {

constexpr double kT = 1e-3;
constexpr double kLimit = 10.0;

SupervisorInput running_input(std::uint64_t k) {
  SupervisorInput in;
  in.t = static_cast<double>(k) * kT;
  plant::SensorSample m;
  m.seq = k;
  m.t = in.t;
  m.p1 = 3e6;
  m.p2 = 4e6;
  m.x1 = 0.01 * std::sin(static_cast<double>(k) * 1e-3);
  in.measurement = m;
  in.request = ValveRequest{2.0 * std::sin(static_cast<double>(k) * 1e-2), k, in.t};
  return in;
}

TEST(SupervisorSteadyStep, RunningWithFreshRequestsAllocatesNothing) {
  Supervisor sup(config::SupervisorConfig(), kLimit);
  sup.force_running("narc");
  // The first step copies the strings set by force_running.
  EXPECT_EQ(sup.step(running_input(0)).mode_reason, sup.state().mode_reason);
  std::size_t allocations = 0;
  double u_sum = 0.0;
  for (std::uint64_t k = 1; k < 2000; ++k) {
    const SupervisorInput in = running_input(k);
    g_allocations = 0;
    g_counting = true;
    const SupervisorOutput& out = sup.step(in);
    g_counting = false;
    allocations += g_allocations;
    ASSERT_EQ(out.mode, Mode::kRunning);
    ASSERT_EQ(out.source, CommandSource::kRequest);
    u_sum += out.u_ma;
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(sup.counters().requests_accepted, 2000u);
  EXPECT_NE(u_sum, 0.0);
}

// A random walk through the modes: after every step the reused output holds
// exactly the strings of the state, and nothing of a previous step leaks in.
TEST(SupervisorSteadyStep, ReusedOutputAlwaysMatchesTheState) {
  Supervisor sup(config::SupervisorConfig(), kLimit);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::uniform_int_distribution<int> kind(0, kCommandKindCount - 1);
  const char* laws[] = {"pid", "drc", "narc", "bogus"};
  std::uint64_t id = 0;
  int transitions = 0;
  Mode previous = sup.mode();
  for (std::uint64_t k = 0; k < 20000; ++k) {
    SupervisorInput in;
    in.t = static_cast<double>(k) * kT;
    if (uni(rng) < 0.97) in.measurement = running_input(k).measurement;
    if (uni(rng) < 0.9) in.request = running_input(k).request;
    if (uni(rng) < 0.02) {
      in.command = ModeCommand{++id, static_cast<CommandKind>(kind(rng)), laws[k % 4], {}};
    }
    in.controller_alive = uni(rng) < 0.999;
    const SupervisorOutput& out = sup.step(in);
    const MachineState& s = sup.state();
    ASSERT_EQ(out.mode, s.mode) << "step " << k;
    ASSERT_EQ(out.active_law, s.active_law) << "step " << k;
    ASSERT_EQ(out.mode_reason, s.mode_reason) << "step " << k;
    ASSERT_EQ(out.fault_reason, s.latched ? s.latched->detail : std::string()) << "step " << k;
    ASSERT_EQ(out.ack.has_value(), in.command.has_value()) << "step " << k;
    if (!in.request) {
      ASSERT_FALSE(out.request_rejected.has_value()) << "step " << k;
    }
    if (out.mode != Mode::kRunning) {
      ASSERT_EQ(out.requested_u_ma, 0.0) << "step " << k;
    }
    transitions += out.mode != previous ? 1 : 0;
    previous = out.mode;
  }
  EXPECT_GT(transitions, 20);
}

}  // namespace
}  // namespace ehs::supervisor
