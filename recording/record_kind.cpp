#include "recording/record_kind.h"

#include <array>
#include <utility>

namespace ehs::recording {
namespace {

constexpr std::array<std::pair<Record::KindCase, std::string_view>, 11> kKinds = {{
    {Record::kHeader, "header"},
    {Record::kSensor, "sensor"},
    {Record::kFiltered, "filtered"},
    {Record::kRequest, "request"},
    {Record::kCommand, "command"},
    {Record::kModeCommand, "mode_command"},
    {Record::kModeAck, "mode_ack"},
    {Record::kStatus, "status"},
    {Record::kTiming, "timing"},
    {Record::kServiceState, "service_state"},
    {Record::kTruth, "truth"},
}};

template <typename Message>
std::optional<double> time_of(const Message& m) {
  if (!m.has_t()) return std::nullopt;
  return m.t();
}

}  // namespace

std::string_view kind_name(const Record& record) { return kind_name(record.kind_case()); }

std::string_view kind_name(Record::KindCase kind) {
  for (const auto& [known, name] : kKinds) {
    if (known == kind) return name;
  }
  return "unknown";
}

std::optional<Record::KindCase> kind_from_name(std::string_view name) {
  for (const auto& [kind, known] : kKinds) {
    if (known == name) return kind;
  }
  return std::nullopt;
}

std::vector<std::string_view> data_kind_names() {
  std::vector<std::string_view> names;
  for (const auto& [kind, name] : kKinds) {
    if (kind != Record::kHeader) names.push_back(name);
  }
  return names;
}

std::optional<double> sample_time_s(const Record& record) {
  switch (record.kind_case()) {
    case Record::kSensor: return time_of(record.sensor());
    case Record::kFiltered: return time_of(record.filtered());
    case Record::kRequest: return time_of(record.request());
    case Record::kCommand: return time_of(record.command());
    case Record::kModeCommand: return time_of(record.mode_command());
    case Record::kModeAck: return time_of(record.mode_ack());
    case Record::kStatus: return time_of(record.status());
    case Record::kTiming: return time_of(record.timing());
    case Record::kServiceState: return time_of(record.service_state());
    case Record::kTruth: return time_of(record.truth());
    case Record::kHeader:
    case Record::KIND_NOT_SET: return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace ehs::recording
