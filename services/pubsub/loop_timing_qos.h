#pragma once
// The timing QoS of the loop topics (DDS deadline and liveliness lease), from
// the rig config: what a loop writer offers and what a reader requests. The
// kind of liveliness stays the QoS profile's (qos_profiles.h, kLoopRequest);
// the numbers are RigTiming's, and apply when qos_profiles.h says so.

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "idl/ehs_rig.pb.h"

namespace ehs::services {

// Who reads a loop topic. A loop service judges its paired writer's timing
// (deadline misses, lost liveliness). An observer (the recorder) judges none,
// and requests neither: every sample a reader with a finite deadline or lease
// receives re-arms a timer of Fast DDS's event thread, one wake-up of that
// thread per sample (perf of ehs-recorder: ~5000 a second at 1 kHz), and an
// observer with no request matches every loop writer whatever it offers.
enum class ReaderTiming { kJudged, kObserved };

void offer_loop_timing(eprosima::fastdds::dds::DataWriterQos& q, const config::RigConfig& rig);
void request_loop_timing(eprosima::fastdds::dds::DataReaderQos& q, const config::RigConfig& rig,
                         ReaderTiming timing);

}  // namespace ehs::services
