// The loop topics' timing QoS (services/pubsub/loop_timing_qos.h): a loop
// writer offers the rig's deadline and lease where they apply, a loop
// service's reader requests the lease, and the deadline only if asked
// (RigTiming.loop_readers_request_deadline);
// an observer's (the recorder's) requests neither, so no received sample
// re-arms a timer of Fast DDS's event thread, and every loop writer matches.
#include <gtest/gtest.h>

#include "services/pubsub/loop_timing_qos.h"

namespace ehs::services {
namespace {

using eprosima::fastrtps::c_TimeInfinite;
using eprosima::fastrtps::Duration_t;

config::RigConfig real_time_rig() {
  config::RigConfig rig;
  rig.set_clock(config::RigConfig::REAL_TIME);
  return rig;
}

TEST(LoopTimingQos, AJudgingReaderRequestsTheLeaseButNoDeadlineInRealTimeByDefault) {
  const config::RigConfig rig = real_time_rig();
  eprosima::fastdds::dds::DataReaderQos q;
  request_loop_timing(q, rig, ReaderTiming::kJudged);
  EXPECT_EQ(q.liveliness().lease_duration,
            Duration_t(static_cast<long double>(rig.timing().liveliness_lease_s())));
  EXPECT_EQ(q.deadline().period, c_TimeInfinite) << "the writers offer it; the readers need not";
}

TEST(LoopTimingQos, AskedAJudgingReaderRequestsTheDeadlineTheWritersOffer) {
  config::RigConfig rig = real_time_rig();
  rig.mutable_timing()->set_loop_readers_request_deadline(true);
  eprosima::fastdds::dds::DataReaderQos q;
  request_loop_timing(q, rig, ReaderTiming::kJudged);
  eprosima::fastdds::dds::DataWriterQos w;
  offer_loop_timing(w, rig);
  EXPECT_EQ(q.deadline().period, Duration_t(static_cast<long double>(rig.timing().deadline_s())));
  EXPECT_EQ(q.deadline().period, w.deadline().period);
  rig.mutable_timing()->set_realtime_deadline(false);  // no deadline at all: nothing to request
  eprosima::fastdds::dds::DataReaderQos off;
  request_loop_timing(off, rig, ReaderTiming::kJudged);
  EXPECT_EQ(off.deadline().period, c_TimeInfinite);
}

TEST(LoopTimingQos, AnObserverRequestsNoDeadlineAndNoLeaseWhateverTheClock) {
  for (const config::RigConfig& rig : {real_time_rig(), config::RigConfig()}) {
    eprosima::fastdds::dds::DataReaderQos q;
    q.deadline().period = Duration_t(0, 1000000);  // a profile's finite values are dropped too
    q.liveliness().lease_duration = Duration_t(0, 50000000);
    request_loop_timing(q, rig, ReaderTiming::kObserved);
    EXPECT_EQ(q.deadline().period, c_TimeInfinite);
    EXPECT_EQ(q.liveliness().lease_duration, c_TimeInfinite);
  }
}

TEST(LoopTimingQos, AWriterOffersTheLeaseOnlyWhereLivelinessApplies) {
  eprosima::fastdds::dds::DataWriterQos rt;
  offer_loop_timing(rt, real_time_rig());
  EXPECT_NE(rt.liveliness().lease_duration, c_TimeInfinite);
  EXPECT_NE(rt.deadline().period, c_TimeInfinite);
  eprosima::fastdds::dds::DataWriterQos lockstep;
  offer_loop_timing(lockstep, config::RigConfig());  // lockstep, no lockstep_liveliness
  EXPECT_EQ(lockstep.liveliness().lease_duration, c_TimeInfinite);
  EXPECT_EQ(lockstep.liveliness().announcement_period, c_TimeInfinite);
}

}  // namespace
}  // namespace ehs::services
