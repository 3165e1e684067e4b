#include "config/config_loader.h"

#include "idl/ehs_options.pb.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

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

std::string format_value(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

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
        if (f->cpp_type() != pb::FieldDescriptor::CPPTYPE_DOUBLE) continue;
        const double v = f->is_repeated() ? r->GetRepeatedDouble(msg, f, k) : r->GetDouble(msg, f);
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

  // Rules that involve more than one field.
  void cross_check(const pb::Message& msg, const pb::TextFormat::ParseInfoTree* tree,
                   const std::string& path) const {
    const auto line = [&](const char* field) {
      const pb::FieldDescriptor* f = msg.GetDescriptor()->FindFieldByName(field);
      return f ? line_of(tree, f, 0) : 0;
    };
    const auto field = [&](const char* name) { return path + "." + name; };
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

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, "", "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void parse_into(const std::string& text, const std::string& origin, pb::Message* msg) {
  FirstErrorCollector errors;
  pb::TextFormat::ParseInfoTree tree;
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text, msg)) {
    throw ConfigError(origin + ":" + std::to_string(errors.line) + ":" +
                          std::to_string(errors.column),
                      0, "", errors.message);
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
  std::ifstream direct(name);
  if (direct) return name;
  const char* env = std::getenv("EHS_CONFIG_DIR");
  for (const std::string& dir : {std::string(env ? env : ""), std::string(EHS_CONFIG_DIR)}) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + name;
    std::ifstream f(candidate);
    if (f) return candidate;
  }
  return name;  // the caller's open will fail and name the path as given
}

}  // namespace ehs::config
