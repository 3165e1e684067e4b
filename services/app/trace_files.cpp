#include "services/app/trace_files.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/number_text.h"

namespace ehs::services {
namespace {

constexpr const char* kPlantHeader =
    "k,t,x1,x2,p1,p2,spool,spool_rate,fL,xb3,s_seq,s_t,s_x1,s_x2,s_p1,s_p2,u,source,fresh,"
    "published";
constexpr const char* kControllerHeader =
    "k,f_seq,f_t,f_x1,f_x2,f_p1,f_p2,xd,xd1,xd2,xd3,u,u_unsat,z1,z2,z3,dhat,k3,xb3dot_hat,"
    "th0,th1,th2,th3,th4,th5,th6,th7,th8";

}  // namespace

// Formats rows into an ofstream with a large buffer: a row is a memory copy,
// a write(2) every few thousand rows. Appends never throw (they run in the
// loop, on DDS threads); close() reports a failed write.
class CsvOut {
 public:
  explicit CsvOut(const std::string& path) : path_(path), buffer_(kBufferBytes) {
    out_.rdbuf()->pubsetbuf(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    out_.open(path);
    if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  }
  void num(double v) { sep() << ExactNumber(v).c_str(); }
  void count(unsigned long long v) { sep() << v; }
  void end() {
    out_ << '\n';
    first_ = true;
  }
  void line(const char* text) { out_ << text << '\n'; }
  void close() {
    out_.flush();
    if (!out_) throw std::runtime_error(path_ + ": write failed");
  }

 private:
  std::ostream& sep() {
    if (!first_) out_ << ',';
    first_ = false;
    return out_;
  }
  static constexpr std::size_t kBufferBytes = 1 << 18;
  std::string path_;
  std::vector<char> buffer_;
  std::ofstream out_;
  bool first_ = true;
};

namespace {

// Splits one CSV line into numbers; checks the field count.
class CsvIn {
 public:
  explicit CsvIn(const std::string& path, const char* header) : path_(path), in_(path) {
    if (!in_) throw std::runtime_error(path + ": cannot open");
    std::string first;
    std::getline(in_, first);
    if (first != header) throw std::runtime_error(path + ": not a trace of the expected kind");
  }
  bool next(std::size_t fields) {
    std::string line;
    if (!std::getline(in_, line)) return false;
    ++line_no_;
    values_.clear();
    const char* p = line.c_str();
    while (*p != '\0') {
      char* end = nullptr;
      values_.push_back(std::strtod(p, &end));
      if (end == p) break;
      p = (*end == ',') ? end + 1 : end;
    }
    if (values_.size() != fields) {
      throw std::runtime_error(path_ + ":" + std::to_string(line_no_ + 1) + ": expected " +
                               std::to_string(fields) + " fields, got " +
                               std::to_string(values_.size()));
    }
    at_ = 0;
    return true;
  }
  double num() { return values_[at_++]; }
  unsigned long long count() { return static_cast<unsigned long long>(values_[at_++]); }

