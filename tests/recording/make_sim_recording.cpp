// Test helper: records one ehs-sim run, so the ehs-report CLI test has real
// recordings to read (ehs-sim itself has no --record option yet).
//
//   make_sim_recording SCENARIO LAW DURATION_S OUT [noise] [rig]
//
// Prints the in-run mean error mu (mm) with 17 digits. With `rig` the file is
// made to look like a distributed-rig recording: no ground truth, and
// synthetic DDS stamps (origin = plant publish, ages growing by hop), a
// supervisor status and one TimingStats per hop, so timing, events and the
// latency histogram have data.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "config/config_loader.h"
#include "recording/record_convert.h"
#include "recording/record_reader.h"
#include "recording/record_writer.h"
#include "recording/sim_recorder.h"
#include "sim/closed_loop.h"

namespace {
namespace rec = ehs::recording;

constexpr std::int64_t kStartNs = 1'700'000'000'000'000'000;
constexpr std::int64_t kNsPerUs = 1000;

template <typename M>
void stamp(M* m, int hop) {
  // Deterministic ages: 20..219 us per hop, so percentiles are known.
  const auto k = static_cast<std::int64_t>(m->seq());
  const std::int64_t origin = kStartNs + k * 1'000'000;
  m->set_origin_time_ns(origin);
  m->set_publish_time_ns(origin + hop * (20 + k % 200) * kNsPerUs);
}

void make_rig_like(const std::string& from, const std::string& to) {
  rec::RecordReader in(from);
  rec::Header h = in.header();
  h.set_source(rec::EHS_RIG);
  h.set_clock(rec::REAL_TIME);
  rec::RecordWriter out(to, h);
  rec::SupervisorStatus status;
  status.set_mode(rec::MODE_RUNNING);
  status.set_active_law(h.controller());
  out.write(rec::make_record(status));
  rec::Record r;
  std::uint64_t samples = 0;
  double t = 0;
  while (in.next(r)) {
    if (r.has_truth()) continue;
    if (r.has_sensor()) stamp(r.mutable_sensor(), 1), ++samples, t = r.sensor().t();
    if (r.has_filtered()) stamp(r.mutable_filtered(), 2);
    if (r.has_request()) stamp(r.mutable_request(), 3);
    if (r.has_command()) stamp(r.mutable_command(), 4);
    out.write(r);
  }
  for (const char* service : {"ehs-filter", "ehs-controller", "ehs-supervisor"}) {
    rec::TimingStats s;
    s.set_t(t);
    s.set_service(service);
    s.set_topic("ehs/loop");
    s.set_final_report(true);
    s.set_received(samples);
    s.set_on_time(samples);
    out.write(rec::make_record(s));
  }
  out.close();
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::cerr << "usage: make_sim_recording SCENARIO LAW DURATION_S OUT [noise] [rig]\n";
    return 2;
  }
  try {
    auto scenario = ehs::config::load_scenario(argv[1]);
    scenario.set_duration_s(std::strtod(argv[3], nullptr));
    bool rig = false;
    for (int i = 5; i < argc; ++i) {
      if (std::string(argv[i]) == "noise") scenario.mutable_sensor()->set_noise_enabled(true);
      if (std::string(argv[i]) == "rig") rig = true;
    }
    const std::string law = argv[2];
    const std::string out = argv[4];
    const std::string sim_file = rig ? out + ".sim" : out;
    rec::SimRunInfo info;
    info.software_version = "test";
    ehs::sim::RunResult result;
    {
      rec::RecordWriter writer(sim_file, rec::sim_header(scenario, law, info));
      rec::SimRecorder recorder(writer, scenario, law);
      ehs::sim::RunOptions options;
      options.on_sample = recorder.callback();
      result = ehs::sim::run_closed_loop(scenario, law, options);
      writer.close();
    }
    if (rig) {
      make_rig_like(sim_file, out);
      std::remove(sim_file.c_str());
    }
    std::cout.precision(17);
    std::cout << result.metrics.mean_error_mm << "\n";
  } catch (const std::exception& e) {
    std::cerr << "make_sim_recording: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
