#include "config/config_loader.h"

#include "config/current_limit.h"
#include "controller/control_law_factory.h"
#include "idl/ehs_options.pb.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

namespace ehs::config {
namespace {

namespace pb = google::protobuf;

// Collects the first parse error of the text-format parser with its position.
class FirstErrorCollector : public pb::io::ErrorCollector {
 public:
  void AddError(int at_line, pb::io::ColumnNumber at_column, const std::string& what) override {
    if (!has_error) {
      has_error = true;
      line = at_line + 1;  // the parser counts from 0
      column = at_column + 1;
      message = what;
    }
  }
  void AddWarning(int, pb::io::ColumnNumber, const std::string&) override {}

  bool has_error = false;
  int line = 0;
  int column = 0;
  std::string message;
};

std::string format_value(double v) { return config_value_text(v); }

// Where a field was written (1-based line), or 0 if it was not in the file.
int line_of(const pb::TextFormat::ParseInfoTree* tree, const pb::FieldDescriptor* f, int index) {
  if (tree == nullptr) return 0;
  const auto loc = tree->GetLocation(f, f->is_repeated() ? index : -1);
  return loc.line >= 0 ? loc.line + 1 : 0;
}

struct Validator {
  std::string origin;

  void check(const pb::Message& msg, const pb::TextFormat::ParseInfoTree* tree,
             const std::string& path) const {
    const pb::Descriptor* d = msg.GetDescriptor();
    const pb::Reflection* r = msg.GetReflection();
    for (int i = 0; i < d->field_count(); ++i) {
      const pb::FieldDescriptor* f = d->field(i);
      const std::string name = path.empty() ? f->name() : path + "." + f->name();
      const int count = f->is_repeated() ? r->FieldSize(msg, f) : 1;
      for (int k = 0; k < count; ++k) {
        const std::string indexed = f->is_repeated() ? name + "[" + std::to_string(k) + "]" : name;
        if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
          if (!f->is_repeated() && !r->HasField(msg, f)) {
            // Unset sub-messages hold only defaults; validate them too so a
            // default that breaks a cross-field rule is caught (without a line).
            check(r->GetMessage(msg, f), nullptr, indexed);
            continue;
          }
          const pb::Message& sub =
              f->is_repeated() ? r->GetRepeatedMessage(msg, f, k) : r->GetMessage(msg, f);
          const pb::TextFormat::ParseInfoTree* subtree =
              tree ? tree->GetTreeForNested(f, f->is_repeated() ? k : -1) : nullptr;
          check(sub, subtree, indexed);
          cross_check(sub, subtree, indexed);
          continue;
        }
        if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_STRING &&
            f->options().GetExtension(control_law)) {
          const std::string v =
              f->is_repeated() ? r->GetRepeatedString(msg, f, k) : r->GetString(msg, f);
          if (control::find_law(v) == nullptr) {
            throw ConfigError(origin, line_of(tree, f, k), indexed,
                              "unknown control law '" + v + "' (known: " +
                                  control::known_law_names() + ")");
          }
          continue;
        }
        // (min)/(max) bound doubles and integers alike (a uint32 count's range
        // was once declared and never checked).
        const bool rep = f->is_repeated();
        double v = 0.0;
        switch (f->cpp_type()) {
          case pb::FieldDescriptor::CPPTYPE_DOUBLE:
            v = rep ? r->GetRepeatedDouble(msg, f, k) : r->GetDouble(msg, f);
            break;
          case pb::FieldDescriptor::CPPTYPE_UINT32:
            v = rep ? r->GetRepeatedUInt32(msg, f, k) : r->GetUInt32(msg, f);
            break;
          case pb::FieldDescriptor::CPPTYPE_INT32:
            v = rep ? r->GetRepeatedInt32(msg, f, k) : r->GetInt32(msg, f);
            break;
          case pb::FieldDescriptor::CPPTYPE_UINT64:
            v = static_cast<double>(rep ? r->GetRepeatedUInt64(msg, f, k) : r->GetUInt64(msg, f));
            break;
          case pb::FieldDescriptor::CPPTYPE_INT64:
            v = static_cast<double>(rep ? r->GetRepeatedInt64(msg, f, k) : r->GetInt64(msg, f));
            break;
          default:
            continue;
        }
        // A field without a default that is not written means "not given"
        // (ControllerConfig.current_limit_ma: follow the supervisor's).
        if (!rep && !f->has_default_value() && !r->HasField(msg, f)) continue;
        const int line = line_of(tree, f, k);
        if (!std::isfinite(v)) {
          throw ConfigError(origin, line, indexed, "value " + format_value(v) + " is not finite");
        }
        const auto& opts = f->options();
        if (opts.HasExtension(min) && v < opts.GetExtension(min)) {
          throw ConfigError(origin, line, indexed,
                            "value " + format_value(v) + " is below the minimum " +
                                format_value(opts.GetExtension(min)));
        }
        if (opts.HasExtension(max) && v > opts.GetExtension(max)) {
          throw ConfigError(origin, line, indexed,
                            "value " + format_value(v) + " is above the maximum " +
                                format_value(opts.GetExtension(max)));
        }
      }
    }
  }

