#pragma once
// The rig's programs by name: a service's participant and TimingStats name,
// a recording's source. One list for services/ and recording/ (both below run/).

namespace ehs::run {

inline constexpr const char* kProgramSim = "ehs-sim";
inline constexpr const char* kProgramRig = "ehs-rig";  // the launcher
inline constexpr const char* kProgramPlant = "ehs-plant";
inline constexpr const char* kProgramFilter = "ehs-filter";
inline constexpr const char* kProgramController = "ehs-controller";
inline constexpr const char* kProgramSupervisor = "ehs-supervisor";
inline constexpr const char* kProgramRecorder = "ehs-recorder";

}  // namespace ehs::run
