// Pinning a service to CPUs (services/app/cpu_affinity.h). Each case runs on
// a thread of its own: affinity is per thread, the test runner stays free.

#include "services/app/cpu_affinity.h"

#include <sched.h>

#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fresh_thread.h"

namespace ehs::services {
namespace {

using testing_support::on_fresh_thread;

std::vector<std::uint32_t> cpus_of_this_thread() {
  cpu_set_t set;
  CPU_ZERO(&set);
  sched_getaffinity(0, sizeof set, &set);
  std::vector<std::uint32_t> cpus;
  for (std::uint32_t c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  }
  return cpus;
}

config::RigConfig pinning(const std::string& service, std::vector<std::uint32_t> cpus) {
  config::RigConfig rig;
  config::CpuAffinity* a = rig.add_cpu_affinity();
  a->set_service(service);
  for (const auto c : cpus) a->add_cpus(c);
  return rig;
}


TEST(CpuAffinity, CpuListText) {
  EXPECT_EQ(cpu_list_text({}), "");
  EXPECT_EQ(cpu_list_text({0}), "0");
  EXPECT_EQ(cpu_list_text({0, 1}), "0-1");
  EXPECT_EQ(cpu_list_text({0, 1, 2, 5, 7, 8}), "0-2,5,7-8");
}

TEST(CpuAffinity, PinsTheNamedServiceAndThreadsItCreatesLater) {
  const std::vector<std::uint32_t> mine = cpus_of_this_thread();
  ASSERT_FALSE(mine.empty());
  const std::uint32_t last = mine.back();
  on_fresh_thread([&] {
    EXPECT_EQ(apply_cpu_affinity(pinning("ehs-plant", {last}), "ehs-plant"), "");
    EXPECT_EQ(cpus_of_this_thread(), std::vector<std::uint32_t>{last});
    std::vector<std::uint32_t> child;
    std::thread([&child] { child = cpus_of_this_thread(); }).join();
    EXPECT_EQ(child, std::vector<std::uint32_t>{last});
  });
  EXPECT_EQ(cpus_of_this_thread(), mine);
}

TEST(CpuAffinity, OtherServicesAndAnEmptyConfigChangeNothing) {
  const std::vector<std::uint32_t> mine = cpus_of_this_thread();
  on_fresh_thread([&] {
    EXPECT_EQ(apply_cpu_affinity(config::RigConfig{}, "ehs-plant"), "");
    EXPECT_EQ(apply_cpu_affinity(pinning("ehs-filter", {mine.front()}), "ehs-plant"), "");
    EXPECT_EQ(cpus_of_this_thread(), mine);
  });
}

TEST(CpuAffinity, AnUnavailableCpuIsRefusedNamingItAndChangesNothing) {
  const std::vector<std::uint32_t> mine = cpus_of_this_thread();
  on_fresh_thread([&] {
    const config::RigConfig rig = pinning("ehs-filter", {mine.front(), 1023});
    const std::string error = apply_cpu_affinity(rig, "ehs-filter");
    EXPECT_NE(error.find("cpu_affinity of ehs-filter: CPU 1023 is not available"), std::string::npos)
        << error;
    EXPECT_NE(error.find("(available: " + cpu_list_text(mine) + ")"), std::string::npos) << error;
    EXPECT_EQ(cpus_of_this_thread(), mine);
    EXPECT_EQ(unavailable_affinity_cpu(rig), error);
    EXPECT_EQ(unavailable_affinity_cpu(pinning("ehs-filter", {mine.front()})), "");
  });
}

}  // namespace
}  // namespace ehs::services
