// One typed suite over every law behind the ControlLaw interface (style lesson 2).

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "controller/control_law_factory.h"
#include "controller/control_law_switcher.h"
#include "controller/reference_generator.h"

namespace ehs::control {
namespace {

constexpr double kT = 1e-3;
constexpr double kLimitMa = 10.0;  // the supervisor's default hard limit

class EveryLaw : public ::testing::TestWithParam<ControlLawEntry> {
 protected:
  std::unique_ptr<ControlLaw> make() {
    config::ControllerConfig cfg;
    return make_control_law(GetParam().id, cfg, kLimitMa, kT);
  }
  static FilteredState state(int k) {
    FilteredState f;
    f.t = k * kT;
    f.x1 = 0.001 * std::sin(0.01 * k);
    f.x2 = 0.01 * std::cos(0.01 * k);
    f.p1 = 2.4e6 + 1e5 * std::sin(0.003 * k);
    f.p2 = 3.5e6;
    return f;
  }
};

TEST_P(EveryLaw, IsFoundByItsNameAndId) {
  EXPECT_EQ(find_law(GetParam().name), &law_entry(GetParam().id));
  EXPECT_EQ(find_law_id(static_cast<std::uint32_t>(GetParam().id)), &law_entry(GetParam().id));
  EXPECT_EQ(parse_law(GetParam().name), GetParam().id);
}

TEST_P(EveryLaw, ResetRestoresTheInitialBehaviourExactly) {
  auto law = make();
  ReferenceGenerator ref{config::Reference()};
  std::vector<double> first;
  for (int k = 0; k < 500; ++k) first.push_back(law->update(state(k), ref.at(k * kT), kT).u_ma);
  law->reset();
  for (int k = 0; k < 500; ++k) {
    ASSERT_EQ(law->update(state(k), ref.at(k * kT), kT).u_ma, first[k]) << "sample " << k;
  }
}

// A new plant run (a restarted plant, issue 11 finding 3): the switcher,
// after a run and a switch, starts the new run as ehs-sim starts any run at
// t = 0: every law's outputs and telemetry (NARC's estimates) equal a fresh
// switcher's with the same active law, bit for bit.
TEST_P(EveryLaw, SwitcherStartRunIsTheRunAFreshSwitcherComputes) {
  config::ControllerConfig cfg;
  const LawId other = GetParam().id == LawId::kNarc ? LawId::kPid : LawId::kNarc;
  ControlLawSwitcher used(cfg, kLimitMa, kT, other);
  ReferenceGenerator ref{config::Reference()};
  double u = 0.0;
  for (int k = 0; k < 700; ++k) {
    if (k == 300) used.switch_to(GetParam().id, state(k), ref.at(k * kT), u, true);
    u = used.update(state(k), ref.at(k * kT), kT).u_ma;
  }
  used.start_run();
  EXPECT_EQ(used.active(), GetParam().id);  // the active law stays
  ControlLawSwitcher fresh(cfg, kLimitMa, kT, GetParam().id);
  for (int k = 0; k < 500; ++k) {
    const ControlOutput a = used.update(state(k), ref.at(k * kT), kT);
    const ControlOutput b = fresh.update(state(k), ref.at(k * kT), kT);
    ASSERT_EQ(a.u_ma, b.u_ma) << "sample " << k;
    ASSERT_EQ(a.telemetry.theta, b.telemetry.theta) << "sample " << k;
  }
}

TEST_P(EveryLaw, OutputIsFiniteAndWithinTheLimit) {
  auto law = make();
  ReferenceGenerator ref{config::Reference()};
  for (int k = 0; k < 2000; ++k) {
    const auto out = law->update(state(k), ref.at(k * kT), kT);
    ASSERT_TRUE(std::isfinite(out.u_ma));
    ASSERT_LE(std::abs(out.u_ma), kLimitMa);
  }
}

INSTANTIATE_TEST_SUITE_P(Laws, EveryLaw, ::testing::ValuesIn(control_laws()),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(ControlLawRegistry, RowsAreInIdOrderWithDistinctNames) {
  // The switcher indexes its laws by id; the wire carries the id.
  const auto& laws = control_laws();
  for (std::size_t i = 0; i < laws.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(laws[i].id), i);
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(laws[i].name, laws[j].name);
  }
  EXPECT_EQ(known_law_names(), "pid, drc, narc");
  EXPECT_EQ(find_law("NARC"), nullptr);
  EXPECT_EQ(find_law(""), nullptr);
  EXPECT_EQ(find_law_id(static_cast<std::uint32_t>(laws.size())), nullptr);
}

TEST(ControlLawRegistry, UnknownNameIsRejectedWithTheKnownOnes) {
  try {
    parse_law("lqr");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'lqr'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("pid, drc, narc"), std::string::npos);
  }
}

}  // namespace
}  // namespace ehs::control
