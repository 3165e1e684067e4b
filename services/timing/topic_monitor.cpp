#include "services/timing/topic_monitor.h"

#include <cstdio>
#include <utility>

namespace ehs::services {
namespace {
constexpr double kNsPerUs = 1e3;
constexpr double kP50 = 0.50;
constexpr double kP99 = 0.99;
constexpr double kP999 = 0.999;
}  // namespace

TopicMonitor::TopicMonitor(std::string topic, TimingThresholds thresholds,
                           std::int64_t watchdog_period_ns, std::string producer,
                           SequenceWindow window)
    : topic_(std::move(topic)),
      classifier_(thresholds),
      watchdog_(watchdog_period_ns),
      pairing_(topic_, std::move(producer)),
      sequence_(window),
      run_(window.ahead) {}

void TopicMonitor::restart_sequence() {
  sequence_.restart();
  classifier_.restart();
}

bool TopicMonitor::take_new_run() {
  const bool began = new_run_;
  new_run_ = false;
  return began;
}

Arrival TopicMonitor::on_sample(const msg::SampleStamp& stamp, std::int64_t receive_ns) {
  switch (run_.check(stamp.run_id(), stamp.seq())) {
    case RunVerdict::kOtherRun: return Arrival::kOutOfSequence;
    case RunVerdict::kNewRun:
      restart_sequence();
      new_run_ = true;
      break;
    case RunVerdict::kSameRun: break;
  }
  if (sequence_.check(stamp.seq(), stamp.sample_time_s(), receive_ns) !=
      SequenceVerdict::kAccepted) {
    return Arrival::kOutOfSequence;
  }
  const Arrival a = classifier_.classify(stamp.seq(), stamp.origin_time_ns(), receive_ns);
  if (a != Arrival::kDuplicate) {
    watchdog_.on_arrival(receive_ns);
    ages_.add(receive_ns - stamp.origin_time_ns());
  }
  return a;
}

msg::TimingStats TopicMonitor::report(const std::string& service, std::int64_t now_ns,
                                      bool final_report) const {
  msg::TimingStats s;
  s.service(service);
  s.topic(topic_);
  s.publish_time_ns(now_ns);
  s.final_report(final_report);
  const ArrivalCounts& c = classifier_.counts();
  s.received(c.received);
  s.on_time(c.on_time);
  s.late(c.late);
  s.too_late(c.too_late);
  s.lost(c.lost);
  s.duplicate(c.duplicate);
  s.watchdog_misses(watchdog_.misses());
  s.deadline_misses(deadline_misses_);
  s.liveliness_lost(liveliness_lost_);
  s.overruns(overruns_);
  s.rejected(rejected_);
  s.foreign(pairing_.foreign_samples());
  s.out_of_sequence(sequence_.rejected() + run_.other_run_samples());
  const std::string& who = pairing_.foreign_writer();
  s.foreign_writer(who.size() <= 127 ? who : who.substr(0, 127));
  s.latency_p50_us(static_cast<double>(ages_.percentile_ns(kP50)) / kNsPerUs);
  s.latency_p99_us(static_cast<double>(ages_.percentile_ns(kP99)) / kNsPerUs);
  s.latency_p999_us(static_cast<double>(ages_.percentile_ns(kP999)) / kNsPerUs);
  s.latency_max_us(static_cast<double>(ages_.max_ns()) / kNsPerUs);
  return s;
}

std::string describe(const msg::TimingStats& s) {
  char line[512];
  std::snprintf(line, sizeof line,
                "%s @ %s: %llu received, %llu on time, %llu late, %llu too late, %llu lost, "
                "%llu duplicate, %llu rejected; watchdog misses %llu, DDS deadline misses %llu requested / "
                "%llu offered, liveliness "
                "lost %llu, overruns %llu; age p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max "
                "%.1f us",
                s.topic().c_str(), s.service().c_str(),
                static_cast<unsigned long long>(s.received()),
                static_cast<unsigned long long>(s.on_time()),
                static_cast<unsigned long long>(s.late()),
                static_cast<unsigned long long>(s.too_late()),
                static_cast<unsigned long long>(s.lost()),
                static_cast<unsigned long long>(s.duplicate()),
                static_cast<unsigned long long>(s.rejected()),
                static_cast<unsigned long long>(s.watchdog_misses()),
                static_cast<unsigned long long>(s.deadline_misses()),
                static_cast<unsigned long long>(s.offered_deadline_misses()),
                static_cast<unsigned long long>(s.liveliness_lost()),
                static_cast<unsigned long long>(s.overruns()), s.latency_p50_us(),
                s.latency_p99_us(), s.latency_p999_us(), s.latency_max_us());
  std::string out = line;
  if (s.out_of_sequence() > 0) {
    out += "; " + std::to_string(s.out_of_sequence()) +
           " out of sequence rejected (a jump beyond the window or a stamp far from the plant time)";
  }
  if (s.foreign() > 0) {
    out += "; " + std::to_string(s.foreign()) + " foreign samples ignored, the newest " +
           s.foreign_writer().to_string();
  }
  return out;
}

}  // namespace ehs::services
