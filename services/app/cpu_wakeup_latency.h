#pragma once
// A PM QoS request on the CPU wake-up latency (/dev/cpu_dma_latency), the
// knob cyclictest and PREEMPT_RT guides use: while the file stays open the
// kernel keeps every CPU in idle states that wake within the requested
// microseconds (0 = poll). A real-time service holds it for its lifetime.

#include <string>

namespace ehs::services {

class CpuWakeupLatencyRequest {
 public:
  static constexpr const char* kDevice = "/dev/cpu_dma_latency";

  // latency_us < 0: no request. Otherwise opens the device and writes the
  // value; on failure error() says why (naming the device) and nothing is held.
  explicit CpuWakeupLatencyRequest(int latency_us, const std::string& device = kDevice);
  ~CpuWakeupLatencyRequest();
  CpuWakeupLatencyRequest(const CpuWakeupLatencyRequest&) = delete;
  CpuWakeupLatencyRequest& operator=(const CpuWakeupLatencyRequest&) = delete;

  bool held() const { return fd_ >= 0; }
  const std::string& error() const { return error_; }

 private:
  int fd_ = -1;
  std::string error_;
};

}  // namespace ehs::services
