#pragma once
// Pinning a service to CPUs (RigConfig.cpu_affinity). Set at start-up, before
// any thread exists, so every thread of the process inherits it. Which
// services may be pinned and the static checks live here; rig_config.cpp
// applies the checks when a rig file is loaded.

#include <cstdint>
#include <string>
#include <vector>

#include "idl/ehs_rig.pb.h"

namespace ehs::services {

// CPU numbers must be below this (the size of the kernel's cpu_set_t).
inline constexpr std::uint32_t kMaxCpu = 1024;

// The executables a rig file may pin (topic_names.h).
bool is_pinnable_service(const std::string& service);
std::string pinnable_services_text();  // "ehs-plant, ehs-filter, ..."

// "0-1,3": a CPU list as the kernel writes it.
std::string cpu_list_text(const std::vector<std::uint32_t>& cpus);

// Pins the calling thread (at start-up: the whole process) to the CPUs the
// rig config names for `service`. Nothing named: nothing done, "". A CPU this
// process may not use (offline, or outside its container's cpuset) or a
// refusal of the kernel: nothing changed, and the returned text says which
// CPU and what is available.
std::string apply_cpu_affinity(const config::RigConfig& rig, const std::string& service);

// ehs-rig starts every service on this machine: the first CPU of any
// cpu_affinity entry this process may not use, as apply_cpu_affinity words
// it, or "" when all are available.
std::string unavailable_affinity_cpu(const config::RigConfig& rig);

}  // namespace ehs::services
