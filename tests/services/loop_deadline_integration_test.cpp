// Where the DDS deadline of a real-time loop topic is checked
// (RigTiming.loop_readers_request_deadline): by default the writer offers it
// and counts each gap that its next write closes, and the loop reader requests
// none, so no received sample re-arms a deadline timer; asked, the reader requests it and
// counts its misses too. Either way writer and reader match. Two participants
// in this process, real-time rig file, domains 177 and 178 (one per test).
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "services/pubsub/dds_participant.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

using std::chrono::milliseconds;

config::RigConfig real_time_rig(bool readers_request, unsigned domain) {
  config::RigConfig rig;
  rig.set_clock(config::RigConfig::REAL_TIME);
  rig.set_domain_id(domain);
  rig.mutable_timing()->set_loop_readers_request_deadline(readers_request);
  return rig;
}

template <class Pred>
bool eventually(Pred pred, milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return true;
}

struct Hop {
  Hop(bool readers_request, unsigned domain)
      : rig(real_time_rig(readers_request, domain)),
        qos(config::resolve_config_path("qos/ehs_qos.xml")),
        writer_side(rig, qos, topics::kServicePlant),
        reader_side(rig, qos, topics::kServiceFilter),
        out(writer_side.publisher<msg::SensorSample>(topics::kSensorSample, TopicKind::kLoop)) {
    ReaderEvents ev;
    ev.on_deadline_missed = [this](std::uint64_t n, std::int64_t) { requested_misses.store(n); };
    in = reader_side.subscribe<msg::SensorSample>(
        topics::kSensorSample, TopicKind::kLoop,
        [this](const msg::SensorSample&, std::int64_t) { received.fetch_add(1); }, std::move(ev));
  }

  // Matched, one sample delivered, then silence for ten deadlines.
  void write_then_fall_silent() {
    ASSERT_TRUE(eventually([&] { return out->matched_readers() == 1 && in->matched_writers() == 1; },
                           milliseconds(10000)))
        << "the loop writer and reader never matched";
    out->publish(msg::SensorSample());
    ASSERT_TRUE(eventually([&] { return received.load() == 1; }, milliseconds(2000)));
    const double deadline_s = rig.timing().deadline_s();
    std::this_thread::sleep_for(milliseconds(static_cast<int>(deadline_s * 1000 * 10)));
  }

  config::RigConfig rig;
  std::string qos;
  DdsParticipant writer_side;
  DdsParticipant reader_side;
  std::unique_ptr<Publisher<msg::SensorSample>> out;
  std::unique_ptr<Subscription> in;
  std::atomic<int> received{0};
  std::atomic<std::uint64_t> requested_misses{0};
};

TEST(LoopDeadline, ByDefaultTheWriterCountsWhatItMissesAndTheReaderRequestsNone) {
  Hop hop(false, 177);
  hop.write_then_fall_silent();
  EXPECT_EQ(hop.out->offered_deadline_misses(), 0u)
      << "a silence no write has ended yet (a run's tail) was counted";
  hop.out->publish(msg::SensorSample());
  EXPECT_GE(hop.out->offered_deadline_misses(), 1u) << "ten deadlines of silence went uncounted";
  EXPECT_EQ(hop.requested_misses.load(), 0u) << "the loop reader requested the deadline";
}

TEST(LoopDeadline, AskedTheReaderRequestsItTooAndCountsItsMisses) {
  Hop hop(true, 178);
  hop.write_then_fall_silent();
  hop.out->publish(msg::SensorSample());
  EXPECT_GE(hop.out->offered_deadline_misses(), 1u);
  EXPECT_GE(hop.requested_misses.load(), 1u) << "the reader asked but counted no miss";
}

}  // namespace
}  // namespace ehs::services
