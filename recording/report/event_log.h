#pragma once
// What happened to the rig during a recording, in file order: operator mode
// commands and their acknowledgements, supervisor mode / law / fault changes,
// the valve entering and leaving its safe state, service lifecycle changes.

#include <iosfwd>
#include <string>
#include <vector>

#include "recording/run_recording.h"

namespace ehs::recording::report {

struct Event {
  double t = 0.0;      // plant time, s
  std::string source;  // "ehsctl", "supervisor", "valve", or the service name
  std::string what;
};

std::vector<Event> events(const Recording& recording);

// One line per event ("t=12.345 s  supervisor  mode RUNNING -> FAULT"), or a
// line saying there were none.
void print_events(std::ostream& out, const Recording& recording, const std::vector<Event>& ev);

}  // namespace ehs::recording::report
