#pragma once
// What the in-memory loop tests of services/nodes share.

#include "config/config_loader.h"
#include "controller/control_law_factory.h"
#include "idl/ehs_config.pb.h"
#include "services/nodes/controller_node.h"
#include "services/nodes/filter_node.h"
#include "services/nodes/loop_settings.h"
#include "services/nodes/plant_node.h"
#include "services/nodes/supervisor_node.h"
#include "services/pubsub/in_memory_bus.h"
#include "services/topics/topic_names.h"

namespace ehs::services::testing_support {

// Condition 1 with the stable gains, cut to `duration_s`.
inline config::Scenario stable_condition1(double duration_s) {
  config::Scenario s = config::load_scenario("condition1_nominal.pbtxt");
  config::apply_gains_preset(config::gains_preset_file("stable"), &s);
  s.set_duration_s(duration_s);
  return s;
}

// The rig's four nodes on one in-memory bus, each publishing on its topics;
// a test wires the subscriptions it needs (a cut handler is a dead process).
struct LoopNodes {
  LoopNodes(const config::Scenario& s, const config::RigConfig& rig, const char* law,
            SupervisorStart start = SupervisorStart::kAutoRun)
      : settings(make_loop_settings(s, rig)),
        plant(s, settings, bus.publisher<msg::SensorSample>(topics::kSensorSample)),
        filter(s, settings, bus.publisher<msg::FilteredState>(topics::kFilteredState)),
        controller(s, settings, control::parse_law(law),
                   bus.publisher<msg::ValveRequest>(topics::kValveRequest)),
        supervisor(s, settings, bus.publisher<msg::ValveCommand>(topics::kValveCommand),
                   bus.publisher<msg::SupervisorStatus>(topics::kSupervisorStatus), start,
                   &bus.publisher<msg::ModeAck>(topics::kModeAck)) {
    controller.keep_trace(true);
  }

  InMemoryBus bus;
  LoopSettings settings;
  PlantNode plant;
  FilterNode filter;
  ControllerNode controller;
  SupervisorNode supervisor;
};

}  // namespace ehs::services::testing_support
