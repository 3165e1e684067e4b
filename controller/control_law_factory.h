#pragma once
// The control laws: one row each (id, name, factory). Adding a law is one row
// here and one enumerator in idl/ehs_topics.idl ControlLawId; the ids are the
// values of that enum, tied to it by tests/services/vocabulary_test.cpp.
// Configuration, the CLIs and recordings name a law ("pid", "drc", "narc");
// the topics carry its id.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "controller/control_law.h"
#include "idl/ehs_config.pb.h"

namespace ehs::control {

enum class LawId : std::uint8_t { kPid = 0, kDrc = 1, kNarc = 2 };

struct ControlLawEntry {
  LawId id;
  std::string_view name;
  std::unique_ptr<ControlLaw> (*make)(const config::ControllerConfig& config,
                                      double current_limit_ma, double sample_time_s);
  // The gains that carry the law's parameter bounds; nullptr: the law adapts nothing.
  const config::RobustGains* (*robust_gains)(const config::ControllerConfig& config);
};

// The law a run uses when none is named (the paper's subject).
inline constexpr LawId kDefaultLaw = LawId::kNarc;

// Every law, in id order.
const std::vector<ControlLawEntry>& control_laws();

// nullptr when nothing matches.
const ControlLawEntry* find_law(std::string_view name);
const ControlLawEntry* find_law_id(std::uint32_t id);  // a wire value
const ControlLawEntry& law_entry(LawId id);
inline std::string_view law_name(LawId id) { return law_entry(id).name; }
inline std::string default_law_name() { return std::string(law_name(kDefaultLaw)); }

// "pid, drc, narc"; as a list, for a command line's choice of values.
std::string known_law_names();
std::vector<std::string> control_law_names();

// Where a name is read. Throws std::invalid_argument "unknown control law
// 'foo' (known: pid, drc, narc)"; the caller adds the file and line.
LawId parse_law(std::string_view name);

// current_limit_ma: the law's output saturation (config/current_limit.h
// law_current_limit_ma: the controller's own limit, else the supervisor's).
std::unique_ptr<ControlLaw> make_control_law(LawId id, const config::ControllerConfig& config,
                                             double current_limit_ma, double sample_time_s);

}  // namespace ehs::control
