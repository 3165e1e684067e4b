#pragma once
// Decodes any recorded message from its channel's ros2msg schema, without the
// generated C++ types: what `ehs-report csv` and the JSON dump of a recording
// (the field-for-field comparison with Python's mcap-ros2-support) need for
// every topic, including topics this build has no code for. Classic CDR,
// little endian (encapsulation 00 01), alignment from the start of the body.

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace ehs::recording {

using FieldValue = std::variant<std::uint64_t, std::int64_t, double, bool, std::string>;

struct DecodedField {
  std::string name;  // "stamp.seq", "theta_3"
  FieldValue value;
};

class Ros2MsgDecoder {
 public:
  // Throws std::invalid_argument naming the line for a schema it cannot read.
  explicit Ros2MsgDecoder(std::string_view schema_text);

  // Field names in schema order, nested structs flattened, arrays as name_i.
  std::vector<std::string> field_names() const;
  // The same with each field's ros2msg type ("uint64", "float64", "string", ...).
  std::vector<std::pair<std::string, std::string>> field_types() const;

  // Throws std::runtime_error when the bytes are not a complete message.
  std::vector<DecodedField> decode(std::string_view cdr) const;

 private:
  struct Field {
    std::string type, name;
    int count = 0;  // 0 = scalar, N = fixed array
  };
  struct Type {
    std::string name;
    std::vector<Field> fields;
  };
  const Type& type_named(const std::string& name) const;
  std::vector<Type> types_;  // [0] = the message itself
};

// 17 significant digits for doubles, so a value survives text exactly.
std::string to_text(const FieldValue& v);

}  // namespace ehs::recording
