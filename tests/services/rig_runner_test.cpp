// The launcher's fallback for a final report that never arrived over DDS:
// the statistics lines the service logged.
#include "services/launcher/rig_runner.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace ehs::services {
namespace {

TEST(LoggedTimingLines, TakesTheServicesOwnHopLinesOnly) {
  const std::string path =
      ::testing::TempDir() + "ehs_plant_log_" + std::to_string(::getpid()) + ".log";
  {
    std::ofstream out(path);
    out << "ehs-plant: stepped 4000 samples in 4.001 s after the start-up handshake\n"
        << "ehs-plant: ehs/valve_command @ ehs-plant: 3960 received, 3920 on time\n"
        << "ehs-filter: ehs/sensor_sample @ ehs-filter: 1 received\n"
        << "ehs-plant: ehs/valve_command @ ehs-filter: not this service's hop\n";
  }
  const auto lines = logged_timing_lines(path, "ehs-plant");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "ehs/valve_command @ ehs-plant: 3960 received, 3920 on time");
  std::remove(path.c_str());
  EXPECT_TRUE(logged_timing_lines(path, "ehs-plant").empty()) << "a missing log gives nothing";
}

}  // namespace
}  // namespace ehs::services
