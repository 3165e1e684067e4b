#pragma once
// Every DDS topic of the rig, in one place. Types and their publishers and
// consumers: idl/ehs_topics.idl. QoS profile names: configs/qos/ehs_qos.xml.

#include "run/program_names.h"

namespace ehs::services::topics {

// Loop topics: one sample per plant period, best effort, deadline + liveliness.
inline constexpr const char* kSensorSample = "ehs/sensor_sample";    // msg::SensorSample
inline constexpr const char* kFilteredState = "ehs/filtered_state";  // msg::FilteredState
inline constexpr const char* kValveRequest = "ehs/valve_request";    // msg::ValveRequest
inline constexpr const char* kValveCommand = "ehs/valve_command";    // msg::ValveCommand

// Simulation truth: ehs-sim, and ehs-plant when its plant is simulated.
inline constexpr const char* kGroundTruth = "ehs/ground_truth";  // msg::GroundTruth

// State topics: reliable, transient local (a late reader sees the last value).
inline constexpr const char* kSupervisorStatus = "ehs/supervisor_status";  // msg::SupervisorStatus
inline constexpr const char* kModeAck = "ehs/mode_ack";                    // msg::ModeAck
inline constexpr const char* kTimingStats = "ehs/timing_stats";            // msg::TimingStats
inline constexpr const char* kServiceState = "ehs/service_state";          // msg::ServiceState

// Commands: reliable, volatile.
inline constexpr const char* kModeCommand = "ehs/mode_command";  // msg::ModeCommand

// Service names (TimingStats.service, ServiceState.service, participant names).
inline constexpr const char* kServicePlant = run::kProgramPlant;
inline constexpr const char* kServiceFilter = run::kProgramFilter;
inline constexpr const char* kServiceController = run::kProgramController;
inline constexpr const char* kServiceSupervisor = run::kProgramSupervisor;
inline constexpr const char* kServiceRecorder = run::kProgramRecorder;
inline constexpr const char* kServiceLauncher = run::kProgramRig;

}  // namespace ehs::services::topics
