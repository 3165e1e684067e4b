// Test helper: records one ehs-sim run, so the ehs-report CLI test has real
// recordings of chosen lengths to read.
//
//   make_sim_recording SCENARIO LAW DURATION_S OUT [noise] [rig]
//
// Prints the in-run mean error mu (mm) with 17 digits. With `rig` the file is
// made to look like a distributed-rig recording: no ground truth, and
// synthetic DDS stamps (origin = plant publish, ages growing by hop; log
// time = publish time), a
// supervisor status and one TimingStats per hop, so timing, events and the
// latency histogram have data.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "config/config_loader.h"
#include "recording/run_recording.h"
#include "recording/run_writer.h"
#include "recording/sim_recorder.h"
#include "sim/closed_loop.h"

namespace {

namespace rec = ehs::recording;
namespace msg = ehs::msg;

constexpr std::int64_t kStartNs = 1'700'000'000'000'000'000;
constexpr std::int64_t kNsPerUs = 1000;

// Deterministic ages: 20..219 us per hop, so percentiles are known.
void stamp(msg::SampleStamp& s, int hop) {
  const auto k = static_cast<std::int64_t>(s.seq());
  const std::int64_t origin = kStartNs + k * 1'000'000;
  s.origin_time_ns(origin);
  s.publish_time_ns(origin + hop * (20 + k % 200) * kNsPerUs);
}

template <class M>
void copy_stamped(const rec::Recording& in, rec::RunWriter& out, int hop) {
  for (auto d : in.all<M>()) {
    stamp(d.msg.stamp(), hop);
    out.write(d.msg, static_cast<std::uint64_t>(d.msg.stamp().publish_time_ns()));
  }
}

void make_rig_like(const std::string& from, const std::string& to) {
  const rec::Recording in = rec::read_recording(from);
  rec::RunInfo info = in.info;
  info.source = rec::kSourceRig;
  info.clock = rec::kClockRealTime;
  std::vector<rec::ConfigFile> files;
  for (const auto& a : in.file.attachments) files.push_back({a.name, a.data});
  rec::RunWriter out(to, info, in.parameters, files);
  msg::SupervisorStatus status;
  status.mode(msg::MODE_RUNNING);
  status.active_law(msg::LAW_NARC);
  out.write(status, kStartNs);
  copy_stamped<msg::SensorSample>(in, out, 1);  // no ground truth: a real rig has none
  copy_stamped<msg::FilteredState>(in, out, 2);
  copy_stamped<msg::ValveRequest>(in, out, 3);
  copy_stamped<msg::ValveCommand>(in, out, 4);
  const auto samples = in.all<msg::SensorSample>().size();
  for (const char* service : {"ehs-filter", "ehs-controller", "ehs-supervisor"}) {
    msg::TimingStats s;
    s.service(service);
    s.topic("ehs/loop");
    s.final_report(true);
    s.received(samples);
    s.on_time(samples);
    out.write(s, kStartNs + 2'000'000'000);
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
      rec::RunWriter writer(sim_file, rec::sim_run_info(scenario, law, info),
                            rec::parameter_set(scenario, law), rec::scenario_files(scenario));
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
