#include "services/app/log_line.h"

#include <cstdio>

namespace ehs::services {

void log_line(const char* service, const std::string& text) {
  std::fprintf(stderr, "%s: %s\n", service, text.c_str());
  std::fflush(stderr);
}

}  // namespace ehs::services
