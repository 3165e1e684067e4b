#pragma once
// Conversions between the core structs (plant_sim/, controller/) and the DDS
// topic types of idl/ehs_topics.idl. The only place where the two meet, so the
// core never sees Fast DDS and the loop logic sees only core structs.
// Links fastcdr (the generated types), not the DDS library.

#include <cstdint>
#include <optional>
#include <string_view>

#include "controller/control_law_factory.h"
#include "controller/control_output.h"
#include "controller/filtered_state.h"
#include "controller/reference_sample.h"
#include "idl/ehs_topics.h"
#include "plant_sim/plant_state.h"
#include "plant_sim/sensor_sample.h"

namespace ehs::services {

// The stamp of a message that answers `upstream`: same sample, new publish time.
msg::SampleStamp answer_stamp(const msg::SampleStamp& upstream, std::int64_t publish_ns);

// Sensor sample k of plant run run_id, published at publish_ns (which is also
// its origin time).
msg::SensorSample to_msg(const plant::SensorSample& s, std::int64_t publish_ns,
                         std::uint64_t run_id = 0);
plant::SensorSample from_msg(const msg::SensorSample& m);

msg::FilteredState to_msg(const control::FilteredState& f, const msg::SampleStamp& stamp);
control::FilteredState from_msg(const msg::FilteredState& m);

msg::ValveRequest to_msg(const control::ControlOutput& out, const control::ReferenceSample& ref,
                         msg::ControlLawId law, const msg::SampleStamp& stamp);
control::ControlOutput from_msg(const msg::ValveRequest& m);

// What the supervisor sends the valve (no core struct: the command is the message).
msg::ValveCommand make_command(double u_ma, double requested_u_ma, msg::CommandSource source,
                               const msg::SampleStamp& stamp);

// The true plant state of a simulated plant at the stamp's sample (ground
// truth topic): load fL, d = -fL/m (model doc eq. 4), xb3, x1, x2, p1, p2 and
// the spool opening.
msg::GroundTruth truth_msg(const plant::PlantState& truth, double load_force_n,
                           double load_mass_kg, double xb3_m_per_s2,
                           const msg::SampleStamp& stamp);

// NaN or Inf anywhere in a loop sample: it is rejected, counted and treated as missing.
bool is_finite(const msg::SensorSample& m);
bool is_finite(const msg::FilteredState& m);
bool is_finite(const msg::ValveRequest& m);
bool is_finite(const msg::ValveCommand& m);

// Laws travel as ids (controller/control_law_factory.h); a wire value
// without a row is nullopt.
inline msg::ControlLawId to_msg(control::LawId id) { return static_cast<msg::ControlLawId>(id); }
std::optional<control::LawId> law_from_msg(std::uint32_t id);
std::optional<msg::ControlLawId> law_id(std::string_view name);
std::string_view law_name(msg::ControlLawId id);

}  // namespace ehs::services
