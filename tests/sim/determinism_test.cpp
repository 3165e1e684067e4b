// Same configuration and seed give bit-identical traces; another seed differs.

#include <sstream>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "sim/closed_loop.h"
#include "sim/trace_writer.h"

namespace ehs::sim {
namespace {

std::string trace(const config::Scenario& s, const char* law) {
  std::ostringstream out;
  TraceWriter w(out);
  RunOptions o;
  o.on_sample = [&w](const LoopSample& x) { w.write(x); };
  run_closed_loop(s, law, o);
  return out.str();
}

TEST(Determinism, SameSeedSameTraceOtherSeedOtherTrace) {
  config::Scenario s = config::load_scenario("condition3_variation_load.pbtxt");
  s.set_duration_s(2.0);
  s.mutable_sensor()->set_noise_enabled(true);
  for (const char* law : {"pid", "drc", "narc"}) {
    const std::string a = trace(s, law);
    EXPECT_EQ(a, trace(s, law)) << law;
    config::Scenario other = s;
    other.mutable_sensor()->set_seed(s.sensor().seed() + 1);
    EXPECT_NE(a, trace(other, law)) << law;
  }
}

}  // namespace
}  // namespace ehs::sim
