#include "services/app/cpu_affinity.h"

#include <sched.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

constexpr const char* kPinnable[] = {topics::kServicePlant, topics::kServiceFilter,
                                     topics::kServiceController, topics::kServiceSupervisor,
                                     topics::kServiceRecorder};

}  // namespace

bool is_pinnable_service(const std::string& service) {
  for (const char* s : kPinnable) {
    if (service == s) return true;
  }
  return false;
}

std::string pinnable_services_text() {
  std::string text;
  for (const char* s : kPinnable) text += (text.empty() ? "" : ", ") + std::string(s);
  return text;
}

std::string cpu_list_text(const std::vector<std::uint32_t>& cpus) {
  std::string text;
  for (std::size_t i = 0; i < cpus.size();) {
    std::size_t j = i;
    while (j + 1 < cpus.size() && cpus[j + 1] == cpus[j] + 1) ++j;
    text += (text.empty() ? "" : ",") + std::to_string(cpus[i]);
    if (j > i) text += "-" + std::to_string(cpus[j]);
    i = j + 1;
  }
  return text;
}

namespace {

// The CPUs this process may run on; false if the kernel would not say.
bool allowed_cpus(cpu_set_t* allowed, std::vector<std::uint32_t>* list) {
  CPU_ZERO(allowed);
  if (sched_getaffinity(0, sizeof *allowed, allowed) != 0) return false;
  for (std::uint32_t cpu = 0; cpu < kMaxCpu && cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, allowed)) list->push_back(cpu);
  }
  return true;
}

// "" or what is wrong with `a` on this machine; fills `wanted`.
std::string check_entry(const config::CpuAffinity& a, cpu_set_t* wanted) {
  cpu_set_t allowed;
  std::vector<std::uint32_t> available;
  if (!allowed_cpus(&allowed, &available)) {
    return std::string("cpu_affinity: cannot read this process's CPUs: ") + std::strerror(errno);
  }
  CPU_ZERO(wanted);
  for (const std::uint32_t cpu : a.cpus()) {
    if (cpu >= CPU_SETSIZE || !CPU_ISSET(cpu, &allowed)) {
      return "cpu_affinity of " + a.service() + ": CPU " + std::to_string(cpu) +
             " is not available to this process (available: " + cpu_list_text(available) + ")";
    }
    CPU_SET(cpu, wanted);
  }
  return "";
}

}  // namespace

std::string apply_cpu_affinity(const config::RigConfig& rig, const std::string& service) {
  for (const config::CpuAffinity& a : rig.cpu_affinity()) {
    if (a.service() != service) continue;
    cpu_set_t wanted;
    const std::string problem = check_entry(a, &wanted);
    if (!problem.empty()) return problem;
    if (sched_setaffinity(0, sizeof wanted, &wanted) != 0) {
      return "cpu_affinity of " + service + ": the kernel refused it: " + std::strerror(errno);
    }
    return "";
  }
  return "";
}

std::string unavailable_affinity_cpu(const config::RigConfig& rig) {
  for (const config::CpuAffinity& a : rig.cpu_affinity()) {
    cpu_set_t wanted;
    const std::string problem = check_entry(a, &wanted);
    if (!problem.empty()) return problem;
  }
  return "";
}

}  // namespace ehs::services
