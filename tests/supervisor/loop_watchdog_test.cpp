// The rig supervisor's loop watchdog on the wall clock (supervisor/loop_watchdog.h)
// and what RigSupervisor does with its verdicts: a plant or filter that stops
// publishing latches FAULT with its own cause within a bounded wall time, and
// start is refused with it (issue 11, finding 3). Wall time is injected.
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "supervisor/loop_watchdog.h"
#include "supervisor/rig_supervisor.h"
#include "scripted_rig.h"
#include "supervisor_script.h"

namespace ehs::supervisor {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kT = kMs;  // the sample period
constexpr std::int64_t kResend = 20 * kMs;  // RigTiming.lockstep_resend_s

LoopWatchdogSettings settings(bool lockstep, std::uint64_t samples = 0) {
  return {lockstep, kT, 10 * kT, 10 * kT, samples};
}

// Polls every period from `from` to `to` (inclusive); returns the first wall
// time at which `lost` held, or -1.
template <class Lost>
std::int64_t first_verdict(LoopWatchdog& w, std::int64_t from, std::int64_t to, Lost lost) {
  for (std::int64_t now = from; now <= to; now += kT) {
    w.poll(now);
    if (lost()) return now;
  }
  return -1;
}

TEST(LoopWatchdog, RealTimePlantThatStopsIsLostAfterTheBoundConfirmedAPeriodLater) {
  LoopWatchdog w(settings(false));
  for (std::uint64_t k = 0; k < 50; ++k) {
    w.on_sensor(k, static_cast<std::int64_t>(k) * kT);
    w.on_answered(k, static_cast<std::int64_t>(k) * kT);
    w.poll(static_cast<std::int64_t>(k) * kT);
    ASSERT_TRUE(w.plant_lost().empty()) << k;
  }
  const std::int64_t last = 49 * kT;
  const std::int64_t at = first_verdict(w, last, last + 100 * kT, [&] { return !w.plant_lost().empty(); });
  // Past 10 periods at one poll, still past at the next: 12 periods.
  EXPECT_EQ(at, last + 12 * kT);
  EXPECT_EQ(w.plant_lost(), "plant lost: no sensor sample for 12.0 ms of wall time after sample 49");
  // The plant is heard again: the verdict clears at the next poll.
  w.on_sensor(50, at + kT);
  EXPECT_TRUE(w.poll(at + kT));
  EXPECT_TRUE(w.plant_lost().empty());
}

TEST(LoopWatchdog, ControlCaseAPlantThatKeepsPublishingIsNeverLost) {
  LoopWatchdog w(settings(false));
  // Jitter up to 9 periods between samples never trips a bound of 10.
  std::int64_t now = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const std::int64_t gap = static_cast<std::int64_t>(k % 9 + 1) * kT;
    now += gap;
    w.on_sensor(k, now);
    w.on_answered(k, now);
    for (std::int64_t p = now; p < now + gap; p += kT) w.poll(p);
    ASSERT_TRUE(w.plant_lost().empty()) << k;
  }
}

TEST(LoopWatchdog, ADelayedPollAloneIsNotAVerdict) {
  // The supervisor itself was descheduled for 30 ms: its first poll after it
  // is past the bound, but the sample queued meanwhile arrives before the
  // confirming poll.
  LoopWatchdog w(settings(false));
  w.on_sensor(0, 0);
  w.on_answered(0, 0);
  w.poll(30 * kT);
  EXPECT_TRUE(w.plant_lost().empty());
  w.on_sensor(1, 30 * kT + kT / 2);
  w.poll(31 * kT);
  EXPECT_TRUE(w.plant_lost().empty());
}

TEST(LoopWatchdog, LockstepPlantOwesASampleOnlyOnceItsNewestWasAnswered) {
  LoopWatchdog w(settings(true));
  w.on_sensor(0, 0);
  // Waiting for the controller (not answered) is not the plant's fault.
  EXPECT_EQ(first_verdict(w, 0, 100 * kT, [&] { return !w.plant_lost().empty(); }), -1);
  w.on_answered(0, 100 * kT);
  EXPECT_EQ(first_verdict(w, 100 * kT, 200 * kT, [&] { return !w.plant_lost().empty(); }),
            112 * kT);
}

TEST(LoopWatchdog, NothingIsOwedAfterTheRunsLastSample) {
  LoopWatchdog w(settings(true, 3));
  for (std::uint64_t k = 0; k < 3; ++k) {
    w.on_sensor(k, static_cast<std::int64_t>(k) * kT);
    w.on_answered(k, static_cast<std::int64_t>(k) * kT);
  }
  EXPECT_EQ(first_verdict(w, 2 * kT, 200 * kT, [&] { return !w.plant_lost().empty(); }), -1);
}

