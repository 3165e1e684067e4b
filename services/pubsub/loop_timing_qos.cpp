#include "services/pubsub/loop_timing_qos.h"

#include "services/pubsub/qos_profiles.h"

namespace ehs::services {
namespace {

using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::c_TimeInfinite;

Duration_t seconds(double s) { return Duration_t(static_cast<long double>(s)); }

}  // namespace

void offer_loop_timing(eprosima::fastdds::dds::DataWriterQos& q, const config::RigConfig& rig) {
  const config::RigTiming& t = rig.timing();
  if (loop_deadline_applies(rig)) q.deadline().period = seconds(t.deadline_s());
  if (loop_liveliness_applies(rig)) {
    q.liveliness().lease_duration = seconds(t.liveliness_lease_s());
    q.liveliness().announcement_period = seconds(t.liveliness_announcement_s());
  } else {
    q.liveliness().lease_duration = c_TimeInfinite;
    q.liveliness().announcement_period = c_TimeInfinite;
  }
}

void request_loop_timing(eprosima::fastdds::dds::DataReaderQos& q, const config::RigConfig& rig,
                         ReaderTiming timing) {
  if (timing == ReaderTiming::kObserved) {
    q.deadline().period = c_TimeInfinite;
    q.liveliness().lease_duration = c_TimeInfinite;
    return;
  }
  const config::RigTiming& t = rig.timing();
  if (loop_deadline_requested(rig)) q.deadline().period = seconds(t.deadline_s());
  q.liveliness().lease_duration =
      loop_liveliness_applies(rig) ? seconds(t.liveliness_lease_s()) : c_TimeInfinite;
}

}  // namespace ehs::services
