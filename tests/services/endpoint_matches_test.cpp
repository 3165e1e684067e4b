#include "services/pubsub/endpoint_matches.h"

#include <gtest/gtest.h>

namespace ehs::services {
namespace {

using Side = EndpointMatches::Side;

TEST(EndpointMatches, NoEndpointsSaysSo) { EXPECT_EQ(EndpointMatches().describe(), "no endpoints"); }

TEST(EndpointMatches, WritersFirstThenReadersEachWithItsCurrentCount) {
  EndpointMatches m;
  m.matched(Side::kReader, "ehs/valve_command", 0);
  m.matched(Side::kWriter, "ehs/sensor_sample", 0);
  m.matched(Side::kWriter, "ehs/sensor_sample", 2);
  m.matched(Side::kReader, "ehs/valve_command", 1);
  m.matched(Side::kReader, "ehs/mode_command", 0);
  EXPECT_EQ(m.describe(),
            "writer ehs/sensor_sample: 2 reader(s); reader ehs/mode_command: 0 writer(s); "
            "reader ehs/valve_command: 1 writer(s)");
}

TEST(EndpointMatches, AnUnmatchedEndpointDropsBackToZero) {
  EndpointMatches m;
  m.matched(Side::kReader, "ehs/filtered_state", 1);
  m.matched(Side::kReader, "ehs/filtered_state", 0);
  EXPECT_EQ(m.describe(), "reader ehs/filtered_state: 0 writer(s)");
}

}  // namespace
}  // namespace ehs::services
