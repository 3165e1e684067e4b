#pragma once
// One case of the paper's Table 1 experiment (sim/table1.h expands them): what
// ehs-sim, the rig and the recordings of both name the same way.

#include <string>

#include "idl/ehs_config.pb.h"

namespace ehs::run {

struct Table1Case {
  int condition = 0;        // 1..3, the paper's numbering
  std::string law;          // a name of controller/control_law_factory.h
  bool noisy = false;       // standard sensor noise on
  config::Scenario scenario;
};

}  // namespace ehs::run
