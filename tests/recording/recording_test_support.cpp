#include "tests/recording/recording_test_support.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/reflection.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "recording/record_convert.h"

namespace ehs::recording::testing {
namespace {
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

constexpr int kMaxDepth = 8;

// Distinct per field and seed, never 0 (the default of every unset number).
double value_for(std::uint64_t seed, int field_number, int index) {
  return 1.0 + static_cast<double>(seed) * 1000.0 + field_number * 10.0 + index + 0.25;
}

void fill(Message& m, std::uint64_t seed, int repeated_count, int depth) {
  if (depth > kMaxDepth) throw std::logic_error("fill_all_fields: schema too deep");
  const auto* d = m.GetDescriptor();
  const Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    const int n = f->is_repeated() ? repeated_count : 1;
    for (int k = 0; k < n; ++k) {
      const double v = value_for(seed, f->number(), k);
      const bool rep = f->is_repeated();
      switch (f->cpp_type()) {
        case FieldDescriptor::CPPTYPE_DOUBLE:
          rep ? r->AddDouble(&m, f, v) : r->SetDouble(&m, f, v);
          break;
        case FieldDescriptor::CPPTYPE_FLOAT:
          rep ? r->AddFloat(&m, f, static_cast<float>(v)) : r->SetFloat(&m, f, static_cast<float>(v));
          break;
        case FieldDescriptor::CPPTYPE_INT64:
          rep ? r->AddInt64(&m, f, static_cast<std::int64_t>(v)) : r->SetInt64(&m, f, static_cast<std::int64_t>(v));
          break;
        case FieldDescriptor::CPPTYPE_UINT64:
          rep ? r->AddUInt64(&m, f, static_cast<std::uint64_t>(v)) : r->SetUInt64(&m, f, static_cast<std::uint64_t>(v));
          break;
        case FieldDescriptor::CPPTYPE_INT32:
          rep ? r->AddInt32(&m, f, static_cast<std::int32_t>(v)) : r->SetInt32(&m, f, static_cast<std::int32_t>(v));
          break;
        case FieldDescriptor::CPPTYPE_UINT32:
          rep ? r->AddUInt32(&m, f, static_cast<std::uint32_t>(v)) : r->SetUInt32(&m, f, static_cast<std::uint32_t>(v));
          break;
        case FieldDescriptor::CPPTYPE_BOOL:
          rep ? r->AddBool(&m, f, true) : r->SetBool(&m, f, !f->default_value_bool());
          break;
        case FieldDescriptor::CPPTYPE_STRING: {
          const std::string s = f->name() + "-" + std::to_string(seed) + "-" + std::to_string(k);
          rep ? r->AddString(&m, f, s) : r->SetString(&m, f, s);
          break;
        }
        case FieldDescriptor::CPPTYPE_ENUM: {
          // The last value differs from the default (the first) in every enum here.
          const auto* e = f->enum_type();
          const auto* ev = e->value(e->value_count() - 1);
          rep ? r->AddEnum(&m, f, ev) : r->SetEnum(&m, f, ev);
          break;
        }
        case FieldDescriptor::CPPTYPE_MESSAGE: {
          Message* sub = rep ? r->AddMessage(&m, f) : r->MutableMessage(&m, f);
          fill(*sub, seed + 1, repeated_count, depth + 1);
          break;
        }
      }
    }
  }
}
}  // namespace

ScratchDir::ScratchDir() {
  const char* tmp = std::getenv("TMPDIR");
  std::string tmpl = std::string(tmp != nullptr ? tmp : "/tmp") + "/ehs_recording_test.XXXXXX";
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed: " + tmpl);
  path_ = tmpl;
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

void fill_all_fields(Message& message, std::uint64_t seed, int repeated_count) {
  fill(message, seed, repeated_count, 0);
}

std::vector<Record> one_of_each_kind(std::uint64_t seed) {
  std::vector<Record> out;
  const auto* oneof = Record::descriptor()->FindOneofByName("kind");
  for (int i = 0; i < oneof->field_count(); ++i) {
    const FieldDescriptor* f = oneof->field(i);
    if (f->number() == Record::kHeaderFieldNumber) continue;
    Record record;
    Message* sub = record.GetReflection()->MutableMessage(&record, f);
    fill_all_fields(*sub, seed + static_cast<std::uint64_t>(i));
    out.push_back(std::move(record));
  }
  return out;
}

Header full_header(std::uint64_t seed) {
  Header h;
  fill_all_fields(h, seed);
  return h;
}

std::vector<Record> sensor_records(std::size_t count, double dt) {
  std::vector<Record> out;
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    plant::SensorSample s;
    s.seq = k;
    s.t = static_cast<double>(k) * dt;
    s.x1 = 1e-3 * static_cast<double>(k);
    s.x2 = -2e-3 * static_cast<double>(k);
    s.p1 = 2.4e6 + static_cast<double>(k);
    s.p2 = 3.5e6 - static_cast<double>(k);
    out.push_back(make_record(to_record(s, 0, 0)));
  }
  return out;
}

}  // namespace ehs::recording::testing