TEST(LoopWatchdog, RealTimeTailOfTheRunMayBeSkippedByAnOverrun) {
  // 100 samples; the plant overran at the end and published up to 89 only:
  // within plant_lost (10 periods) of the end, nothing is owed...
  LoopWatchdog end(settings(false, 100));
  end.on_sensor(89, 0);
  end.on_answered(89, 0);
  EXPECT_EQ(first_verdict(end, 0, 200 * kT, [&] { return !end.plant_lost().empty(); }), -1);
  // ...further from it, a plant that stops is lost.
  LoopWatchdog mid(settings(false, 100));
  mid.on_sensor(88, 0);
  mid.on_answered(88, 0);
  EXPECT_EQ(first_verdict(mid, 0, 200 * kT, [&] { return !mid.plant_lost().empty(); }), 12 * kT);
}

TEST(LoopWatchdog, FilterThatStopsIsLostOnlyOnceHeard) {
  LoopWatchdog w(settings(false));
  // Never heard: its start-up is not this watchdog's business.
  for (std::uint64_t k = 0; k < 30; ++k) {
    w.on_sensor(k, static_cast<std::int64_t>(k) * kT);
    w.poll(static_cast<std::int64_t>(k) * kT);
  }
  EXPECT_TRUE(w.filter_lost().empty());
  // Heard, keeping up: fine; then it stops while sensor samples keep coming.
  std::int64_t now = 30 * kT;
  for (std::uint64_t k = 30; k < 60; ++k, now += kT) {
    w.on_sensor(k, now);
    w.on_filtered(k, now + kT / 4);
    w.poll(now + kT / 2);
    ASSERT_TRUE(w.filter_lost().empty()) << k;
  }
  std::int64_t at = -1;
  for (std::uint64_t k = 60; k < 100 && at < 0; ++k, now += kT) {
    w.on_sensor(k, now);
    w.poll(now + kT / 2);
    if (!w.filter_lost().empty()) at = now + kT / 2;
  }
  // Sample 60 (60 ms) is the first left unfiltered: past 10 ms at the poll of
  // 70.5 ms, confirmed at 71.5.
  EXPECT_EQ(at, 71 * kT + kT / 2);
  EXPECT_EQ(w.filter_lost().rfind("filter lost: no filtered state for 11.5 ms", 0), 0u)
      << w.filter_lost();
  EXPECT_TRUE(w.plant_lost().empty());
}

// Lockstep with re-sends known: a pending sample not re-sent for 3 re-send
// intervals (60 ms, above the 10 ms plant bound) is the plant lost.
LoopWatchdogSettings with_resends(bool lockstep) {
  LoopWatchdogSettings s = settings(lockstep);
  if (lockstep) s.pending_lost_ns = 3 * kResend;
  return s;
}

// Seen in CI over UDP: a lockstep plant killed between its sends of sample
// 2055 reached the supervisor but not the filter; the pending sample owed
// nothing, so "filter lost" fired. A live plant re-sends a pending sample
// every resend interval: one that sends no re-send is lost, and the filter
// is judged only on a sample the plant sent again (its second chance).
TEST(LoopWatchdog, LockstepPendingSampleThatIsNeverReSentIsThePlantLostNotTheFilter) {
  for (bool resent : {false, true}) {
    SCOPED_TRACE(resent ? "control: the plant re-sends, the filter is dead" : "the plant died");
    LoopWatchdog w(with_resends(true));
    for (std::uint64_t k = 0; k < 50; ++k) {
      const std::int64_t at = static_cast<std::int64_t>(k) * kT;
      w.on_sensor(k, at);
      w.on_filtered(k, at);
      w.on_answered(k, at);
    }
    const std::int64_t sent = 50 * kT;
    w.on_sensor(50, sent);  // heard by the supervisor, never by the filter
    std::int64_t at = -1;
    for (std::int64_t now = sent; now <= sent + 200 * kT && at < 0; now += kT) {
      if (resent && now > sent && (now - sent) % kResend == 0) w.on_sensor(50, now);
      w.poll(now);
      if (!w.plant_lost().empty() || !w.filter_lost().empty()) at = now;
    }
    ASSERT_GE(at, 0);
    if (resent) {
      EXPECT_TRUE(w.plant_lost().empty()) << w.plant_lost();
      // Owed since the sample (50 ms), judged once re-sent (70): past 10 ms, confirmed a period later.
      EXPECT_EQ(w.filter_lost().rfind("filter lost: no filtered state for 21.0 ms", 0), 0u)
          << w.filter_lost();
      EXPECT_EQ(at, sent + kResend + kT);
    } else {
      EXPECT_TRUE(w.filter_lost().empty()) << w.filter_lost();
      EXPECT_EQ(w.plant_lost(), "plant lost: no sensor sample for 62.0 ms of wall time after sample 50");
      EXPECT_EQ(at, sent + 3 * kResend + 2 * kT);
    }
  }
}

