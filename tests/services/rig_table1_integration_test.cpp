// `ehs-rig table1` (label integration, DDS domains 166-169): rigs side by
// side on their own domains give ehs-sim's table, and a run that fails names
// itself and stops the table.

#include <string>

#include <gtest/gtest.h>

#include "integration_helpers.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Four rigs at once (domains 166-169), 1 s per case: the printed table is
// ehs-sim's, byte for byte.
TEST(RigTable1, FourRigsAtOnceGiveTheTableOfEhsSim) {
  const ts::ScopedDir tmp;
  const std::string rig_out = tmp.path + "/rig.txt", sim_out = tmp.path + "/sim.txt";
  const ts::Output rig = ts::run({"/bin/sh", "-c",
                                  ts::bin("ehs-rig") + " table1 --duration 1 --parallel 4 "
                                                       "--domain 166 > " + rig_out},
                                 tmp.path + "/rig.log", 300);
  ASSERT_EQ(rig.exit_code, 0) << rig.text;
  const ts::Output sim = ts::run(
      {"/bin/sh", "-c", std::string(EHS_SIM_BIN) + " table1 --duration 1 > " + sim_out},
      tmp.path + "/sim.log", 120);
  ASSERT_EQ(sim.exit_code, 0) << sim.text;
  const std::string a = ts::read_text(rig_out), b = ts::read_text(sim_out);
  EXPECT_NE(a.find("paper M / mu / phi"), std::string::npos) << a;
  EXPECT_EQ(a, b);
}

// Every run given 1 ms: the first one fails, names its case and its files,
// and no other case starts after it (one rig at a time).
TEST(RigTable1, AFailedRunNamesItselfAndStopsTheTable) {
  const ts::ScopedDir tmp;
  const ts::Output o = ts::run({ts::bin("ehs-rig"), "table1", "--duration", "1", "--parallel",
                                "1", "--domain", "166", "--timeout", "0.001"},
                               tmp.path + "/rig.log", 120);
  EXPECT_EQ(o.exit_code, 1) << o.text;
  EXPECT_NE(o.text.find("ehs-rig: condition1_nominal pid failed: the run did not finish within"),
            std::string::npos)
      << o.text;
  EXPECT_NE(o.text.find("(files kept in "), std::string::npos) << o.text;
  EXPECT_EQ(count(o.text, " failed: "), 1u) << o.text;
  EXPECT_EQ(o.text.find("paper M / mu / phi"), std::string::npos) << "no table:\n" << o.text;
}

}  // namespace
}  // namespace ehs::services
