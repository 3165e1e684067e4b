// LoadForce: fL(t) = constant + steps + sines (config LoadProfile).

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "plant_sim/load_force.h"

namespace ehs::plant {
namespace {

constexpr double kPi = 3.141592653589793;

TEST(LoadForce, EmptyProfileIsZero) {
  const LoadForce f{config::LoadProfile()};
  EXPECT_EQ(f.at(0.0), 0.0);
  EXPECT_EQ(f.at(12.3), 0.0);
  EXPECT_EQ(f.next_step_after(0.0), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(f.has_sines());
}

TEST(LoadForce, DefaultStepIsThePapersSuddenLoad) {
  config::LoadProfile p;
  p.add_step();  // 5 kN at 10 s
  const LoadForce f(p);
  EXPECT_EQ(f.at(9.999), 0.0);
  EXPECT_EQ(f.at(10.0), 5000.0);  // a step counts from its time on
  EXPECT_EQ(f.at(15.0), 5000.0);
}

TEST(LoadForce, SumsConstantStepsAndSines) {
  config::LoadProfile p;
  p.set_constant_n(100.0);
  auto* late = p.add_step();  // listed out of order on purpose
  late->set_time_s(2.0);
  late->set_force_n(-200.0);
  auto* early = p.add_step();
  early->set_time_s(1.0);
  early->set_force_n(500.0);
  auto* s1 = p.add_sine();
  s1->set_amplitude_n(50.0);
  s1->set_frequency_hz(1.0);
  auto* s2 = p.add_sine();
  s2->set_amplitude_n(20.0);
  s2->set_frequency_hz(5.0);
  s2->set_phase_rad(kPi / 2);
  const LoadForce f(p);
  for (double t : {0.0, 0.3, 1.0, 1.7, 2.0, 3.25}) {
    double expected = 100.0 + 50.0 * std::sin(2 * kPi * t) + 20.0 * std::cos(2 * kPi * 5 * t);
    if (t >= 1.0) expected += 500.0;
    if (t >= 2.0) expected -= 200.0;
    EXPECT_NEAR(f.at(t), expected, 1e-9) << "t = " << t;
    EXPECT_NEAR(f.steps_at(t) + f.smooth_at(t), f.at(t), 1e-12);
  }
  EXPECT_EQ(f.next_step_after(0.0), 1.0);
  EXPECT_EQ(f.next_step_after(1.0), 2.0);  // strictly after
  EXPECT_EQ(f.next_step_after(2.5), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(f.has_sines());
}

}  // namespace
}  // namespace ehs::plant
