#pragma once
// Conversions between the shared in-process signal types and their recording
// records, so ehs-sim and the recorder fill records the same way. Field for
// field; nothing is scaled.

#include <cstdint>
#include <string_view>

#include "controller/control_output.h"
#include "controller/filtered_state.h"
#include "controller/reference_sample.h"
#include "idl/ehs_recording.pb.h"
#include "plant_sim/sensor_sample.h"

namespace ehs::recording {

// origin/publish times are the DDS stamp's (0 in ehs-sim).
SensorSample to_record(const plant::SensorSample& s, std::int64_t origin_time_ns,
                       std::int64_t publish_time_ns);
plant::SensorSample from_record(const SensorSample& r);

FilteredState to_record(const control::FilteredState& s, std::int64_t origin_time_ns,
                        std::int64_t publish_time_ns);
control::FilteredState from_record(const FilteredState& r);

// The request answering sample (seq, t): the law's output, its telemetry and
// the reference it tracked.
ValveRequest to_record(std::uint64_t seq, double t, std::int64_t origin_time_ns,
                       std::int64_t publish_time_ns, std::string_view law, const control::ReferenceSample& reference,
                       const control::ControlOutput& output);
control::ReferenceSample reference_of(const ValveRequest& r);
// Throws std::invalid_argument unless theta has 9 entries (or none: a law
// without estimates, read as zeros).
control::ControlOutput control_output_of(const ValveRequest& r);

// One envelope per kind.
Record make_record(const SensorSample& r);
Record make_record(const FilteredState& r);
Record make_record(const ValveRequest& r);
Record make_record(const ValveCommand& r);
Record make_record(const ModeCommand& r);
Record make_record(const ModeAck& r);
Record make_record(const SupervisorStatus& r);
Record make_record(const TimingStats& r);
Record make_record(const ServiceState& r);
Record make_record(const GroundTruth& r);

}  // namespace ehs::recording
