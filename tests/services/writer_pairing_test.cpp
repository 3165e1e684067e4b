// WriterPairing (services/timing/writer_pairing.h): a consumer of a loop
// topic applies samples only from the one writer it paired with, by identity;
// every other writer is counted and named (issue 11, finding 1).
#include <gtest/gtest.h>

#include "services/timing/writer_pairing.h"

namespace ehs::services {
namespace {

SampleOrigin writer(std::uint8_t participant, std::uint8_t entity, const char* name) {
  SampleOrigin o;
  o.known = true;
  o.writer[0] = 0x01;
  o.writer[11] = participant;
  o.writer[15] = entity;
  o.participant = name;
  return o;
}

TEST(WriterPairing, PairsWithTheProducersWriterAndCountsAndNamesEveryOther) {
  WriterPairing p("ehs/valve_command", "ehs-supervisor");
  const SampleOrigin intruder = writer(9, 3, "intruder");
  const SampleOrigin supervisor = writer(2, 3, "ehs-supervisor");
  // A stranger heard first is never paired (it does not carry the producer's name).
  EXPECT_FALSE(p.admit(intruder));
  EXPECT_FALSE(p.paired());
  EXPECT_TRUE(p.admit(supervisor));
  EXPECT_TRUE(p.paired());
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(p.admit(supervisor));
    EXPECT_FALSE(p.admit(intruder));
  }
  EXPECT_EQ(p.foreign_samples(), 6u);
  EXPECT_EQ(p.foreign_writer(),
            "foreign writer on ehs/valve_command from participant "
            "01.00.00.00.00.00.00.00.00.00.00.09 (intruder)");
  // A second writer claiming the producer's name while the first is paired: foreign.
  const SampleOrigin impostor = writer(7, 3, "ehs-supervisor");
  EXPECT_FALSE(p.admit(impostor));
  EXPECT_EQ(p.foreign_samples(), 7u);
  EXPECT_NE(p.foreign_writer().find(".07 (ehs-supervisor)"), std::string::npos);
}

TEST(WriterPairing, ARestartedProducerRejoinsUnderItsNewIdentityOnceTheOldOneIsGone) {
  WriterPairing p("ehs/sensor_sample", "ehs-plant");
  const SampleOrigin first = writer(2, 1, "ehs-plant");
  const SampleOrigin second = writer(5, 1, "ehs-plant");
  EXPECT_TRUE(p.admit(first));
  EXPECT_FALSE(p.admit(second));  // while the first is there
  p.writer_gone(second.writer);   // not the paired one: nothing changes
  EXPECT_TRUE(p.admit(first));
  p.writer_gone(first.writer);
  EXPECT_FALSE(p.paired());
  EXPECT_TRUE(p.admit(second));
  EXPECT_FALSE(p.admit(first));  // the old identity is a stranger now
  EXPECT_EQ(p.repairings(), 1u);
}

TEST(WriterPairing, LocalSamplesAndAnUnnamedProducerPairAsBefore) {
  WriterPairing local("ehs/filtered_state", "ehs-filter");
  EXPECT_TRUE(local.admit(SampleOrigin{}));  // the in-memory twin: no identity
  EXPECT_EQ(local.foreign_samples(), 0u);
  WriterPairing any("ehs/filtered_state", "");
  EXPECT_TRUE(any.admit(writer(3, 1, "bench")));
  EXPECT_FALSE(any.admit(writer(4, 1, "bench")));
}

// Liveliness per writer: a stranger's says nothing; the producer is alive
// while its paired writer is. A restarted producer's writer may turn alive
// before its predecessor's lease ran out (containers: lease 0.5 s, restart
// 0.2 s): once the predecessor is gone, the successor keeps the producer alive.
TEST(WriterPairing, LivelinessIsThePairedWritersAndASuccessorAliveEarlyCounts) {
  WriterPairing p("ehs/valve_request", "ehs-controller");
  const SampleOrigin intruder = writer(9, 3, "intruder");
  const SampleOrigin old_one = writer(2, 3, "ehs-controller");
  const SampleOrigin successor = writer(4, 3, "ehs-controller");
  EXPECT_EQ(p.on_liveliness(intruder, true), std::nullopt);
  EXPECT_EQ(p.on_liveliness(old_one, true), true);
  ASSERT_TRUE(p.admit(old_one));
  // A stranger alive does not hide the paired writer's loss.
  EXPECT_EQ(p.on_liveliness(intruder, true), std::nullopt);
  EXPECT_EQ(p.on_liveliness(successor, true), true);  // alive early; old still paired
  EXPECT_EQ(p.on_liveliness(old_one, false), false);  // the paired one is lost
  p.writer_gone(old_one.writer);
  EXPECT_TRUE(p.producer_alive());                    // the successor is there
  ASSERT_TRUE(p.admit(successor));
  EXPECT_EQ(p.on_liveliness(successor, false), false);
}

// A writer unmatched while still counted alive (no liveliness loss came
// first) is gone: it keeps no unpaired producer alive.
TEST(WriterPairing, AWriterGoneWithoutALivelinessLossIsNotAliveAnyMore) {
  WriterPairing p("ehs/valve_command", "ehs-supervisor");
  const SampleOrigin only = writer(2, 3, "ehs-supervisor");
  EXPECT_EQ(p.on_liveliness(only, true), true);
  ASSERT_TRUE(p.admit(only));
  p.writer_gone(only.writer);
  EXPECT_FALSE(p.producer_alive());
}

}  // namespace
}  // namespace ehs::services