  // Scheduled switches act at sample boundaries, one per sample, in time
  // order, and go through the supervisor: only to a law it may select.
  void check_law_switches(const Scenario& s, const pb::TextFormat::ParseInfoTree* tree) const {
    const pb::FieldDescriptor* list = Scenario::descriptor()->FindFieldByName("law_switch");
    const pb::FieldDescriptor* time = LawSwitch::descriptor()->FindFieldByName("time_s");
    const pb::FieldDescriptor* law = LawSwitch::descriptor()->FindFieldByName("law");
    const auto& allowed = s.supervisor().law();
    double previous_k = -1.0;
    for (int i = 0; i < s.law_switch_size(); ++i) {
      const LawSwitch& sw = s.law_switch(i);
      const pb::TextFormat::ParseInfoTree* sub = tree ? tree->GetTreeForNested(list, i) : nullptr;
      const std::string name = "law_switch[" + std::to_string(i) + "]";
      const double k = std::round(sw.time_s() / s.sample_time_s());
      if (k <= previous_k) {
        throw ConfigError(origin, line_of(sub, time, 0), name + ".time_s",
                          "value " + format_value(sw.time_s()) +
                              " is not at a later sample than the previous switch (switches act "
                              "at sample boundaries, one per sample, in time order)");
      }
      previous_k = k;
      if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), sw.law()) == allowed.end()) {
        throw ConfigError(origin, line_of(sub, law, 0), name + ".law",
                          "law '" + sw.law() +
                              "' is not one the supervisor may select (supervisor.law)");
      }
    }
  }

  // Rules that involve more than one field.
  void cross_check(const pb::Message& msg, const pb::TextFormat::ParseInfoTree* tree,
                   const std::string& path) const {
    const auto line = [&](const char* field) {
      const pb::FieldDescriptor* f = msg.GetDescriptor()->FindFieldByName(field);
      return f ? line_of(tree, f, 0) : 0;
    };
    const auto field = [&](const char* name) { return path.empty() ? name : path + "." + name; };
    if (const auto* s = dynamic_cast<const Scenario*>(&msg)) {
      const ControllerConfig& c = s->controller();
      if (c.has_current_limit_ma() && c.current_limit_ma() > hard_current_limit_ma(*s)) {
        const pb::TextFormat::ParseInfoTree* sub =
            tree ? tree->GetTreeForNested(Scenario::descriptor()->FindFieldByName("controller"), -1)
                 : nullptr;
        throw ConfigError(origin,
                          line_of(sub, ControllerConfig::descriptor()->FindFieldByName("current_limit_ma"), 0),
                          "controller.current_limit_ma",
                          "value " + format_value(c.current_limit_ma()) +
                              " is above the supervisor's hard limit supervisor.current_limit_ma = " +
                              format_value(hard_current_limit_ma(*s)) +
                              " mA (the law's limit may only be lower)");
      }
      check_law_switches(*s, tree);
    }
    if (const auto* p = dynamic_cast<const PlantParams*>(&msg)) {
      if (p->rod_diameter_m() >= p->bore_diameter_m()) {
        throw ConfigError(origin, line("rod_diameter_m"), field("rod_diameter_m"),
                          "value " + format_value(p->rod_diameter_m()) +
                              " must be smaller than bore_diameter_m = " +
                              format_value(p->bore_diameter_m()));
      }
      if (p->return_pressure_pa() >= p->supply_pressure_pa()) {
        throw ConfigError(origin, line("return_pressure_pa"), field("return_pressure_pa"),
                          "value " + format_value(p->return_pressure_pa()) +
                              " must be below supply_pressure_pa = " +
                              format_value(p->supply_pressure_pa()));
      }
      if (std::fabs(p->initial_position_m()) >= 0.5 * p->stroke_m()) {
        throw ConfigError(origin, line("initial_position_m"), field("initial_position_m"),
                          "value " + format_value(p->initial_position_m()) +
                              " is outside the stroke (+-" + format_value(0.5 * p->stroke_m()) +
                              " m from mid-stroke)");
      }
    }
  }
};

