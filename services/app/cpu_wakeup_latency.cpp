#include "services/app/cpu_wakeup_latency.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

namespace ehs::services {

CpuWakeupLatencyRequest::CpuWakeupLatencyRequest(int latency_us, const std::string& device) {
  if (latency_us < 0) return;
  const int fd = ::open(device.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    error_ = "cannot open " + device + ": " + std::strerror(errno);
    return;
  }
  // The device takes a binary 32-bit value (Documentation/power/pm_qos_interface.rst).
  const std::int32_t value = latency_us;
  if (::write(fd, &value, sizeof value) != static_cast<ssize_t>(sizeof value)) {
    error_ = "cannot write " + device + ": " + std::strerror(errno);
    ::close(fd);
    return;
  }
  fd_ = fd;
}

CpuWakeupLatencyRequest::~CpuWakeupLatencyRequest() {
  if (fd_ >= 0) ::close(fd_);  // the kernel drops the request with the file
}

}  // namespace ehs::services