TEST(LoopWatchdog, ControlCaseALockstepPlantThatReSendsWhileTheControllerWaitsIsNotLost) {
  LoopWatchdog w(with_resends(true));
  w.on_sensor(0, 0);
  w.on_filtered(0, 0);
  // Waiting 1 s for the controller: the plant re-sends (the stall is not its fault).
  for (std::int64_t now = 0; now <= 1000 * kMs; now += kT) {
    if (now % kResend == 0) {
      w.on_sensor(0, now);
      w.on_filtered(0, now + kT / 2);
    }
    w.poll(now);
    ASSERT_TRUE(w.plant_lost().empty()) << now;
    ASSERT_TRUE(w.filter_lost().empty()) << now;
  }
  EXPECT_TRUE(w.plant_sent_after(1000 * kMs - 1));
  // It stops re-sending: past three re-send intervals, confirmed a period later.
  const std::int64_t last = 1000 * kMs;
  EXPECT_EQ(first_verdict(w, last, last + 200 * kT, [&] { return !w.plant_lost().empty(); }),
            last + 3 * kResend + 2 * kT);
  EXPECT_FALSE(w.plant_sent_after(last));
}

TEST(LoopWatchdog, RealTimePlantKilledBetweenItsSendsIsLostNotTheFilter) {
  // The filter's bound (10 T here, 18 by default) is shorter than the plant's
  // (50 by default): a plant whose last sample reached only the supervisor
  // must not be named "filter lost" first.
  LoopWatchdogSettings s = settings(false);
  s.plant_lost_ns = 50 * kT;
  for (bool plant_alive : {false, true}) {
    SCOPED_TRACE(plant_alive ? "control: the filter died" : "the plant died");
    LoopWatchdog w(s);
    std::int64_t now = 0;
    for (std::uint64_t k = 0; k < 50; ++k, now += kT) {
      w.on_sensor(k, now);
      w.on_filtered(k, now);
      w.on_answered(k, now);
      w.poll(now);
    }
    w.on_sensor(50, now);  // never filtered
    w.on_answered(50, now);
    std::uint64_t k = 51;
    std::int64_t at = -1;
    for (const std::int64_t from = now; now <= from + 100 * kT && at < 0; now += kT) {
      if (plant_alive) {
        w.on_sensor(k, now);
        w.on_answered(k++, now);
      }
      w.poll(now);
      if (!w.plant_lost().empty() || !w.filter_lost().empty()) at = now;
    }
    ASSERT_GE(at, 0);
    if (plant_alive) {
      EXPECT_TRUE(w.plant_lost().empty());
      EXPECT_EQ(w.filter_lost().rfind("filter lost", 0), 0u) << w.filter_lost();
    } else {
      EXPECT_TRUE(w.filter_lost().empty()) << w.filter_lost();
      EXPECT_EQ(w.plant_lost().rfind("plant lost: no sensor sample", 0), 0u) << w.plant_lost();
    }
  }
}

TEST(LoopWatchdog, OffWithoutAPeriod) {
  LoopWatchdog w(LoopWatchdogSettings{false, 0, 0, 0, 0});
  w.on_sensor(0, 0);
  w.on_answered(0, 0);
  w.on_filtered(0, 0);
  w.on_sensor(1, 0);
  EXPECT_FALSE(w.poll(1'000'000 * kT));
  EXPECT_TRUE(w.plant_lost().empty());
  EXPECT_TRUE(w.filter_lost().empty());
}

// RigSupervisor with the watchdog on (period 1 ms, defaults of 10 periods).
struct Rig : test::ScriptedRig {
  explicit Rig(bool lockstep)
      : ScriptedRig(RigTimingSettings{lockstep, 500 * kMs, 0.1, kT, 100000, 0, kResend}) {}
};

