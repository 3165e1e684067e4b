#pragma once
// A go from the launcher for a program it started held (ehs-plant
// --hold-start): SIGUSR1 opens the gate. ehs-rig holds its lockstep plant
// until its recorder has matched the plant's sensor writer, because a
// best-effort reader drops every sample of a writer it has not matched yet
// (Fast DDS 2.9.1 StatelessReader::acceptMsgFrom), and the plant's own count
// of matched readers (writer side) does not tell that the reader side matched.
//
// Install before joining the domain: the launcher sends the go only once
// another participant has heard this one, so a go never comes before it.

#include <csignal>

namespace ehs::services {

inline constexpr int kStartGateSignal = SIGUSR1;

void install_start_gate();
bool start_released();

}  // namespace ehs::services
