#pragma once
// The supervisor as the rig's ehs-supervisor process runs it: sensor samples
// and valve requests arrive separately (two topics), so this class pairs them,
// steps the Supervisor facade (supervisor.h) exactly once per plant sample,
// decides how the run starts, judges the controller lost, and stops. Pure: no
// DDS, no clock (wall time is an argument), outputs through RigOutputs. The
// node (services/nodes/supervisor_node.h) only converts messages.
//
// One step per plant sample, never two (docs/supervisor.md, "In the rig"):
//   - the request for the newest sensor sample k steps it with measurement k
//     and request {u, seq=k, t_k}: exactly what ehs-sim does each sample;
//   - lockstep: a request ahead of its sensor sample waits for it; a repeated
//     sample or request that was already answered gets the same answer again;
//   - real time: a sample that got no usable request is stepped without one
//     (a miss) when the next sample arrives, and a safe or idle answer is sent
//     for that next sample (a held request needs no message: the plant holds);
//     with late_answer_periods = n > 0 it waits until n more samples arrived:
//     a request up to n periods late still steps its own sample (the plant
//     applies a late command as the newest, docs/supervisor.md "Late answers"),
//     so a loop slower than T on a slow host runs with n periods of dead time
//     instead of losing every request;
//   - the controller is lost (liveliness, or lockstep: a sample waited
//     stall_ns): the pending sample is stepped at once with controller_alive =
//     false and from then on every sensor sample is stepped on arrival.
//
// How it starts (RigPhase, next_phase):
//   auto-run, first sample within the join window of t = 0 (run_join.h):
//     kAwaitingFirstSample -> kAwaitingFirstRequest -> kStarted, where the
//     first request's law is passed to Supervisor::auto_run (RUNNING, as ehs-sim);
//   auto-run, first sample later (restarted, started into a running rig):
//     kAwaitingFirstSample -> kOperated (INIT -> STANDBY, "joined a running
//     loop"; arm and start with ehsctl) -> kStarted on the first request;
//   operated: kOperated from construction -> kStarted on the first request,
//     whose law becomes the active one (a switch that is not acknowledged).
//   stop(): any phase -> kStopped: 0 mA answers every new sample, nothing steps.
// Mode commands are queued; each is handled by the next step (or by poll()
// when no sample has been stepped for kIdleCommandWaitNs). A command seen
// before (same client and request id: a client's re-send) is not queued
// again: a queued one is dropped, an answered one gets its ack again.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "idl/ehs_supervisor.pb.h"
#include "plant_sim/sensor_sample.h"
#include "supervisor/command_log.h"
#include "supervisor/loop_watchdog.h"
#include "supervisor/run_join.h"
#include "supervisor/supervisor.h"