 private:
  std::string path_;
  std::ifstream in_;
  std::vector<double> values_;
  std::size_t at_ = 0;
  int line_no_ = 0;
};

constexpr std::size_t kPlantFields = 20;
constexpr std::size_t kControllerFields = 28;

}  // namespace

PlantTraceWriter::PlantTraceWriter(const std::string& path)
    : path_(path), out_(std::make_unique<CsvOut>(path)) {
  out_->line(kPlantHeader);
}

PlantTraceWriter::~PlantTraceWriter() = default;

void PlantTraceWriter::append(const PlantTraceRow& r) {
  out_->count(r.k);
  out_->num(r.t);
  out_->num(r.truth.x1);
  out_->num(r.truth.x2);
  out_->num(r.truth.p1);
  out_->num(r.truth.p2);
  out_->num(r.truth.spool_ma);
  out_->num(r.truth.spool_rate_ma_per_s);
  out_->num(r.load_force_n);
  out_->num(r.true_xb3);
  out_->count(r.sensor.seq);
  out_->num(r.sensor.t);
  out_->num(r.sensor.x1);
  out_->num(r.sensor.x2);
  out_->num(r.sensor.p1);
  out_->num(r.sensor.p2);
  out_->num(r.u_applied_ma);
  out_->count(r.source);
  out_->count(r.fresh ? 1 : 0);
  out_->count(r.published ? 1 : 0);
  out_->end();
}

void PlantTraceWriter::close() { out_->close(); }

std::vector<PlantTraceRow> read_plant_trace(const std::string& path) {
  CsvIn in(path, kPlantHeader);
  std::vector<PlantTraceRow> rows;
  while (in.next(kPlantFields)) {
    PlantTraceRow r;
    r.k = in.count();
    r.t = in.num();
    r.truth.x1 = in.num();
    r.truth.x2 = in.num();
    r.truth.p1 = in.num();
    r.truth.p2 = in.num();
    r.truth.spool_ma = in.num();
    r.truth.spool_rate_ma_per_s = in.num();
    r.load_force_n = in.num();
    r.true_xb3 = in.num();
    r.sensor.seq = in.count();
    r.sensor.t = in.num();
    r.sensor.x1 = in.num();
    r.sensor.x2 = in.num();
    r.sensor.p1 = in.num();
    r.sensor.p2 = in.num();
    r.u_applied_ma = in.num();
    r.source = static_cast<std::uint32_t>(in.count());
    r.fresh = in.count() != 0;
    r.published = in.count() != 0;
    rows.push_back(r);
  }
  return rows;
}

ControllerTraceWriter::ControllerTraceWriter(const std::string& path)
    : path_(path), out_(std::make_unique<CsvOut>(path)) {
  out_->line(kControllerHeader);
}

ControllerTraceWriter::~ControllerTraceWriter() = default;

void ControllerTraceWriter::append(const ControllerTraceRow& r) {
  out_->count(r.k);
  out_->count(r.filtered.seq);
  out_->num(r.filtered.t);
  out_->num(r.filtered.x1);
  out_->num(r.filtered.x2);
  out_->num(r.filtered.p1);
  out_->num(r.filtered.p2);
  out_->num(r.reference.xd);
  out_->num(r.reference.xd1);
  out_->num(r.reference.xd2);
  out_->num(r.reference.xd3);
  out_->num(r.output.u_ma);
  out_->num(r.output.u_unsaturated_ma);
  const control::ControlTelemetry& t = r.output.telemetry;
  out_->num(t.z1);
  out_->num(t.z2);
  out_->num(t.z3);
  out_->num(t.dhat);
  out_->num(t.k3);
  out_->num(t.xb3dot_hat);
  for (double th : t.theta) out_->num(th);
  out_->end();
}

void ControllerTraceWriter::close() { out_->close(); }

std::vector<ControllerTraceRow> read_controller_trace(const std::string& path) {
  CsvIn in(path, kControllerHeader);
  std::vector<ControllerTraceRow> rows;
  while (in.next(kControllerFields)) {
    ControllerTraceRow r;
    r.k = in.count();
    r.filtered.seq = in.count();
    r.filtered.t = in.num();
    r.filtered.x1 = in.num();
    r.filtered.x2 = in.num();
    r.filtered.p1 = in.num();
    r.filtered.p2 = in.num();
    r.reference.xd = in.num();
    r.reference.xd1 = in.num();
    r.reference.xd2 = in.num();
    r.reference.xd3 = in.num();
    r.output.u_ma = in.num();
    r.output.u_unsaturated_ma = in.num();
    control::ControlTelemetry& t = r.output.telemetry;
    t.z1 = in.num();
    t.z2 = in.num();
    t.z3 = in.num();
    t.dhat = in.num();
    t.k3 = in.num();
    t.xb3dot_hat = in.num();
    for (double& th : t.theta) th = in.num();
    rows.push_back(r);
  }
  return rows;
}

}  // namespace ehs::services
