#pragma once
// The exit codes of every rig program (docs/distributed-rig.md, "Exit codes").

namespace ehs::services {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitConfig = 2;          // refused before joining the domain
inline constexpr int kExitStartupTimeout = 3;  // an input never delivered a first sample
inline constexpr int kExitMiddleware = 4;      // Fast DDS refused (participant, profile file)
inline constexpr int kExitCutOff = 5;          // cut off the network: see CutOffWatch (cut_off.h)
// 6 is ehs-rig's own: the run ended with a latched fault (kExitRunFaulted, rig_runner.h).
inline constexpr int kExitHandshakeStalled = 7;  // a DDS-Security handshake never ended (handshake_watch.h)

}  // namespace ehs::services
