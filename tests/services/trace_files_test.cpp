// The run traces of ehs-plant and ehs-controller: the background writer that
// keeps formatting out of the loop, and the files read back bit for bit.

#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "services/app/background_row_writer.h"
#include "services/app/trace_files.h"

namespace ehs::services {
namespace {

using std::chrono::milliseconds;

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/" + name + "." + std::to_string(getpid()) + ".csv";
}

TEST(BackgroundRowWriter, HandsEveryRowToTheSinkInOrder) {
  std::vector<int> seen;
  BackgroundRowWriter<int> w(16, milliseconds(1), [&seen](const int& r) { seen.push_back(r); });
  // Many times the ring's size, in bursts that fit: the ring wraps around.
  for (int i = 0; i < 5000; ++i) {
    while (static_cast<std::size_t>(i) - w.written() >= 16) std::this_thread::sleep_for(milliseconds(1));
    ASSERT_TRUE(w.push(i)) << "row " << i;
  }
  w.finish();
  EXPECT_EQ(w.dropped(), 0u);
  ASSERT_EQ(seen.size(), 5000u);
  for (int i = 0; i < 5000; ++i) ASSERT_EQ(seen[static_cast<std::size_t>(i)], i);
}

TEST(BackgroundRowWriter, AFullRingDropsAndFinishSaysHowMany) {
  std::atomic<bool> in_sink{false}, release{false};
  std::vector<int> seen;
  BackgroundRowWriter<int> w(4, milliseconds(1), [&](const int& r) {
    in_sink = true;
    while (!release) std::this_thread::sleep_for(milliseconds(1));
    seen.push_back(r);
  });
  ASSERT_TRUE(w.push(0));
  while (!in_sink) std::this_thread::sleep_for(milliseconds(1));
  // Row 0 is still in the ring while the sink holds it: three more fit.
  EXPECT_TRUE(w.push(1));
  EXPECT_TRUE(w.push(2));
  EXPECT_TRUE(w.push(3));
  EXPECT_FALSE(w.push(4));
  EXPECT_EQ(w.dropped(), 1u);
  release = true;
  try {
    w.finish();
    FAIL() << "finish() must report the dropped row";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("1 trace rows dropped"), std::string::npos) << e.what();
  }
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3}));
}

TEST(BackgroundRowWriter, WriterRunsAtNormalPriorityUnderARealTimeLoop) {
  sched_param fifo{};
  fifo.sched_priority = 1;
  if (sched_setscheduler(0, SCHED_FIFO, &fifo) != 0) GTEST_SKIP() << "SCHED_FIFO needs CAP_SYS_NICE";
  std::atomic<int> policy{-1};
  {
    BackgroundRowWriter<int> w(4, milliseconds(1), [&policy](const int&) { policy = sched_getscheduler(0); });
    w.push(1);
    w.finish();
  }
  sched_param normal{};
  sched_setscheduler(0, SCHED_OTHER, &normal);
  EXPECT_EQ(policy.load(), SCHED_OTHER);
}

TEST(QueuedTraceFile, PlantTraceReadsBackBitForBit) {
  const std::string path = temp_path("plant_trace");
  std::vector<PlantTraceRow> rows;
  for (std::uint64_t k = 0; k < 3000; ++k) {
    PlantTraceRow r;
    r.k = k;
    r.t = 0.001 * static_cast<double>(k);
    r.truth.x1 = std::sin(r.t) / 3.0;  // not exactly representable in decimal
    r.truth.x2 = -1e-300 * static_cast<double>(k);
    r.truth.p1 = 1.2345678901234567e7;
    r.truth.p2 = std::nextafter(3e6, 4e6);
    r.truth.spool_ma = -0.1;
    r.truth.spool_rate_ma_per_s = std::numeric_limits<double>::min();
    r.load_force_n = 1.0 / 7.0;
    r.true_xb3 = -2.5;
    r.sensor.seq = k;
    r.sensor.t = r.t;
    r.sensor.x1 = r.truth.x1 + 1e-9;
    r.sensor.x2 = 0.0;
    r.sensor.p1 = 1.0e7 / 3.0;
    r.sensor.p2 = 2.0e6;
    r.u_applied_ma = std::cos(r.t);
    r.source = static_cast<std::uint32_t>(k % 2);
    r.fresh = k % 3 != 0;
    r.published = k % 5 != 0;
    rows.push_back(r);
  }
  {
    QueuedPlantTrace trace(path);
    for (const PlantTraceRow& r : rows) trace.append(r);
    trace.close();
  }
  const std::vector<PlantTraceRow> back = read_plant_trace(path);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const PlantTraceRow& a = rows[i];
    const PlantTraceRow& b = back[i];
    ASSERT_EQ(b.k, a.k);
    ASSERT_EQ(b.t, a.t);
    ASSERT_EQ(b.truth.x1, a.truth.x1);
    ASSERT_EQ(b.truth.x2, a.truth.x2);
    ASSERT_EQ(b.truth.p2, a.truth.p2);
    ASSERT_EQ(b.truth.spool_rate_ma_per_s, a.truth.spool_rate_ma_per_s);
    ASSERT_EQ(b.load_force_n, a.load_force_n);
    ASSERT_EQ(b.sensor.x1, a.sensor.x1);
    ASSERT_EQ(b.sensor.p1, a.sensor.p1);
    ASSERT_EQ(b.u_applied_ma, a.u_applied_ma);
    ASSERT_EQ(b.source, a.source);
    ASSERT_EQ(b.fresh, a.fresh);
    ASSERT_EQ(b.published, a.published);
  }
  std::remove(path.c_str());
}

TEST(QueuedTraceFile, UnwritablePathIsRefusedNamingIt) {
  const std::string path = "/nonexistent-dir/controller.csv";
  try {
    QueuedControllerTrace trace(path);
    FAIL() << "opening " << path << " must fail";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(QueuedTraceFile, TruncatedTraceIsRefusedNamingFileAndLine) {
  const std::string path = temp_path("controller_trace");
  {
    QueuedControllerTrace trace(path);
    ControllerTraceRow r{};
    trace.append(r);
    trace.append(r);
    trace.close();
  }
  // Cut the last line in half, as a crash mid-write would.
  std::FILE* f = std::fopen(path.c_str(), "r+");
  ASSERT_NE(f, nullptr);
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  std::fclose(f);
  ASSERT_EQ(truncate(path.c_str(), size - 20), 0);
  try {
    read_controller_trace(path);
    FAIL() << "a truncated row must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace ehs::services
