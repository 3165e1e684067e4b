// Open-loop mode: valve-current CSV parsing (errors name file, line, value)
// and the trace a run writes.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plant_sim/open_loop.h"

namespace ehs::plant {
namespace {

constexpr double kLimit = 10.0;  // mA, the scenario default
constexpr double kT = 1e-3;      // s, the scenario default

ValveSequence parse(const std::string& text) {
  std::istringstream in(text);
  return parse_valve_csv(in, "u.csv", kLimit, kT);
}

// The message of the InputError that parsing `text` throws.
std::string error_of(const std::string& text, int expected_line) {
  try {
    parse(text);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "u.csv");
    EXPECT_EQ(e.line(), expected_line) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::vector<std::vector<double>> parse_trace(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    std::string f;
    while (std::getline(fields, f, ',')) row.push_back(std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

TEST(OpenLoopCsv, ParsesHeaderCommentsBlankLinesAndWhitespace) {
  const ValveSequence s = parse("t,u\n# a step test\n\n0, 0\n 0.5 ,+2.5\r\n1.0,-10\n");
  ASSERT_EQ(s.t_s.size(), 3u);
  EXPECT_EQ(s.t_s[1], 0.5);
  EXPECT_EQ(s.u_ma[1], 2.5);
  EXPECT_EQ(s.u_ma[2], -10.0);
}

TEST(OpenLoopCsv, HeaderIsOptional) {
  const ValveSequence s = parse("0,1\n0.001,2\n");
  ASSERT_EQ(s.t_s.size(), 2u);
  EXPECT_EQ(s.u_ma[0], 1.0);
}

TEST(OpenLoopCsv, NonNumericValueNamesFileLineAndValue) {
  const std::string m = error_of("t,u\n0,1\n0.1,abc\n", 3);
  EXPECT_TRUE(contains(m, "u.csv:3")) << m;
  EXPECT_TRUE(contains(m, "'abc'")) << m;
  // A first line with one number is data with a bad field, not a header.
  EXPECT_TRUE(contains(error_of("x,1\n", 1), "'x'"));
}

TEST(OpenLoopCsv, NonIncreasingTimeIsAnError) {
  const std::string m = error_of("0,1\n0.2,1\n0.2,2\n", 3);
  EXPECT_TRUE(contains(m, "u.csv:3")) << m;
  EXPECT_TRUE(contains(m, "does not increase")) << m;
  EXPECT_TRUE(contains(m, "line 2")) << m;
  error_of("0,1\n0.2,1\n0.1,2\n", 3);
}

TEST(OpenLoopCsv, NanAndInfinityAreErrors) {
  EXPECT_TRUE(contains(error_of("0,1\n0.1,nan\n", 2), "'nan' is not a finite number"));
  EXPECT_TRUE(contains(error_of("0,1\ninf,1\n", 2), "'inf'"));
}

TEST(OpenLoopCsv, CurrentBeyondTheLimitIsAnError) {
  const std::string m = error_of("0,1\n0.1,10.5\n", 2);
  EXPECT_TRUE(contains(m, "'10.5'")) << m;
  EXPECT_TRUE(contains(m, "current limit")) << m;
  error_of("0,-12\n", 1);
  parse("0,10\n0.1,-10\n");  // the limit itself is allowed
}

TEST(OpenLoopCsv, WrongColumnCountNegativeTimeAndEmptyFileAreErrors) {
  EXPECT_TRUE(contains(error_of("0,1\n0.1,1,2\n", 2), "expected 2 columns 't,u'"));
  EXPECT_TRUE(contains(error_of("0.1\n", 1), "expected 2 columns"));
  EXPECT_TRUE(contains(error_of("u,t,note\n1,0,a\n2,0.1\n", 3), "expected 3 columns 'u,t,note'"));
  EXPECT_TRUE(contains(error_of("-0.1,1\n", 1), "negative"));
  EXPECT_TRUE(contains(error_of("t,u\n# nothing\n", 0), "no data rows"));
}

// Columns are found by name: before, a file headed u,t was read as t,u and
// exited 0, and time,current was accepted.
TEST(OpenLoopCsv, ColumnsAreReadByNameInAnyOrderExtraColumnsIgnored) {
  const ValveSequence s = parse("u,t\n1.5,0\n-2,0.002\n");
  ASSERT_EQ(s.t_s.size(), 2u);
  EXPECT_EQ(s.t_s[1], 0.002);
  EXPECT_EQ(s.u_ma[0], 1.5);
  EXPECT_EQ(s.u_ma[1], -2.0);
  const ValveSequence e = parse("note, u ,x1,t\nstart,3,9,0\nend,4,9,0.010\n");
  ASSERT_EQ(e.t_s.size(), 2u);
  EXPECT_EQ(e.u_ma[1], 4.0);
  EXPECT_EQ(e.t_s[1], 0.010);
}

TEST(OpenLoopCsv, HeaderWithoutTOrUIsRefusedNamingTheLine) {
  std::string m = error_of("# step\ntime,current\n0,1\n", 2);
  EXPECT_TRUE(contains(m, "u.csv:2")) << m;
  EXPECT_TRUE(contains(m, "no column 't'")) << m;
  m = error_of("t,current\n0,1\n", 1);
  EXPECT_TRUE(contains(m, "no column 'u'")) << m;
  EXPECT_TRUE(contains(error_of("t,u,t\n0,1,0\n", 1), "appears twice"));
}

// The plant applies u only at k*T: a row between samples is refused, never
// moved to the next sample in silence.
TEST(OpenLoopCsv, TimeOffTheSampleGridIsRefused) {
  const std::string m = error_of("t,u\n0,1\n0.0015,2\n", 3);
  EXPECT_TRUE(contains(m, "'0.0015' is not on the sample grid")) << m;
  EXPECT_TRUE(contains(m, "T = 0.001 s")) << m;
  parse("t,u\n0,1\n0.0150000000001,2\n");  // decimal rounding of 15 ms is on the grid
}

TEST(OpenLoopCsv, FirstRowAfterTimeZeroIsStatedInAWarning) {
  const ValveSequence late = parse("t,u\n0.5,2\n");
  ASSERT_EQ(late.warnings.size(), 1u);
  EXPECT_TRUE(contains(late.warnings[0], "u.csv:2")) << late.warnings[0];
  EXPECT_TRUE(contains(late.warnings[0], "t = 0.5 s: u = 0 mA")) << late.warnings[0];
  EXPECT_TRUE(parse("t,u\n0,2\n").warnings.empty());
}

TEST(OpenLoopCsv, ControlBytesInTheFileAreEscapedInMessages) {
  const std::string m = error_of("t,u\n0,\x1b[31m\n", 2);
  EXPECT_TRUE(contains(m, "'\\x1b[31m'")) << m;
  EXPECT_FALSE(contains(m, "\x1b")) << m;
}

TEST(OpenLoopCsv, UnreadableFileIsAnError) {
  try {
    read_valve_csv("/nonexistent/u.csv", kLimit, kT);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "/nonexistent/u.csv")) << e.what();
  }
}

TEST(OpenLoopRun, WritesTheDocumentedColumnsWithAZeroOrderHoldOfU) {
  config::Scenario scenario;  // T = 1 ms
  ValveSequence u;
  u.t_s = {0.003, 0.010, 0.0200};  // the first row after t = 0
  u.u_ma = {2.0, -1.0, 0.5};
  std::ostringstream out;
  run_open_loop(scenario, u, out);
  std::string header;
  const auto rows = parse_trace(out.str(), &header);
  EXPECT_EQ(header, "t,u,x1,x2,p1,p2,spool,fL");
  ASSERT_EQ(rows.size(), 21u);  // k = 0 .. 20
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), 8u);
    EXPECT_NEAR(rows[k][0], 1e-3 * static_cast<double>(k), 1e-15);
    const double expected_u = k < 3 ? 0.0 : k < 10 ? 2.0 : k < 20 ? -1.0 : 0.5;
    EXPECT_EQ(rows[k][1], expected_u) << "k = " << k;
    EXPECT_EQ(rows[k][7], 0.0);  // no load in the default scenario
  }
  // The initial row is the plant's initial condition, and a positive u extends.
  EXPECT_EQ(rows[0][2], 0.0);
  EXPECT_NEAR(rows[0][4], 2.42e6, 0.01e6);
  EXPECT_GT(rows[10][2], 0.0);
  EXPECT_GT(rows[10][3], 0.0);
  EXPECT_LT(rows[20][3], 0.0);  // retracting after -1 mA
  EXPECT_GT(rows[10][6], 0.0);  // the spool follows u behind its lag
  EXPECT_LT(rows[10][6], 2.0 * 1.1);
}

TEST(OpenLoopRun, TimeOffTheSampleGridIsRefused) {
  ValveSequence u;
  u.t_s = {0.0, 0.0025};
  u.u_ma = {1.0, 2.0};
  std::ostringstream out;
  EXPECT_THROW(run_open_loop(config::Scenario{}, u, out), std::invalid_argument);
}

TEST(OpenLoopRun, SameInputGivesByteIdenticalTracesFromAFile) {
  const std::string path = ::testing::TempDir() + "/plant_open_loop_u_" + std::to_string(::getpid()) + ".csv";
  {
    std::ofstream f(path);
    f << "t,u\n0,0\n0.05,3\n0.1,-3\n0.2,0\n";
  }
  config::Scenario scenario;
  scenario.mutable_load()->add_sine()->set_amplitude_n(100.0);
  std::ostringstream a;
  std::ostringstream b;
  run_open_loop(scenario, read_valve_csv(path, kLimit, kT), a);
  run_open_loop(scenario, read_valve_csv(path, kLimit, kT), b);
  EXPECT_EQ(a.str(), b.str());
  std::string header;
  EXPECT_EQ(parse_trace(a.str(), &header).size(), 201u);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace ehs::plant