namespace ehs::supervisor {

enum class RigStart : std::uint8_t { kAutoRun, kOperated };

enum class RigPhase : std::uint8_t {
  kAwaitingFirstSample,   // auto-run: the first sample decides from start or joined late
  kAwaitingFirstRequest,  // auto-run, seen from the start: nothing steps until auto_run
  kOperated,              // operator-driven; steps, the first request's law not yet taken
  kStarted,               // the first request's law taken; steps every sample
  kStopped,               // the service is leaving: safe answers only
};

enum class RigEvent : std::uint8_t {
  kFirstSampleFromStart,
  kFirstSampleLate,
  kFirstRequest,
  kStop,
};

// The phase after `event` in `phase` (unchanged when the event means nothing there).
RigPhase next_phase(RigPhase phase, RigEvent event);
// The phases in which a sample may be stepped.
constexpr bool steps_samples(RigPhase p) {
  return p == RigPhase::kOperated || p == RigPhase::kStarted;
}

// The identity of plant sample k on every message that carries it.
struct LoopStamp {
  std::uint64_t seq = 0;
  double sample_time_s = 0.0;
  std::int64_t origin_time_ns = 0;  // when the plant published sample k
  std::uint64_t run_id = 0;         // which run of the plant (SampleStamp.run_id)
};

struct SensorArrival {
  LoopStamp stamp;
  plant::SensorSample measurement;
  bool repeat = false;  // a sample already received (a lockstep re-send)
};

struct RequestArrival {
  LoopStamp stamp;
  double u_ma = 0.0;
  std::optional<std::string> law;  // the controller's law, when it names a known one
  bool finite = true;              // false: NaN/Inf somewhere, the supervisor rejects it
  bool repeat = false;             // a request already received
  bool too_late = false;           // stale, or older than the plant has moved on (real time)
};

// An operator's command as received; kind is the raw wire value (checked here).
struct RigCommand {
  std::uint64_t request_id = 0;
  std::uint32_t kind = 0;
  std::string law;
  std::string client;
  bool reset_estimates = false;
  // The participant it came from, as the node describes it (command_sender.h).
  std::string participant;
};

// A scenario's scheduled law switch (controller/law_schedule.h): the step of
// sample seq handles `switch law` as it would an operator's (client
// "scenario"), ahead of queued commands; ehs-sim's supervisor does the same.
struct RigScheduledSwitch {
  std::uint64_t seq = 0;
  std::string law;
  bool keep_estimates = true;
};

// What goes to the valve: the answer to the sample `stamp`.
struct RigValveCommand {
  LoopStamp stamp;
  double u_ma = 0.0;
  double requested_u_ma = 0.0;
  CommandSource source = CommandSource::kSafeNull;
  bool limited = false;
};

struct RigAck {
  std::uint64_t request_id = 0;
  std::string client;
  bool accepted = false;
  std::string reason;
  Mode mode_after = Mode::kInit;
};

// What the status message reports.
struct RigStatus {
  Mode mode = Mode::kInit;
  std::string active_law;
  std::string request_law;  // the law the controller named first (or the default)
  bool safe_state = false;
  std::optional<LoopStamp> newest_sample;
  std::uint64_t commands_forwarded = 0;
  std::uint64_t commands_limited = 0;
  SupervisorCounters counters;
  std::string fault_reason;
  std::string mode_reason;
  std::uint32_t law_switches = 0;
  bool reset_estimates = false;
  std::uint32_t consecutive_misses = 0;
  std::string fault_history;  // the last kFaultHistoryLength faults, one a line, oldest first
};

// Where the outputs go (the node: publishers). Called while the RigSupervisor
// handles an input, with that input's wall time.
class RigOutputs {
 public:
  virtual ~RigOutputs() = default;
  virtual void command(const RigValveCommand& c, std::int64_t now_ns) = 0;
  // Something the status reports changed: publish RigSupervisor::status() now.
  virtual void status_changed(std::int64_t now_ns) = 0;
  virtual void ack(const RigAck& a, std::int64_t now_ns) = 0;
};

struct RigTimingSettings {
  bool lockstep = true;
  std::int64_t stall_ns = 0;  // lockstep: how long the pending sample may wait for its request
  double join_window_s = 0.0;  // RigTiming.auto_run_join_window_s
  // The loop watchdog's unit (SupervisorConfig.loop_watchdog counts periods of
  // T) and the run's length; period_ns = 0 switches the watchdog off.
  std::int64_t period_ns = 0;
  std::uint64_t samples = 0;  // 0: unknown (every sample may have a successor)
  // Real time: periods a request may come after its sample's successor and
  // still step its own sample (RigTiming.late_answer_periods); 0: a miss is
  // stepped as soon as the next sample arrives.
  std::uint32_t late_answer_periods = 0;
  // Lockstep: the plant's re-send interval of a pending sample
  // (RigTiming.lockstep_resend_s), the unit of its silence; 0: unknown (a
  // pending lockstep sample then owes the watchdog nothing).
  std::int64_t resend_ns = 0;
};

class RigSupervisor {
 public:
  // A queued mode command waits at most this long for a sample to step it;
  // then poll() steps without one (a lockstep plant that waits, a paused rig).
  static constexpr std::int64_t kIdleCommandWaitNs = 20'000'000;
  static constexpr std::size_t kFaultHistoryLength = 8;
  // Commands remembered for de-duplication (command_log.h): a repeat comes
  // within ehsctl's --timeout of the first send, and far fewer commands than
  // this arrive in that time (issue 11 measured 20 clients at once).
  static constexpr std::size_t kRememberedCommands = 256;

  // default_law: the controller's law when its first request names none known.
  // Throws as Supervisor's constructor does.
  RigSupervisor(const config::SupervisorConfig& config, double current_limit_ma,
                const RigTimingSettings& timing, RigStart start, std::string default_law,
                RigOutputs& out);

  void on_sensor(const SensorArrival& s, std::int64_t now_ns);
  void on_request(const RequestArrival& r, std::int64_t now_ns);
  void on_command(const RigCommand& c, std::int64_t now_ns);
  // In increasing seq order; replaces any earlier schedule.
  void schedule_switches(std::vector<RigScheduledSwitch> schedule);
  void on_liveliness(bool alive, std::int64_t now_ns);
  // The filter's output (ehs/filtered_state) arrived: only its seq matters here.
  void on_filtered(std::uint64_t seq, std::int64_t now_ns);
  // Wall-clock watchdogs (plant lost, filter lost: loop_watchdog.h; lockstep
  // stall) and idle command handling; call every period or so. A plant or
  // filter judged lost is stepped at once (the newest sample again): FAULT,
  // latched, with that cause; while the filter is lost every sensor sample is
  // stepped on arrival, as with a lost controller.
  void poll(std::int64_t now_ns);
  // Deactivate: the valve to null with `reason`, answered on the newest sample.
  void stop(const std::string& reason, std::int64_t now_ns);
  // A new run of the plant began (a restarted plant, seq 0 again: the node
  // saw a new SampleStamp.run_id). Forgets what belongs to the old run: the
  // newest sample, the stepped seq, a waiting request, the last answer, the
  // loop watchdog's progress and, in the Supervisor, the last time, the newest
  // request seq and the measurement (Supervisor::restart_plant). The mode is
  // kept: a FAULT ("plant lost") stays latched until reset, arm and start.
  // A new run while RUNNING or HOLD (the watchdog
  // had not judged the old plant lost) latches FAULT on the new run's first
  // step as a lost plant: a plant that starts over mid-run is never driven
  // by requests computed for the old one. The scenario's scheduled switches
  // start over: the new run makes them at its own samples, as the
  // controller does (ControllerNode, on a new run), so both name one law.
  void restart_plant();

