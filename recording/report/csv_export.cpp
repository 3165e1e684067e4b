#include "recording/report/csv_export.h"

#include "common/number_text.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

namespace ehs::recording::report {
namespace {
using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;


// Quotes a string cell when it holds a separator, a quote or a line break (RFC 4180).
std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string scalar(const Message& m, const FieldDescriptor* f, int index) {
  const Reflection* r = m.GetReflection();
  const bool rep = f->is_repeated();
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return exact_number(rep ? r->GetRepeatedDouble(m, f, index) : r->GetDouble(m, f));
    case FieldDescriptor::CPPTYPE_FLOAT:
      return exact_number(rep ? r->GetRepeatedFloat(m, f, index) : r->GetFloat(m, f));
    case FieldDescriptor::CPPTYPE_INT64:
      return std::to_string(rep ? r->GetRepeatedInt64(m, f, index) : r->GetInt64(m, f));
    case FieldDescriptor::CPPTYPE_UINT64:
      return std::to_string(rep ? r->GetRepeatedUInt64(m, f, index) : r->GetUInt64(m, f));
    case FieldDescriptor::CPPTYPE_INT32:
      return std::to_string(rep ? r->GetRepeatedInt32(m, f, index) : r->GetInt32(m, f));
    case FieldDescriptor::CPPTYPE_UINT32:
      return std::to_string(rep ? r->GetRepeatedUInt32(m, f, index) : r->GetUInt32(m, f));
    case FieldDescriptor::CPPTYPE_BOOL:
      return (rep ? r->GetRepeatedBool(m, f, index) : r->GetBool(m, f)) ? "1" : "0";
    case FieldDescriptor::CPPTYPE_ENUM:
      return (rep ? r->GetRepeatedEnum(m, f, index) : r->GetEnum(m, f))->name();
    case FieldDescriptor::CPPTYPE_STRING:
      return quoted(rep ? r->GetRepeatedString(m, f, index) : r->GetString(m, f));
    case FieldDescriptor::CPPTYPE_MESSAGE: break;
  }
  return "";
}

// A column: a path of fields from the record kind's message, and for a
// repeated scalar the element index.
struct Column {
  std::string name;
  std::vector<const FieldDescriptor*> path;
  int index = -1;
};

void columns_of(const Descriptor* d, const std::string& prefix,
                std::vector<const FieldDescriptor*> path, const std::vector<int>& repeated_sizes,
                std::size_t& repeated_slot, std::vector<Column>& out) {
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    auto p = path;
    p.push_back(f);
    const std::string name = prefix + f->name();
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !f->is_repeated()) {
      columns_of(f->message_type(), name + ".", p, repeated_sizes, repeated_slot, out);
    } else if (f->is_repeated()) {
      // Repeated messages do not occur in data records; they export as a count.
      const int n = repeated_sizes[repeated_slot++];
      for (int k = 0; k < n; ++k) out.push_back({name + "_" + std::to_string(k), p, k});
    } else {
      out.push_back({name, p, -1});
    }
  }
}

// Widest size of every repeated field (depth-first, schema order) over the records.
void repeated_widths(const Descriptor* d, const std::vector<const Message*>& msgs,
                     std::vector<int>& out) {
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !f->is_repeated()) {
      std::vector<const Message*> subs;
      for (const Message* m : msgs) subs.push_back(&m->GetReflection()->GetMessage(*m, f));
      repeated_widths(f->message_type(), subs, out);
    } else if (f->is_repeated()) {
      int widest = 0;
      for (const Message* m : msgs) widest = std::max(widest, m->GetReflection()->FieldSize(*m, f));
      out.push_back(f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE ? 0 : widest);
    }
  }
}

std::string cell(const Message& root, const Column& c) {
  const Message* m = &root;
  for (std::size_t i = 0; i + 1 < c.path.size(); ++i) {
    if (!m->GetReflection()->HasField(*m, c.path[i])) return "";
    m = &m->GetReflection()->GetMessage(*m, c.path[i]);
  }
  const FieldDescriptor* f = c.path.back();
  if (c.index >= 0) {
    return c.index < m->GetReflection()->FieldSize(*m, f) ? scalar(*m, f, c.index) : "";
  }
  return m->GetReflection()->HasField(*m, f) ? scalar(*m, f, -1) : "";
}

}  // namespace

std::size_t write_csv(const Recording& recording, Record::KindCase kind, std::ostream& out) {
  const FieldDescriptor* kind_field = Record::descriptor()->FindFieldByNumber(static_cast<int>(kind));
  const Descriptor* d = kind_field->message_type();
  std::vector<const Message*> msgs;
  for (const Record& r : recording.records) {
    if (r.kind_case() == kind) msgs.push_back(&r.GetReflection()->GetMessage(r, kind_field));
  }
  std::vector<int> widths;
  repeated_widths(d, msgs, widths);
  std::vector<Column> cols;
  std::size_t slot = 0;
  columns_of(d, "", {}, widths, slot, cols);

  for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i].name;
  out << "\n";
  for (const Message* m : msgs) {
    for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cell(*m, cols[i]);
    out << "\n";
  }
  return msgs.size();
}

}  // namespace ehs::recording::report
