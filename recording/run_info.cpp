#include "recording/run_info.h"

#include "common/number_text.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace ehs::recording {
namespace {

std::string exact(double v) { return exact_number(v); }

std::string join(const std::vector<double>& v) {
  std::string out;
  for (const double x : v) out += (out.empty() ? "" : " ") + exact(x);
  return out;
}

std::vector<double> split(const mcap::StringMap& m, const char* key) {
  std::vector<double> out;
  const auto it = m.find(key);
  if (it == m.end()) return out;
  std::istringstream in(it->second);
  double v = 0;
  while (in >> v) out.push_back(v);
  return out;
}

std::string get(const mcap::StringMap& m, const char* key) {
  const auto it = m.find(key);
  return it == m.end() ? std::string() : it->second;
}

}  // namespace

mcap::StringMap to_metadata(const RunInfo& i) {
  return {{"software_version", i.software_version},
          {"source", i.source},
          {"clock", i.clock},
          {"controller", i.controller},
          {"gains_preset", i.gains_preset},
          {"label", i.label},
          {"scenario", i.scenario},
          {"start_time_unix_ns", std::to_string(i.start_time_unix_ns)},
          {"flush_max_records", std::to_string(i.flush_max_records)},
          {"flush_max_sample_time_s", exact(i.flush_max_sample_time_s)}};
}

RunInfo run_info_from(const mcap::StringMap& m) {
  RunInfo i;
  i.software_version = get(m, "software_version");
  i.source = get(m, "source");
  i.clock = get(m, "clock");
  i.controller = get(m, "controller");
  i.gains_preset = get(m, "gains_preset");
  i.label = get(m, "label");
  i.scenario = get(m, "scenario");
  i.start_time_unix_ns = std::strtoll(get(m, "start_time_unix_ns").c_str(), nullptr, 10);
  i.flush_max_records =
      static_cast<std::uint32_t>(std::strtoul(get(m, "flush_max_records").c_str(), nullptr, 10));
  i.flush_max_sample_time_s = std::strtod(get(m, "flush_max_sample_time_s").c_str(), nullptr);
  return i;
}

mcap::StringMap to_metadata(const ParameterSet& p) {
  return {{"nominal", join(p.nominal)},
          {"min", join(p.min)},
          {"max", join(p.max)},
          {"truth", join(p.truth)}};
}

ParameterSet parameters_from(const mcap::StringMap& m) {
  return {split(m, "nominal"), split(m, "min"), split(m, "max"), split(m, "truth")};
}

}  // namespace ehs::recording
