#pragma once
// The --health-file of a service (container health checks, docs/containers.md):
// fresh (rewritten, new mtime) while the service is healthy, absent otherwise.
// A checker treats a file older than a few stats periods as unhealthy (a hung
// loop stops refreshing it).

#include <string>
#include <utility>

namespace ehs::services {

class HealthFile {
 public:
  // path "" = no health file: every call does nothing.
  explicit HealthFile(std::string path) : path_(std::move(path)) {}
  // Rewrites the file so its mtime is now; the content is for people.
  void touch(const std::string& service) const;
  void clear() const;

 private:
  std::string path_;
};

}  // namespace ehs::services
