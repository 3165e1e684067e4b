#pragma once
// What a Record holds, in the words reports and the CSV export use, and the
// plant sample time it belongs to (which drives the writer's flush policy).

#include <optional>
#include <string_view>
#include <vector>

#include "idl/ehs_recording.pb.h"

namespace ehs::recording {

// "header", "sensor", "filtered", "request", "command", "mode_command",
// "mode_ack", "status", "timing", "service_state", "truth"; "unknown" for a
// kind this build does not know.
std::string_view kind_name(const Record& record);
std::string_view kind_name(Record::KindCase kind);

// Record::KindCase for a name above; nullopt for anything else.
std::optional<Record::KindCase> kind_from_name(std::string_view name);

// Every known kind name except "header", in envelope order.
std::vector<std::string_view> data_kind_names();

// Plant time t of the record, s; nullopt for the header or a record without t.
std::optional<double> sample_time_s(const Record& record);

}  // namespace ehs::recording