// The bound with the default config: real time 50 T; lockstep at least the
// stall bound (500 ms here).
std::int64_t lost_bound(bool lockstep) { return lockstep ? 500 * kMs : 50 * kT; }

TEST(RigSupervisorLoopWatchdog, DeadPlantLatchesPlantLostWithinTheBoundAndStartIsRefusedWithIt) {
  for (bool lockstep : {true, false}) {
    SCOPED_TRACE(lockstep ? "lockstep" : "real time");
    Rig r(lockstep);
    r.run(0, 200);
    ASSERT_EQ(r.rig.mode(), Mode::kRunning);
    const std::int64_t took = r.until_fault(1000 * kMs);
    ASSERT_GE(took, 0) << "no fault";
    EXPECT_GE(took, lost_bound(lockstep));
    EXPECT_LE(took, lost_bound(lockstep) + 10 * kMs);
    const std::string reason = r.rig.fault_reason();
    EXPECT_EQ(reason.rfind("plant lost: no sensor sample for", 0), 0u) << reason;
    EXPECT_NE(reason.find("after sample 199 at t=0.199 s"), std::string::npos) << reason;
    EXPECT_EQ(reason.find("valve request"), std::string::npos) << reason;
    EXPECT_TRUE(r.rig.safe_state());
    EXPECT_NE(r.rig.status().fault_history.find("plant lost"), std::string::npos);
    // reset, arm, start: start is refused and says why (the plant is still gone).
    const std::size_t before = r.out.acks.size();
    for (CommandKind k : {CommandKind::kStart, CommandKind::kReset, CommandKind::kArm,
                          CommandKind::kStart}) {
      r.command(k);
      r.now += 25 * kMs;  // the idle command wait
      r.rig.poll(r.now);
    }
    ASSERT_EQ(r.out.acks.size(), before + 4);
    const RigAck& first_start = r.out.acks[before];
    EXPECT_FALSE(first_start.accepted);
    EXPECT_NE(first_start.reason.find("fault latched (plant lost"), std::string::npos)
        << first_start.reason;
    EXPECT_TRUE(r.out.acks[before + 1].accepted);  // reset: to INIT, no measurement
    EXPECT_EQ(r.out.acks[before + 1].mode_after, Mode::kInit);
    EXPECT_FALSE(r.out.acks[before + 2].accepted);
    EXPECT_NE(r.out.acks[before + 2].reason.find("plant lost"), std::string::npos)
        << r.out.acks[before + 2].reason;
    EXPECT_FALSE(r.out.acks[before + 3].accepted);
    EXPECT_NE(r.out.acks[before + 3].reason.find("plant lost"), std::string::npos)
        << r.out.acks[before + 3].reason;
  }
}

TEST(RigSupervisorLoopWatchdog, DeadFilterLatchesFilterLostNotMissingRequests) {
  for (bool lockstep : {true, false}) {
    SCOPED_TRACE(lockstep ? "lockstep" : "real time");
    Rig r(lockstep);
    r.run(0, 200);
    // The filter dies: sensor samples go on (real time: every period; lockstep:
    // the pending one, re-sent), no filtered state, so no request either.
    const std::int64_t from = r.now;
    std::uint64_t k = 200;
    while (r.rig.mode() != Mode::kFault && r.now - from < 1000 * kMs) {
      if (!lockstep || r.out.commands.back().stamp.seq + 1 == k) {
        r.sensor(k++);
      } else if ((r.now - from) % kResend == 0) {
        r.sensor(k - 1, true);
      }
      r.rig.poll(r.now + kT / 2);
      r.now += kT;
    }
    ASSERT_EQ(r.rig.mode(), Mode::kFault);
    EXPECT_LE(r.now - from, (lockstep ? 500 * kMs : 18 * kT) + 10 * kMs);
    const std::string reason = r.rig.fault_reason();
    EXPECT_EQ(reason.rfind("filter lost: no filtered state for", 0), 0u) << reason;
    EXPECT_EQ(reason.find("missing"), std::string::npos) << reason;
    // The rig keeps answering every sample, safe.
    const std::size_t sent = r.out.commands.size();
    r.sensor(k);
    ASSERT_EQ(r.out.commands.size(), sent + 1);
    EXPECT_EQ(r.out.commands.back().stamp.seq, k);
    EXPECT_EQ(r.out.commands.back().u_ma, 0.0);
  }
}

