// Loading validates once: syntax, unknown fields, types, ranges and cross-field
// rules, each error naming file, line, field and value.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "config/current_limit.h"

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
  EXPECT_EQ(s.supervisor().current_limit_ma(), 10);
  EXPECT_FALSE(s.controller().has_current_limit_ma());  // follows the supervisor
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

// An integer's declared range is checked like a double's (the ranges of
// uint32 fields were declared and silently ignored before).
TEST(ConfigLoader, IntegerFieldsHaveTheirRangeChecked) {
  const std::string e =
      error_of("supervisor {\n loop_watchdog {\n  plant_lost_resends: 1\n }\n}\n");
  EXPECT_NE(e.find("test.pbtxt:3"), std::string::npos) << e;
  EXPECT_NE(e.find("supervisor.loop_watchdog.plant_lost_resends"), std::string::npos) << e;
  EXPECT_NE(e.find("value 1 is below the minimum 2"), std::string::npos) << e;
  EXPECT_EQ(error_of("supervisor { loop_watchdog { plant_lost_resends: 2 } }"), "");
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

// A file cut short (a copy interrupted, an editor crash) says so, instead of
// the parser's "Expected identifier, got: " with nothing after it.
TEST(ConfigLoader, TruncatedFileSaysUnexpectedEndOfFile) {
  for (const std::string text : {"plant { bore_diameter_m: 0.08 \n", "plant {\n  bore_diameter_m:",
                                 "plant { bore_diameter_m: 0.08\n  # a comment\n\t \n"}) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find("unexpected end of file"), std::string::npos) << e;
    EXPECT_EQ(e.find("got: "), std::string::npos) << e;
  }
  // An error before the end is not called one at the end.
  const std::string e = error_of("plant { bore_diameter_m: } \n duration_s: 1\n");
  EXPECT_EQ(e.find("end of file"), std::string::npos) << e;
}

