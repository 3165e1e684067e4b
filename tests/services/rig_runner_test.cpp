// ehs-rig's join of the plant's and the controller's run records into
// ehs-sim's per-sample record (services/launcher/run_records.h).
#include "services/launcher/handshake_retry.h"
#include "services/launcher/run_records.h"
#include "services/launcher/domain_pool.h"

#include <memory>

#include <gtest/gtest.h>

#include "controller/reference_generator.h"
#include "node_test_support.h"

namespace ehs::services {
namespace {

TEST(RunRecords, EveryPlantSampleOnceWithTheControllersRowOrTheScenariosReference) {
  const config::Scenario s = testing_support::stable_condition1(1.0);
  std::vector<PlantTraceRow> plant(3);
  for (std::size_t k = 0; k < plant.size(); ++k) {
    plant[k].k = k;
    plant[k].t = 0.001 * static_cast<double>(k);
    plant[k].u_applied_ma = 1.0 + static_cast<double>(k);
  }
  std::vector<ControllerTraceRow> ctrl(2);
  ctrl[0].k = 0;
  ctrl[0].output.u_ma = 7.0;
  ctrl[0].reference.xd = 0.125;
  ctrl[1].k = 2;  // sample 1 never reached the controller
  ctrl[1].output.u_ma = 9.0;
  const std::vector<run::LoopSample> joined = join_records(s, plant, ctrl);
  ASSERT_EQ(joined.size(), 3u);
  EXPECT_EQ(joined[0].control.u_ma, 7.0);
  EXPECT_EQ(joined[0].reference.xd, 0.125);
  EXPECT_EQ(joined[2].control.u_ma, 9.0);
  EXPECT_EQ(joined[1].u_applied_ma, 2.0);
  const control::ReferenceGenerator reference(s.reference());
  EXPECT_EQ(joined[1].reference.xd, reference.at(plant[1].t).xd);
  EXPECT_EQ(joined[1].control.u_ma, 0.0);
}

}  // namespace
}  // namespace ehs::services

namespace ehs::services {
namespace {

RigRunResult result_with_wall_time(double s) {
  RigRunResult r;
  r.wall_time_s = s;
  return r;
}

TEST(RetryStalledHandshakes, AStalledStartIsStartedAgainAndTheNextResultReturned) {
  int starts = 0;
  const RigRunResult r = retry_stalled_handshakes(3, [&] {
    if (++starts == 1) throw HandshakeStalled("ehs-filter exited with status 6");
    return result_with_wall_time(4.5);
  });
  EXPECT_EQ(starts, 2);
  EXPECT_EQ(r.wall_time_s, 4.5);
}

TEST(RetryStalledHandshakes, TheLastStalledStartFailsTheRunNamingTheNumberOfStarts) {
  int starts = 0;
  try {
    retry_stalled_handshakes(2, [&]() -> RigRunResult {
      ++starts;
      throw HandshakeStalled("ehs-plant exited with status 6");
    });
    FAIL() << "no RigFailure";
  } catch (const HandshakeStalled&) {
    FAIL() << "the last stall must come back as a plain RigFailure";
  } catch (const RigFailure& e) {
    EXPECT_EQ(starts, 2);
    EXPECT_NE(std::string(e.what()).find("ehs-plant exited with status 6"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("never finished in 2 start(s)"), std::string::npos);
  }
}

TEST(RetryStalledHandshakes, AnyOtherFailureIsNotRetried) {
  int starts = 0;
  EXPECT_THROW(retry_stalled_handshakes(3,
                                        [&]() -> RigRunResult {
                                          ++starts;
                                          throw RigFailure("ehs-plant exited with status 3");
                                        }),
               RigFailure);
  EXPECT_EQ(starts, 1);
}

// table1's rigs side by side: a domain is held by one rig until it ends,
// whatever order the rigs end in.
TEST(DomainPool, ADomainGoesToOneRigAtATimeWhateverOrderTheyEnd) {
  DomainPool pool(231, 3, 232);
  auto a = std::make_unique<DomainPool::Lease>(pool, pool.take());
  auto b = std::make_unique<DomainPool::Lease>(pool, pool.take());
  auto c = std::make_unique<DomainPool::Lease>(pool, pool.take());
  EXPECT_EQ(a->domain(), 231u);
  EXPECT_EQ(b->domain(), 232u);
  EXPECT_EQ(c->domain(), 0u) << "past the highest domain id it wraps to 0";
  b.reset();  // the second rig ends first
  const DomainPool::Lease d(pool, pool.take());
  EXPECT_EQ(d.domain(), 232u) << "only the domain that was given back";
}

}  // namespace
}  // namespace ehs::services