  RigPhase phase() const { return phase_; }
  // The valve is held at its safe state (HOLD, FAULT, ESTOP, RUNNING past the
  // tolerated misses, or stopped).
  bool safe_state() const;
  // The latched fault (with the verdict on the controller), or why the valve is
  // safe; empty otherwise.
  std::string fault_reason() const;
  Mode mode() const { return sup_.mode(); }
  std::string mode_reason() const;
  bool controller_alive() const { return liveliness_ && !stalled_; }
  const LoopWatchdog& watchdog() const { return watchdog_; }
  RigStatus status() const;

 private:
  struct Queued {
    ModeCommand command;  // with its sender
    bool reset_estimates = false;
    std::int64_t arrival_ns = 0;
  };
  struct Sensor {
    LoopStamp stamp;
    plant::SensorSample measurement;
    std::int64_t arrival_ns = 0;
  };
  struct Request {
    LoopStamp stamp;
    double u_ma = 0.0;
    std::optional<std::string> law;
  };

  // One Supervisor step for `sample` (its time is the step's t).
  const SupervisorOutput& step(const Sensor& sample, const std::optional<Request>& request,
                               std::int64_t now_ns);
  void step_and_answer(const Sensor& sample, const std::optional<Request>& request,
                       const LoopStamp& answer, bool answer_held, std::int64_t now_ns);
  void take_first_request(const Request& request, double t, std::optional<ModeCommand>& command);
  void first_sample(double t, std::int64_t now_ns);
  void controller_lost(const std::string& verdict, std::int64_t now_ns);
  void answer_pending(std::int64_t now_ns);
  // `start` needs a fresh request (its guard): alone in the queue it waits
  // for a step that carries one, at most kIdleCommandWaitNs; every other
  // command, and a start with commands behind it, takes the next step.
  bool waits_for_request(const Queued& q, bool has_request, std::int64_t now_ns) const;
  bool pending() const;  // the newest sample has not been stepped
  // Real time: the samples before the newest still waiting for their late
  // request are stepped now as misses, without an answer (one follows).
  void settle_late(std::int64_t now_ns);
  void step_late_misses_before(std::uint64_t seq, std::int64_t now_ns);
  // A late request for one of them: the older ones are misses, it steps its own.
  void step_late(const Request& request, std::int64_t now_ns);
  void send(const RigValveCommand& c, std::int64_t now_ns);
  void emit(const RigValveCommand& c, std::int64_t now_ns);  // to the valve, watched
  // Nothing answers the samples but this class (controller or filter lost).
  bool answers_alone() const { return !controller_alive() || !watchdog_.filter_lost().empty(); }
  void loop_verdict(std::int64_t now_ns);
  void handled(const Queued& q, const CommandAck& ack, std::int64_t now_ns);
  std::string with_verdict(const FaultRecord& f) const;

  Supervisor sup_;
  const RigTimingSettings timing_;
  RigOutputs& out_;
  LoopWatchdog watchdog_;
  RigPhase phase_;
  std::optional<double> first_sample_t_;
  std::string stop_reason_;
  bool liveliness_ = true;
  bool stalled_ = false;            // lockstep: the pending sample waited stall_ns
  std::string controller_verdict_;  // why the controller was judged lost
  std::string plant_restarted_;     // a new plant run while active: the fault to latch
  std::optional<Sensor> newest_;
  std::optional<std::uint64_t> stepped_seq_;  // newest sample stepped
  std::optional<Request> waiting_;            // lockstep: ahead of its sensor sample
  std::deque<Sensor> late_;  // real time: unstepped samples before the newest, oldest first
  std::optional<RigValveCommand> last_sent_;
  std::int64_t last_step_wall_ns_ = 0;
  double last_t_ = 0.0;
  CommandSource last_source_ = CommandSource::kIdle;
  std::uint32_t consecutive_misses_ = 0;
  std::deque<Queued> queued_;
  CommandLog seen_commands_{kRememberedCommands};
  std::vector<RigScheduledSwitch> scheduled_;
  std::size_t next_scheduled_ = 0;
  std::string request_law_;
  std::uint32_t law_switches_ = 0;
  bool reset_estimates_ = false;
  std::deque<std::string> fault_history_;
  std::uint64_t forwarded_ = 0;
  std::uint64_t limited_ = 0;
};

}  // namespace ehs::supervisor
