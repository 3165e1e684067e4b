#include "services/nodes/plant_node.h"

#include "services/topics/conversions.h"
#include "services/topics/topic_names.h"

namespace ehs::services {

PlantNode::PlantNode(const config::Scenario& scenario, const LoopSettings& settings,
                     Publisher<msg::SensorSample>& sensor_out, std::uint64_t run_id)
    : settings_(settings),
      run_id_(run_id),
      out_(sensor_out),
      plant_(scenario.plant(), scenario.load()),
      sensors_(scenario.sensor()),
      monitor_(topics::kValveCommand, settings.thresholds, settings.watchdog_ns,
               topics::kServiceSupervisor, settings.sequence) {
  monitor_.pin_run(run_id_);  // a command of another run answers no sample of ours
  // No reserve for the whole run: ehs-plant streams its rows (a long
  // duration_s must not ask for its whole trace's memory up front).
}

void PlantNode::publish_current(std::int64_t now_ns) {
  // A re-send is a fresh publication: its age counts from now.
  current_msg_.stamp().origin_time_ns(now_ns);
  current_msg_.stamp().publish_time_ns(now_ns);
  out_.publish(current_msg_);
  last_publish_ns_ = now_ns;
}

void PlantNode::start(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (started_ || settings_.steps == 0) {
    finished_ = settings_.steps == 0;
    return;
  }
  started_ = true;
  k_ = 0;
  current_ = sensors_.sample(plant_.state(), 0.0, 0);
  current_msg_ = to_msg(current_, now_ns, run_id_);
  publish_current(now_ns);
}

void PlantNode::step_with(double u_ma, std::uint32_t source, bool fresh, bool published,
                          std::int64_t now_ns) {
  PlantTraceRow row;
  row.k = k_;
  row.t = current_.t;
  row.truth = plant_.state();
  row.load_force_n = plant_.load_force_n();
  row.true_xb3 = plant_.true_xb3();
  row.sensor = current_;
  row.u_applied_ma = plant_.applied_current_ma(u_ma);  // what the valve carries
  row.source = source;
  row.fresh = fresh;
  row.published = published;
  if (!trace_to_sink_) {
    trace_.push_back(row);
  } else if (trace_sink_) {
    trace_sink_(row);
  }
  plant_.step(u_ma, settings_.sample_time_s);
  ++k_;
  if (k_ >= settings_.steps) {
    finished_ = true;
    finished_ns_ = now_ns;
    return;
  }
  // t_k = k T exactly as sim/closed_loop.cpp computes it.
  const double t = static_cast<double>(k_) * settings_.sample_time_s;
  current_ = sensors_.sample(plant_.state(), t, k_);
}

void PlantNode::on_command(const msg::ValveCommand& cmd, std::int64_t now_ns) {
  on_command(cmd, SampleOrigin{}, now_ns);
}

void PlantNode::on_command_writer_gone(const WriterId& w, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  monitor_.writer_gone(w);
  if (monitor_.pairing().producer_alive()) command_alive_ = true;  // its successor is alive
}

void PlantNode::on_command(const msg::ValveCommand& cmd, const SampleOrigin& from,
                           std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!started_ || finished_) return;
  if (!monitor_.admit(from)) return;  // a foreign writer: counted, never applied
  const Arrival a = monitor_.on_sample(cmd.stamp(), now_ns);
  if (a == Arrival::kOutOfSequence) return;  // counted; never applied, never the newest
  if (!is_finite(cmd)) {
    monitor_.on_rejected();  // treated as missing
    return;
  }
  if (settings_.lockstep || !primed_) {
    // Only the command answering the pending sample advances the plant.
    if (cmd.stamp().seq() != k_) return;
    if (!primed_) primed_ns_ = now_ns;
    primed_ = true;
    if (!settings_.lockstep) {
      newest_ = cmd;  // real time: tick() applies it
      return;
    }
    step_with(cmd.u_ma(), cmd.source(), true, true, now_ns);
    if (!finished_) {
      current_msg_ = to_msg(current_, now_ns, run_id_);
      publish_current(now_ns);
    }
    return;
  }
  if (a == Arrival::kTooLate || a == Arrival::kStale || a == Arrival::kDuplicate) return;
  if (cmd.stamp().seq() > k_) return;  // answers a sample not yet sent: not ours
  newest_ = cmd;
}