// Bytes of a bad (binary, corrupted) file reach the terminal escaped.
TEST(ConfigLoader, ControlBytesInMessagesAreEscaped) {
  const std::string e = error_of(std::string("plant { \x1b[2J\x07: 1 }\n"));
  for (const char c : e) {
    EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        << "raw byte " << static_cast<int>(c) << " in: " << e;
  }
  EXPECT_FALSE(e.empty());
  // A value the message quotes: the law name holds ESC [2J (clear screen).
  const std::string law = error_of("law_switch { time_s: 1 law: \"\\033[2J\" }\n");
  EXPECT_NE(law.find("unknown control law '\\x1b[2J'"), std::string::npos) << law;
  EXPECT_EQ(law.find('\x1b'), std::string::npos) << law;
  const ConfigError named("bad\rname.pbtxt", 2, "", "problem");
  EXPECT_NE(std::string(named.what()).find("bad\\x0dname.pbtxt:2"), std::string::npos) << named.what();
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

// A directory opens as an empty stream, which parsed as every default: a
// rig file that had become a directory ran a lockstep rig where real time was
// meant, without a word.
TEST(ConfigLoader, ADirectoryIsRefusedNamingIt) {
  const std::string dir = ::testing::TempDir() + "ehs_config_dir_test";
  std::filesystem::create_directories(dir);
  try {
    load_scenario(dir);
    FAIL() << "a directory loaded as a scenario";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(dir), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  std::filesystem::remove(dir);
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

// The hard current limit is the supervisor's. Before, it was
// ControllerConfig.current_limit_ma, so a gains preset could raise what the
// supervisor enforces; now a preset or scenario can only lower the law's own.
TEST(ConfigLoader, TheHardCurrentLimitIsTheSupervisorsAndALawCannotRaiseIt) {
  Scenario s;
  parse_text("supervisor { current_limit_ma: 6 }\n", "s.pbtxt", &s);
  EXPECT_EQ(hard_current_limit_ma(s), 6);
  EXPECT_EQ(law_current_limit_ma(s), 6);  // the law follows it when not set

  std::string e = error_of("supervisor { current_limit_ma: 6 }\ncontroller {\n  current_limit_ma: 8\n}\n");
  EXPECT_NE(e.find("test.pbtxt:3"), std::string::npos) << e;
  EXPECT_NE(e.find("controller.current_limit_ma"), std::string::npos) << e;
  EXPECT_NE(e.find("above the supervisor's hard limit"), std::string::npos) << e;
  // Without a supervisor block the default hard limit (10 mA) is the bound.
  EXPECT_NE(error_of("controller { current_limit_ma: 12 }\n").find("hard limit"), std::string::npos);

  const std::string dir = ::testing::TempDir();
  const std::string raising = dir + "/raising_gains.pbtxt";
  const std::string lowering = dir + "/lowering_gains.pbtxt";
  std::ofstream(raising) << "pid { kp_ma_per_m: 100 }\ncurrent_limit_ma: 50\n";
  std::ofstream(lowering) << "current_limit_ma: 4\n";
  Scenario raised;
  try {
    apply_gains_preset(raising, &raised);
    ADD_FAILURE() << "a preset raised the current limit";
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find(raising), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("hard limit"), std::string::npos) << err.what();
  }
  Scenario lowered;
  apply_gains_preset(lowering, &lowered);
  EXPECT_EQ(law_current_limit_ma(lowered), 4);
  EXPECT_EQ(hard_current_limit_ma(lowered), 10);  // the preset did not touch the supervisor
  std::remove(raising.c_str());
  std::remove(lowering.c_str());
}

// Before, an override appended to repeated fields: meaning to change the
// step, a user got two.
TEST(ConfigLoader, OverrideReplacesARepeatedFieldItGives) {
  Scenario s;
  parse_text("load { constant_n: 7 step { time_s: 1 force_n: 100 } step { time_s: 2 } "
             "sine { amplitude_n: 3 } }\nlaw_switch { time_s: 1 law: \"pid\" }\n",
             "s.pbtxt", &s);
  apply_override("load { step { time_s: 5 force_n: 2000 } }", "--override #1", &s);
  ASSERT_EQ(s.load().step_size(), 1);
  EXPECT_EQ(s.load().step(0).time_s(), 5);
  EXPECT_EQ(s.load().step(0).force_n(), 2000);
  EXPECT_EQ(s.load().sine_size(), 1);     // not given: kept
  EXPECT_EQ(s.load().constant_n(), 7);    // not given: kept
  EXPECT_EQ(s.law_switch_size(), 1);      // not given: kept
  apply_override("law_switch { time_s: 3 law: \"drc\" } law_switch { time_s: 4 law: \"narc\" }",
                 "--override #2", &s);
  ASSERT_EQ(s.law_switch_size(), 2);
  EXPECT_EQ(s.law_switch(0).law(), "drc");
  // A bad override leaves the scenario as it was and names itself.
  const Scenario before = s;
  try {
    apply_override("load { step { force_n: 1e9 } }", "--override #3", &s);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--override #3"), std::string::npos) << e.what();
  }
  EXPECT_EQ(s.load().step(0).force_n(), before.load().step(0).force_n());
}

// A misspelt law names the file and line instead of failing when the run
// reaches the switch.
TEST(ConfigLoader, UnknownLawNamesFileLineAndField) {
  std::string e = error_of("law_switch {\n  time_s: 1\n  law: \"foo\"\n}\n");
  EXPECT_NE(e.find("test.pbtxt:3"), std::string::npos) << e;
  EXPECT_NE(e.find("law_switch[0].law"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown control law 'foo' (known: pid, drc, narc)"), std::string::npos) << e;
  e = error_of("supervisor {\n  law: \"pid\"\n  law: \"lqr\"\n}\n");
  EXPECT_NE(e.find("test.pbtxt:3"), std::string::npos) << e;
  EXPECT_NE(e.find("supervisor.law[1]"), std::string::npos) << e;
  e = error_of("supervisor { initial_law: \"\" }\n");
  EXPECT_NE(e.find("supervisor.initial_law"), std::string::npos) << e;
  EXPECT_EQ(error_of("law_switch { time_s: 1 law: \"drc\" }\n"), "");
}

TEST(ConfigLoader, PresetNamesAndPaths) {
  EXPECT_EQ(gains_preset_file("stable"), "gains/stable.pbtxt");
  EXPECT_EQ(gains_preset_file("my.pbtxt"), "my.pbtxt");
  EXPECT_EQ(gains_preset_file("dir/x"), "dir/x");
}

}  // namespace
}  // namespace ehs::config
