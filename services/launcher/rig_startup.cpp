#include "services/launcher/rig_startup.h"

#include <algorithm>
#include <cstdio>
#include <thread>
#include <vector>

#include "services/app/service_loop.h"
#include "services/launcher/handshake_retry.h"
#include "services/recorder/recorder_status.h"
#include "services/timing/wall_clock.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

constexpr const char* kServicesBeforeThePlant[] = {
    topics::kServiceSupervisor, topics::kServiceController, topics::kServiceFilter};
constexpr const char* kLoopServices[] = {topics::kServicePlant, topics::kServiceFilter,
                                         topics::kServiceController, topics::kServiceSupervisor};

}  // namespace

void RigStartup::stop_if_own_handshake_stalled() {
  const std::vector<std::string> stalled = own_.stalled_handshakes(wall_clock_ns());
  if (stalled.empty()) return;
  procs_.stop_all(kStopGrace);
  throw HandshakeStalled(std::string(topics::kServiceLauncher) + ": " +
                         handshake_stalled_text(stalled, req_.rig.security().handshake_timeout_s()));
}

void RigStartup::await(const std::function<bool()>& ready, const std::string& not_ready) {
  const auto ready_by = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(req_.rig.timing().startup_timeout_s());
  while (!ready()) {
    std::string why;
    if (ChildProcess* c = procs_.first_ended()) {
      why = c->name() + " " + c->describe() + " before the run started" + procs_.log_tail(c->name());
      if (handshake_stalled(*c)) {
        procs_.stop_all(kStopGrace);
        throw HandshakeStalled(why);
      }
    } else if (std::chrono::steady_clock::now() > ready_by) {
      why = not_ready + procs_.log_tail(topics::kServiceRecorder);
    } else {
      stop_if_own_handshake_stalled();
      std::this_thread::sleep_for(kMonitorPoll);
      continue;
    }
    procs_.stop_all(kStopGrace);
    throw RigFailure(why);
  }
}

void RigStartup::await_recorder_matched() {
  await(
      [&] {
        return recorder::matched_from_detail(reports_.detail(topics::kServiceRecorder)) >=
               recorder::kLoopTopics;
      },
      std::string(topics::kServiceRecorder) + " did not match the writers of all " +
          std::to_string(recorder::kLoopTopics) + " loop topics within " +
          std::to_string(req_.rig.timing().startup_timeout_s()) + " s");
}

void RigStartup::await_all_active() {
  await(
      [&] {
        announce_if_all_active();
        return announced_;
      },
      std::string(topics::kServiceLauncher) + " did not hear all four services active within " +
          std::to_string(req_.rig.timing().startup_timeout_s()) + " s");
}

void RigStartup::await_loop_services_active() {
  await(
      [&] {
        return std::all_of(std::begin(kServicesBeforeThePlant), std::end(kServicesBeforeThePlant),
                           [&](const char* s) { return reports_.first_active(s).has_value(); });
      },
      std::string(topics::kServiceLauncher) + " did not hear " + topics::kServiceFilter + ", " +
          topics::kServiceController + " and " + topics::kServiceSupervisor + " active within " +
          std::to_string(req_.rig.timing().startup_timeout_s()) + " s");
}

void RigStartup::announce_if_all_active() {
  if (announced_) return;
  std::chrono::steady_clock::time_point last = t_start_;
  for (const char* s : kLoopServices) {
    const auto at = reports_.first_active(s);
    if (!at) return;
    last = std::max(last, *at);
  }
  char after[32];
  std::snprintf(after, sizeof after, "%.2f",
                std::chrono::duration<double>(last - t_start_).count());
  procs_.say(std::string("all four services active after ") + after + " s; running " +
             req_.scenario.name() + " with " + req_.law);
  announced_ = true;
}

void RigStartup::watch_until_all_active() {
  announce_if_all_active();
  if (!announced_) stop_if_own_handshake_stalled();
}

}  // namespace ehs::services
