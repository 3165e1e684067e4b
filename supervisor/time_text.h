#pragma once
// How the supervisor writes a time in reasons and acks: "t=12.345 s" (ms
// resolution, the sample period).

#include <cstdio>
#include <string>

namespace ehs::supervisor {

inline std::string time_text(double t_s) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "t=%.3f s", t_s);
  return buf;
}

}  // namespace ehs::supervisor
