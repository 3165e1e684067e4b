// Issue 11, finding 2, through the nodes' real code on the in-memory bus: the
// paired writer of each loop topic (the in-memory twin's writer is the paired
// one) sends one sample with seq = 2^62. In lockstep the consumer rejects and
// counts it, the plant's re-send after lockstep_resend_s carries the loop on,
// and the run is ehs-sim's bit for bit. Before the sequence guard, 2^62
// became the newest and every later sample was stale: the loop froze.
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "services/nodes/controller_node.h"
#include "services/nodes/filter_node.h"
#include "services/nodes/loop_settings.h"
#include "services/nodes/plant_node.h"
#include "services/nodes/supervisor_node.h"
#include "services/pubsub/in_memory_bus.h"
#include "services/topics/topic_names.h"
#include "sim/closed_loop.h"
#include "node_test_support.h"

namespace ehs::services {
namespace {

constexpr std::uint64_t kWild = 1ull << 62;
constexpr std::uint64_t kWildAt = 300;  // the sample whose first delivery goes wild

config::Scenario scenario() { return testing_support::stable_condition1(1.0); }

// The four nodes on one bus. Each subscriber of `wild_topic` gets its first
// copy of sample kWildAt with seq 2^62 (same stamp otherwise); re-sends are true.
struct WildRig : testing_support::LoopNodes {
  WildRig(const config::Scenario& s, std::string topic)
      : LoopNodes(s, config::RigConfig(), "narc"), wild_topic(std::move(topic)) {
    bus.subscribe<msg::SensorSample>(topics::kSensorSample,
                                     [this](const msg::SensorSample& m, std::int64_t now) {
                                       filter.on_sensor(wild(m, topics::kSensorSample, 0), now);
                                     });
    bus.subscribe<msg::SensorSample>(topics::kSensorSample,
                                     [this](const msg::SensorSample& m, std::int64_t now) {
                                       supervisor.on_sensor(wild(m, topics::kSensorSample, 1), now);
                                     });
    bus.subscribe<msg::FilteredState>(
        topics::kFilteredState, [this](const msg::FilteredState& m, std::int64_t now) {
          controller.on_filtered(wild(m, topics::kFilteredState, 0), now);
        });
    bus.subscribe<msg::FilteredState>(
        topics::kFilteredState, [this](const msg::FilteredState& m, std::int64_t now) {
          supervisor.on_filtered(wild(m, topics::kFilteredState, 1), now);
        });
    bus.subscribe<msg::ValveRequest>(topics::kValveRequest,
                                     [this](const msg::ValveRequest& m, std::int64_t now) {
                                       supervisor.on_request(wild(m, topics::kValveRequest, 0), now);
                                     });
    bus.subscribe<msg::ValveCommand>(topics::kValveCommand,
                                     [this](const msg::ValveCommand& m, std::int64_t now) {
                                       plant.on_command(wild(m, topics::kValveCommand, 0), now);
                                     });
  }

  template <class M>
  M wild(M m, const char* topic, int subscriber) {
    if (topic == wild_topic && m.stamp().seq() == kWildAt &&
        gone_wild.insert(subscriber).second) {
      m.stamp().seq(kWild);
    }
    return m;
  }

  // Lockstep to the end, with the plant's re-send when the loop waits; a
  // wedged loop (re-sends answered by stale verdicts forever) ends at the cap.
  void run() {
    constexpr long kMaxDeliveries = 200'000;  // a whole run takes about 10 000
    std::int64_t now = 0;
    plant.start(now);
    long delivered = 0;
    for (int idle = 0; !plant.finished() && idle < 1000 && delivered < kMaxDeliveries; ++delivered) {
      if (bus.pump(1) == 0) {
        ++idle;
        now += settings.resend_ns;
        bus.set_now(now);
        plant.poll(now);
        supervisor.poll(now);
      } else {
        idle = 0;
      }
    }
  }

  std::string wild_topic;
  std::set<int> gone_wild;
};

void expect_sim_result(WildRig& rig, const config::Scenario& s) {
  std::vector<run::LoopSample> want;
  sim::RunOptions options;
  options.on_sample = [&want](const run::LoopSample& x) { want.push_back(x); };
  sim::run_closed_loop(s, "narc", options);
  const std::vector<PlantTraceRow> got = rig.plant.take_trace();
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    ASSERT_EQ(got[k].truth.x1, want[k].truth.x1) << k;
    ASSERT_EQ(got[k].u_applied_ma, want[k].u_applied_ma) << k;
  }
}

class PairedWriterWildSequence : public ::testing::TestWithParam<const char*> {};

TEST_P(PairedWriterWildSequence, IsRejectedCountedAndTheLockstepRunStaysEhsSims) {
  const config::Scenario s = scenario();
  WildRig rig(s, GetParam());
  rig.run();
  ASSERT_TRUE(rig.plant.finished()) << "the loop froze at sample " << rig.plant.current_sample();
  EXPECT_FALSE(rig.supervisor.safe_state()) << rig.supervisor.fault_reason();
  ASSERT_FALSE(rig.gone_wild.empty());
  const std::string topic = GetParam();
  std::uint64_t rejected = 0;
  if (topic == topics::kSensorSample) {
    rejected = rig.filter.stats(0, true).out_of_sequence();
    EXPECT_EQ(rig.supervisor.sensor_stats(0, true).out_of_sequence(), 1u);
  } else if (topic == topics::kFilteredState) {
    rejected = rig.controller.stats(0, true).out_of_sequence();
  } else if (topic == topics::kValveRequest) {
    rejected = rig.supervisor.request_stats(0, true).out_of_sequence();
  } else {
    rejected = rig.plant.stats(0, true).out_of_sequence();
  }
  EXPECT_EQ(rejected, 1u);
  expect_sim_result(rig, s);
}

INSTANTIATE_TEST_SUITE_P(EachLoopTopic, PairedWriterWildSequence,
                         ::testing::Values(topics::kSensorSample, topics::kFilteredState,
                                           topics::kValveRequest, topics::kValveCommand));

}  // namespace
}  // namespace ehs::services
