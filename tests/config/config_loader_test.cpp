// Loading validates once: syntax, unknown fields, types, ranges and cross-field
// rules, each error naming file, line, field and value.

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "config/config_loader.h"

namespace ehs::config {
namespace {

std::string error_of(const std::string& text) {
  Scenario s;
  try {
    parse_text(text, "test.pbtxt", &s);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigLoader, DefaultsAreThePaperValues) {
  const Scenario s;
  EXPECT_EQ(s.plant().supply_pressure_pa(), 10e6);
  EXPECT_EQ(s.plant().load_mass_kg(), 20);
  EXPECT_EQ(s.plant().valve_flow_gain(), 5.82e-8);
  EXPECT_EQ(s.sample_time_s(), 1e-3);
  EXPECT_EQ(s.duration_s(), 20);
  EXPECT_EQ(s.controller().current_limit_ma(), 10);
  EXPECT_EQ(s.filter().pressure_cutoff_hz(), 10);
  EXPECT_FALSE(s.sensor().noise_enabled());
  EXPECT_EQ(s.sensor().position_noise_sigma_m(), 1e-6);
}

TEST(ConfigLoader, OutOfRangeValueNamesLineFieldAndValue) {
  const std::string e = error_of("name: \"x\"\nplant {\n  load_mass_kg: -3\n}\n");
  EXPECT_NE(e.find("test.pbtxt:3"), std::string::npos) << e;
  EXPECT_NE(e.find("plant.load_mass_kg"), std::string::npos) << e;
  EXPECT_NE(e.find("-3"), std::string::npos) << e;
  EXPECT_NE(e.find("below the minimum"), std::string::npos) << e;
}

TEST(ConfigLoader, AboveMaximumAndRepeatedFields) {
  const std::string e =
      error_of("load {\n step { time_s: 1 }\n step {\n  force_n: 1e9\n }\n}\n");
  EXPECT_NE(e.find("test.pbtxt:4"), std::string::npos) << e;
  EXPECT_NE(e.find("load.step[1].force_n"), std::string::npos) << e;
  EXPECT_NE(e.find("above the maximum"), std::string::npos) << e;
}

TEST(ConfigLoader, UnknownFieldAndSyntaxErrorsNamePosition) {
  std::string e = error_of("plant {\n  mass: 3\n}\n");
  EXPECT_NE(e.find("test.pbtxt:2"), std::string::npos) << e;
  EXPECT_NE(e.find("mass"), std::string::npos) << e;
  e = error_of("duration_s: \"long\"\n");
  EXPECT_NE(e.find("test.pbtxt:1"), std::string::npos) << e;
  e = error_of("plant { bore_diameter_m: 0.08 \n");
  EXPECT_NE(e.find("test.pbtxt:"), std::string::npos) << e;
}

TEST(ConfigLoader, NonFiniteValuesAreRefused) {
  const std::string e = error_of("duration_s: inf\n");
  EXPECT_NE(e.find("duration_s"), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
}

TEST(ConfigLoader, CrossFieldRules) {
  std::string e = error_of("plant {\n bore_diameter_m: 0.04\n rod_diameter_m: 0.045\n}\n");
  EXPECT_NE(e.find("plant.rod_diameter_m"), std::string::npos) << e;
  EXPECT_NE(e.find("test.pbtxt:3"), std::string::npos) << e;
  e = error_of("plant {\n initial_position_m: 0.3\n}\n");
  EXPECT_NE(e.find("outside the stroke"), std::string::npos) << e;
  e = error_of("plant { return_pressure_pa: 2e7 supply_pressure_pa: 1e7 }\n");
  EXPECT_NE(e.find("return_pressure_pa"), std::string::npos) << e;
}

TEST(ConfigLoader, MissingFileIsNamed) {
  try {
    load_scenario("/nonexistent/dir/scenario.pbtxt");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scenario.pbtxt"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(ConfigLoader, EveryShippedFileLoads) {
  for (const char* f : {"condition1_nominal.pbtxt", "condition2_sudden_load.pbtxt",
                        "condition3_variation_load.pbtxt", "probes/valve_gain_minus30.pbtxt",
                        "probes/supply_8mpa.pbtxt"}) {
    EXPECT_NO_THROW(load_scenario(f)) << f;
  }
  for (const char* g : {"stable", "paper"}) {
    Scenario s;
    EXPECT_NO_THROW(apply_gains_preset(gains_preset_file(g), &s)) << g;
  }
  const Scenario c3 = load_scenario("condition3_variation_load.pbtxt");
  EXPECT_EQ(c3.plant().initial_position_m(), -0.003);
  EXPECT_EQ(c3.plant().bulk_modulus_pa(), 1.5e9);
  EXPECT_EQ(c3.controller().nominal_model().bulk_modulus_pa(), 1.4e9);  // controller keeps nominal
}

TEST(ConfigLoader, PresetNamesAndPaths) {
  EXPECT_EQ(gains_preset_file("stable"), "gains/stable.pbtxt");
  EXPECT_EQ(gains_preset_file("my.pbtxt"), "my.pbtxt");
  EXPECT_EQ(gains_preset_file("dir/x"), "dir/x");
}

}  // namespace
}  // namespace ehs::config