// Nothing but white space and comments from (line, column) (1-based, the
// tokenizer's: a tab advances the column to the next multiple of 8) to the end.
bool only_space_after(const std::string& text, int line, int column) {
  std::size_t i = 0;
  for (int l = 1; l < line && i < text.size(); ++i) {
    if (text[i] == '\n') ++l;
  }
  for (int c = 1; c < column && i < text.size() && text[i] != '\n'; ++i) {
    c = text[i] == '\t' ? c + 8 - (c - 1) % 8 : c + 1;
  }
  bool comment = false;
  for (; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch == '\n') {
      comment = false;
    } else if (ch == '#') {
      comment = true;
    } else if (!comment && ch != ' ' && ch != '\t' && ch != '\r') {
      return false;
    }
  }
  return true;
}

std::string read_file(const std::string& path) {
  // A directory opens as an empty stream: it would load as every default
  // (seen: a compose volume whose host file was missing became a directory).
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path, 0, "", "is a directory, not a configuration file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, "", "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(path, 0, "", "cannot read the file");
  return ss.str();
}

void parse_into(const std::string& text, const std::string& origin, pb::Message* msg) {
  FirstErrorCollector errors;
  pb::TextFormat::ParseInfoTree tree;
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text, msg)) {
    // The parser names the token it found; at the end of the text that is
    // nothing ("Expected identifier, got: "), which tells a reader nothing.
    std::string problem = errors.message;
    if (only_space_after(text, errors.line, errors.column)) {
      std::string expected = problem.substr(0, problem.find(", got"));
      if (!expected.empty()) expected[0] = static_cast<char>(std::tolower(expected[0]));
      problem = "unexpected end of file (" + expected + ")";
    }
    throw ConfigError(origin + ":" + std::to_string(errors.line) + ":" +
                          std::to_string(errors.column),
                      0, "", problem);
  }
  Validator v{origin};
  v.check(*msg, &tree, "");
  v.cross_check(*msg, &tree, "");
}

}  // namespace

void parse_text(const std::string& text, const std::string& origin, pb::Message* msg) {
  parse_into(text, origin, msg);
}

void load_file(const std::string& path, pb::Message* msg) { parse_into(read_file(path), path, msg); }

void validate(const pb::Message& msg, const std::string& origin) {
  Validator v{origin};
  v.check(msg, nullptr, "");
  v.cross_check(msg, nullptr, "");
}

Scenario load_scenario(const std::string& path) {
  Scenario s;
  load_file(resolve_config_path(path), &s);
  return s;
}

namespace {

// Clears in `target` every repeated field that `patch` sets, at any depth of
// singular sub-messages both have, so a MergeFrom replaces those lists.
void clear_repeated_given(const pb::Message& patch, pb::Message* target) {
  const pb::Reflection* pr = patch.GetReflection();
  const pb::Reflection* tr = target->GetReflection();
  std::vector<const pb::FieldDescriptor*> given;
  pr->ListFields(patch, &given);
  for (const pb::FieldDescriptor* f : given) {
    if (f->is_repeated()) {
      tr->ClearField(target, f);
    } else if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE && tr->HasField(*target, f)) {
      clear_repeated_given(pr->GetMessage(patch, f), tr->MutableMessage(target, f));
    }
  }
}

}  // namespace

void apply_override(const std::string& text, const std::string& origin, Scenario* scenario) {
  Scenario patch;
  parse_text(text, origin, &patch);
  Scenario merged = *scenario;
  clear_repeated_given(patch, &merged);
  merged.MergeFrom(patch);
  validate(merged, origin);
  *scenario = std::move(merged);
}

void apply_gains_preset(const std::string& path, Scenario* scenario) {
  ControllerConfig preset;
  const std::string resolved = resolve_config_path(path);
  load_file(resolved, &preset);
  // The preset fills in what the scenario does not set: gains written in the
  // scenario file itself win.
  preset.MergeFrom(scenario->controller());
  *scenario->mutable_controller() = preset;
  validate(*scenario, resolved);
}

std::string gains_preset_file(const std::string& preset) {
  const std::string ext = ".pbtxt";
  const bool is_path = preset.find('/') != std::string::npos ||
                       (preset.size() > ext.size() &&
                        preset.compare(preset.size() - ext.size(), ext.size(), ext) == 0);
  return is_path ? preset : "gains/" + preset + ext;
}

std::string resolve_config_path(const std::string& name) {
  std::error_code ec;
  if (std::filesystem::exists(name, ec)) return name;  // a directory too: read_file names it
  const char* env = std::getenv("EHS_CONFIG_DIR");
  for (const std::string& dir : {std::string(env ? env : ""), std::string(EHS_CONFIG_DIR)}) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + name;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
  }
  return name;  // the caller's open will fail and name the path as given
}

}  // namespace ehs::config