void PlantNode::on_command_liveliness(const SampleOrigin& writer, bool alive, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  // A stranger's liveliness says nothing about the supervisor's commands.
  const std::optional<bool> supervisor = monitor_.on_liveliness(writer, alive);
  if (supervisor) command_alive_ = *supervisor;
}

void PlantNode::on_command_deadline(std::uint64_t total, std::int64_t /*now_ns*/) {
  std::lock_guard<std::mutex> lock(mu_);
  monitor_.on_deadline_missed(total);
}

bool PlantNode::poll(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!started_ || finished_) return false;
  const bool waiting = settings_.lockstep || !primed_;
  if (waiting && now_ns - last_publish_ns_ >= settings_.resend_ns) publish_current(now_ns);
  return !primed_;
}

void PlantNode::tick(std::uint64_t due_k, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  if (settings_.lockstep || !primed_ || finished_ || due_k <= k_) return;
  const std::uint64_t periods = due_k - k_;
  if (periods > 1) monitor_.add_overruns(periods - 1);
  for (std::uint64_t i = 0; i < periods && !finished_; ++i) {
    const bool fresh = newest_ && newest_->stamp().seq() == k_;
    // A command up to late_answer_periods behind still comes from a live
    // loop (RigTiming.late_answer_periods): not a held one.
    if (newest_ && newest_->stamp().seq() + settings_.late_answer_periods >= k_) {
      consecutive_held_ = 0;
    } else {
      ++consecutive_held_;
    }
    // A late command still carries newer information than the one held.
    if (newest_ && (!applied_seq_ || newest_->stamp().seq() > *applied_seq_)) {
      held_u_ma_ = newest_->u_ma();
      held_source_ = newest_->source();
      applied_seq_ = newest_->stamp().seq();
    }
    const bool driver_null = !command_alive_ || consecutive_held_ > settings_.max_held_commands;
    const double u = driver_null ? 0.0 : held_u_ma_;
    const std::uint32_t source = driver_null ? msg::COMMAND_SAFE_NULL : held_source_;
    // Only the last of the periods is published; the others are skipped.
    step_with(u, source, fresh, i == 0, now_ns);
  }
  if (!finished_) {
    current_msg_ = to_msg(current_, now_ns, run_id_);
    publish_current(now_ns);
  }
}

std::int64_t PlantNode::primed_ns() const {
  std::lock_guard<std::mutex> lock(mu_);
  return primed_ns_;
}

bool PlantNode::primed() const {
  std::lock_guard<std::mutex> lock(mu_);
  return primed_;
}

std::int64_t PlantNode::finished_ns() const {
  std::lock_guard<std::mutex> lock(mu_);
  return finished_ns_;
}

bool PlantNode::finished() const {
  std::lock_guard<std::mutex> lock(mu_);
  return finished_;
}

std::uint64_t PlantNode::current_sample() const {
  std::lock_guard<std::mutex> lock(mu_);
  return k_;
}

void PlantNode::set_trace_sink(std::function<void(const PlantTraceRow&)> sink) {
  std::lock_guard<std::mutex> lock(mu_);
  trace_to_sink_ = true;
  trace_sink_ = std::move(sink);
  trace_ = {};  // nothing kept in memory from here on
}

std::vector<PlantTraceRow> PlantNode::take_trace() {
  std::lock_guard<std::mutex> lock(mu_);
  return std::move(trace_);
}

msg::TimingStats PlantNode::stats(std::int64_t now_ns, bool final_report) const {
  std::lock_guard<std::mutex> lock(mu_);
  msg::TimingStats s = monitor_.report(topics::kServicePlant, now_ns, final_report);
  s.offered_deadline_misses(out_.offered_deadline_misses());
  return s;
}

}  // namespace ehs::services
