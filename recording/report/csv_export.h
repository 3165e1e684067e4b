#pragma once
// CSV export of one record kind ("topic"): one row per record, one column per
// field in schema order (repeated fields as name_0, name_1, ...; nested
// messages as parent.field), enums by name, numbers with 17 significant
// digits so the export is exact, unset fields as empty cells.

#include <cstddef>
#include <iosfwd>

#include "recording/recording.h"

namespace ehs::recording::report {

// Returns the number of data rows written (the header row is always written).
std::size_t write_csv(const Recording& recording, Record::KindCase kind, std::ostream& out);

}  // namespace ehs::recording::report
