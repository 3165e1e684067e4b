// `ehs-rig table1 --record-dir` (labels integration and slow, DDS domains
// 213-214): 18 recordings of the rig and the figures, in one go.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "integration_helpers.h"
#include "recording/run_recording.h"

namespace ehs::services {
namespace {

namespace ts = testing_support;

// The PNG signature and the IHDR width x height (big endian at bytes 16..23).
void expect_png(const std::string& path, std::uint32_t width, std::uint32_t height) {
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path << " is missing";
  unsigned char b[24] = {};
  in.read(reinterpret_cast<char*>(b), sizeof b);
  ASSERT_EQ(in.gcount(), 24) << path;
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (int i = 0; i < 8; ++i) ASSERT_EQ(b[i], sig[i]) << path << " is not a PNG";
  auto be32 = [&b](int at) {
    return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
           (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
  };
  EXPECT_EQ(be32(16), width) << path;
  EXPECT_EQ(be32(20), height) << path;
}

TEST(RecorderTable1, RecordDirHoldsEighteenRigRecordingsAndTheFigures) {
  const ts::ScopedDir tmp;
  const std::string dir = tmp.path + "/table1";
  // Two rigs, a recorder each and the plots share two cores with whatever
  // else runs: a start-up timeout with room for a slow start.
  const std::string rig = tmp.path + "/rig.pbtxt";
  ts::write_text(rig, "clock: LOCKSTEP\ntransport: SHARED_MEMORY\ntiming { startup_timeout_s: 60 }\n");
  const ts::Output out = ts::run({ts::bin("ehs-rig"), "table1", "--record-dir", dir, "--duration",
                                  "2", "--rig", rig, "--domain", "213", "--parallel", "2"},
                                 tmp.path + "/table1.log", 600);
  ASSERT_EQ(out.exit_code, 0) << out.text;
  int recordings = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".mcap") continue;
    ++recordings;
    const recording::Recording r = recording::read_recording(e.path().string());
    EXPECT_TRUE(r.warning.empty()) << r.warning;
    EXPECT_EQ(r.info.source, recording::kSourceRig) << e.path();
    ASSERT_TRUE(r.scenario) << e.path();
    EXPECT_EQ(r.scenario->duration_s(), 2.0) << e.path();
    // 2000 samples x 4 loop topics, less what a recorder starved of CPU beside
    // two rigs drops from the best-effort loop topics (up to ~12 % seen).
    EXPECT_GT(r.file.messages.size(), 4000u) << e.path();
  }
  EXPECT_EQ(recordings, 18);
  EXPECT_TRUE(std::filesystem::exists(dir + "/condition2_sudden_load_pid_noise.mcap"));
  constexpr std::uint32_t kW = 1200, kH = 800;  // the default figure size
  for (const char* cond : {"condition1_nominal", "condition2_sudden_load",
                           "condition3_variation_load"}) {
    for (const std::string noise : {"", "_noise"}) {
      const std::string stem = dir + "/" + cond + noise;
      expect_png(stem + "_compare.png", kW, kH);
      for (const char* fig : {"tracking.png", "estimates.png", "disturbance.png", "latency.png"}) {
        expect_png(stem + "_narc/" + fig, kW, kH);
      }
    }
  }
}

}  // namespace
}  // namespace ehs::services
