#include "plant_sim/open_loop.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <istream>
#include <iterator>
#include <ostream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "common/printable_text.h"

#include "plant_sim/cylinder_model.h"
#include "plant_sim/hydraulic_plant.h"

namespace ehs::plant {
namespace {

// A row time within this fraction of T of a sample instant counts as on it
// (the times in a file are decimal and rarely exact multiples of T).
constexpr double kSampleTimeTolerance = 1e-9;

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

// The whole field must be a number (a leading '+' is allowed); nan/inf parse
// here and are rejected by the caller with a clearer message.
bool parse_number(std::string_view text, double* out) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *out);
  return ec == std::errc() && ptr == end;
}

std::string quoted(std::string_view s) { return "'" + printable_text(s) + "'"; }

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  for (;;) {
    const auto comma = line.find(',');
    fields.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) return fields;
    line.remove_prefix(comma + 1);
  }
}

// t is k*T for an integer k (within kSampleTimeTolerance of T).
bool on_sample_grid(double t, double sample_time_s) {
  const double k = std::round(t / sample_time_s);
  return std::fabs(t - k * sample_time_s) <= kSampleTimeTolerance * sample_time_s;
}

std::string format_number(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void write_number(std::ostream& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.write(buf, res.ptr - buf);
}

}  // namespace

ValveSequence parse_valve_csv(std::istream& in, const std::string& origin,
                              double current_limit_ma, double sample_time_s) {
  ValveSequence seq;
  std::string raw;
  int line_no = 0;
  bool first_content_line = true;
  int prev_line = 0;
  // Without a header the columns are t,u in that order.
  std::size_t t_column = 0;
  std::size_t u_column = 1;
  std::size_t columns = 2;
  std::string layout = "'t,u'";
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> fields = split_fields(line);
    if (first_content_line) {
      first_content_line = false;
      bool any_number = false;
      for (const std::string_view f : fields) {
        double unused = 0.0;
        any_number = any_number || parse_number(f, &unused);
      }
      if (!any_number) {  // a header: the columns by name
        const auto column = [&](std::string_view name) {
          std::size_t found = fields.size();
          for (std::size_t i = 0; i < fields.size(); ++i) {
            if (fields[i] != name) continue;
            if (found != fields.size()) {
              throw InputError(origin, line_no,
                               "column " + quoted(name) + " appears twice in the header " +
                                   quoted(line));
            }
            found = i;
          }
          if (found == fields.size()) {
            throw InputError(origin, line_no,
                             "the header " + quoted(line) + " has no column " + quoted(name) +
                                 " (expected columns named t (s) and u (mA), in any order)");
          }
          return found;
        };
        t_column = column("t");
        u_column = column("u");
        columns = fields.size();
        layout = quoted(line);
        continue;
      }
    }
    if (fields.size() != columns) {
      throw InputError(origin, line_no,
                       "expected " + std::to_string(columns) + " columns " + layout + ", got " +
                           quoted(line));
    }
    const std::string_view t_text = fields[t_column];
    const std::string_view u_text = fields[u_column];
    double t = 0.0;
    double u = 0.0;
    if (!parse_number(t_text, &t)) {
      throw InputError(origin, line_no, "t = " + quoted(t_text) + " is not a number");
    }
    if (!parse_number(u_text, &u)) {
      throw InputError(origin, line_no, "u = " + quoted(u_text) + " is not a number");
    }
    if (!std::isfinite(t)) {
      throw InputError(origin, line_no, "t = " + quoted(t_text) + " is not a finite number");
    }
    if (!std::isfinite(u)) {
      throw InputError(origin, line_no, "u = " + quoted(u_text) + " is not a finite number");
    }
    if (t < 0.0) throw InputError(origin, line_no, "t = " + quoted(t_text) + " is negative");
    if (!on_sample_grid(t, sample_time_s)) {
      throw InputError(origin, line_no,
                       "t = " + quoted(t_text) + " is not on the sample grid (a multiple of T = " +
                           format_number(sample_time_s) +
                           " s); the plant samples u only at those times");
    }
    if (!seq.t_s.empty() && !(t > seq.t_s.back())) {
      throw InputError(origin, line_no,
                       "t = " + quoted(t_text) + " does not increase (previous row, line " +
                           std::to_string(prev_line) + ", has t = " +
                           format_number(seq.t_s.back()) + ")");
    }
    if (std::fabs(u) > current_limit_ma) {
      throw InputError(origin, line_no,
                       "u = " + quoted(u_text) + " mA exceeds the current limit of +-" +
                           format_number(current_limit_ma) + " mA");
    }
    if (seq.t_s.empty() && t > 0.0) {
      seq.warnings.push_back(origin + ":" + std::to_string(line_no) + ": the first row is at t = " +
                             std::string(t_text) + " s: u = 0 mA (valve centred) before it");
    }
    seq.t_s.push_back(t);
    seq.u_ma.push_back(u);
    prev_line = line_no;
  }
  if (in.bad()) throw InputError(origin, line_no, "read error");
  if (seq.t_s.empty()) throw InputError(origin, 0, "no data rows (expected columns t and u)");
  return seq;
}

ValveSequence read_valve_csv(const std::string& path, double current_limit_ma,
                             double sample_time_s) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the file for reading");
  return parse_valve_csv(in, path, current_limit_ma, sample_time_s);
}

void run_open_loop(const config::Scenario& scenario, const ValveSequence& u,
                   std::ostream& trace_out) {
  if (u.t_s.empty() || u.t_s.size() != u.u_ma.size()) {
    throw std::invalid_argument("run_open_loop: empty or inconsistent valve sequence");
  }
  const double T = scenario.sample_time_s();
  const double tol = kSampleTimeTolerance * T;
  for (const double t : u.t_s) {
    if (!on_sample_grid(t, T)) {
      throw std::invalid_argument("run_open_loop: t = " + format_number(t) +
                                  " s is not a multiple of the sample time");
    }
  }
  const auto last_k = static_cast<std::uint64_t>(std::floor((u.t_s.back() + tol) / T));
  HydraulicPlant plant(scenario.plant(), scenario.load());

  trace_out << "t,u,x1,x2,p1,p2,spool,fL\n";
  std::size_t row = 0;  // rows [0, row) start at or before the current sample
  double u_now = 0.0;   // valve centred before the first row
  for (std::uint64_t k = 0; k <= last_k; ++k) {
    const double t = static_cast<double>(k) * T;
    while (row < u.t_s.size() && u.t_s[row] <= t + tol) u_now = u.u_ma[row++];
    const PlantState& s = plant.state();
    const double values[] = {t,    u_now, s.x1, s.x2, s.p1, s.p2,
                             valve_opening(plant.parameters(), s, u_now), plant.load_force_n()};
    for (std::size_t i = 0; i < std::size(values); ++i) {
      if (i > 0) trace_out.put(',');
      write_number(trace_out, values[i]);
    }
    trace_out.put('\n');
    if (k < last_k) plant.step(u_now, T);
  }
}

}  // namespace ehs::plant
