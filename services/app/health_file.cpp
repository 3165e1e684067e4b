#include "services/app/health_file.h"

#include <fcntl.h>
#include <unistd.h>

namespace ehs::services {

void HealthFile::touch(const std::string& service) const {
  if (path_.empty()) return;
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return;
  const std::string line = service + " healthy\n";
  const ssize_t n = ::write(fd, line.data(), line.size());
  static_cast<void>(n);
  ::close(fd);
}

void HealthFile::clear() const {
  if (!path_.empty()) ::unlink(path_.c_str());
}

}  // namespace ehs::services
