// The PM QoS request: what it writes, and that a refusal is reported, not thrown.
#include "services/app/cpu_wakeup_latency.h"

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace ehs::services {
namespace {

TEST(CpuWakeupLatencyRequest, NegativeAsksForNothing) {
  const CpuWakeupLatencyRequest r(-1, "/nonexistent/cpu_dma_latency");
  EXPECT_FALSE(r.held());
  EXPECT_TRUE(r.error().empty()) << r.error();
}

TEST(CpuWakeupLatencyRequest, WritesTheBinary32BitValueTheDeviceTakes) {
  const std::string device = (std::filesystem::temp_directory_path() /
                              ("ehs_cpu_dma_latency_" + std::to_string(::getpid())))
                                 .string();
  std::ofstream(device).close();
  {
    const CpuWakeupLatencyRequest r(25, device);
    EXPECT_TRUE(r.held()) << r.error();
  }
  std::ifstream in(device, std::ios::binary);
  std::int32_t value = -1;
  in.read(reinterpret_cast<char*>(&value), sizeof value);
  ASSERT_EQ(in.gcount(), static_cast<std::streamsize>(sizeof value));
  EXPECT_EQ(value, 25);
  std::filesystem::remove(device);
}

TEST(CpuWakeupLatencyRequest, ARefusalNamesTheDeviceAndHoldsNothing) {
  const CpuWakeupLatencyRequest r(0, "/nonexistent/cpu_dma_latency");
  EXPECT_FALSE(r.held());
  EXPECT_NE(r.error().find("cannot open /nonexistent/cpu_dma_latency"), std::string::npos)
      << r.error();
}

}  // namespace
}  // namespace ehs::services