// A loaded host pauses a lockstep plant for tens of milliseconds (a false
// "plant lost" after 11.7 ms was seen at load 9 before lockstep got the stall
// bound): late, not lost; the run goes on. Real time faults on the same pause.
TEST(RigSupervisorLoopWatchdog, ALockstepPlantPausedByTheHostForAHundredMsIsNotLost) {
  for (bool lockstep : {true, false}) {
    SCOPED_TRACE(lockstep ? "lockstep" : "real time");
    Rig r(lockstep);
    r.run(0, 200);
    for (std::int64_t paused = 0; paused < 100 * kMs; paused += kT) {
      r.now += kT;
      r.rig.poll(r.now);
    }
    EXPECT_EQ(r.rig.mode(), lockstep ? Mode::kRunning : Mode::kFault) << r.rig.fault_reason();
  }
}

// A lockstep filter killed after its answer to the pending sample reached the
// supervisor but not the controller (seen once in CI: "controller stalled" for
// a killed filter). The plant re-sends the pending sample; a live filter
// answers each re-send again (relay_admission.h), a dead one answers none, so
// the filter is the one lost. Control: a live filter that answers every
// re-send while the controller is silent leaves the stall to the controller.
TEST(RigSupervisorLoopWatchdog, LockstepFilterThatAnswersNoReSendIsLostNotTheController) {
  for (bool filter_alive : {false, true}) {
    SCOPED_TRACE(filter_alive ? "filter alive, controller silent" : "filter killed");
    Rig r(true);
    r.run(0, 200);
    const std::int64_t from = r.now;
    r.sensor(200);
    r.rig.on_filtered(200, r.now);  // reached the supervisor; the controller never got it
    while (r.rig.mode() != Mode::kFault && r.now - from < 1000 * kMs) {
      r.now += kT;
      if ((r.now - from) % kResend == 0) {
        r.sensor(200, true);
        if (filter_alive) r.rig.on_filtered(200, r.now + kT / 10);
      }
      r.rig.poll(r.now + kT / 2);
    }
    ASSERT_EQ(r.rig.mode(), Mode::kFault);
    const std::string reason = r.rig.fault_reason();
    if (filter_alive) {
      EXPECT_NE(reason.find("controller stalled"), std::string::npos) << reason;
      EXPECT_LE(r.now - from, 500 * kMs + 2 * kT);
    } else {
      EXPECT_EQ(reason.rfind("filter lost: no filtered state for", 0), 0u) << reason;
      // Owed from the first re-send on: the bound (500 ms) after it, confirmed a period later.
      EXPECT_LE(r.now - from, kResend + 500 * kMs + 3 * kT);
    }
  }
}

// The CI failure end to end (plant_restart_integration_test.cpp over UDP):
// a lockstep plant killed right after sending sample 200, which reached the
// supervisor only, or the supervisor and the filter but not the controller.
// Nothing re-sends it, so the plant is lost, not the filter or a stalled
// controller; the controls above (re-sends go on) name those.
TEST(RigSupervisorLoopWatchdog, LockstepPlantKilledWithItsSampleHalfDeliveredIsThePlantLost) {
  for (bool filtered : {false, true}) {
    SCOPED_TRACE(filtered ? "the filter answered the supervisor" : "the filter never got it");
    Rig r(true);
    r.run(0, 200);
    r.sensor(200);
    if (filtered) r.rig.on_filtered(200, r.now);
    const std::int64_t took = r.until_fault(1000 * kMs);
    ASSERT_GE(took, 0) << "no fault";
    const std::string reason = r.rig.fault_reason();
    EXPECT_EQ(reason.rfind("plant lost: no sensor sample for", 0), 0u) << reason;
    EXPECT_NE(reason.find("after sample 200"), std::string::npos) << reason;
    EXPECT_GE(took, lost_bound(true));
    EXPECT_LE(took, lost_bound(true) + 3 * kT);
  }
}

TEST(RigSupervisorLoopWatchdog, ControlCaseAHealthyLoopThatEndsIsNeverLost) {
  for (bool lockstep : {true, false}) {
    SCOPED_TRACE(lockstep ? "lockstep" : "real time");
    // A run of 300 samples.
    test::ScriptedRig r(RigTimingSettings{lockstep, 500 * kMs, 0.1, kT, 300, 0, kResend});
    r.run(0, 300);
    for (int i = 0; i < 1000; ++i, r.now += kT) r.rig.poll(r.now);  // the run ended: nothing is owed
    EXPECT_EQ(r.rig.mode(), Mode::kRunning) << r.rig.fault_reason();
  }
}

}  // namespace
}  // namespace ehs::supervisor
