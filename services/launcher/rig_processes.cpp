#include "services/launcher/rig_processes.h"

#include <cstdio>
#include <deque>
#include <fstream>

#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

constexpr std::size_t kLogTailLines = 8;

}  // namespace

ChildProcess& RigProcesses::start(const std::string& name, const std::vector<std::string>& argv) {
  children_.push_back(
      std::make_unique<ChildProcess>(name, argv, work_dir_ + "/" + name + ".log", process_group_));
  say("started " + name + " (pid " + std::to_string(children_.back()->pid()) + ")");
  return *children_.back();
}

ChildProcess* RigProcesses::first_ended(const ChildProcess* except) {
  for (auto& c : children_) {
    if (c.get() != except && c->poll()) return c.get();
  }
  return nullptr;
}

std::vector<ChildProcess*> RigProcesses::stop_order() {
  std::vector<ChildProcess*> order;
  ChildProcess* server = nullptr;
  ChildProcess* recorder = nullptr;
  for (auto& c : children_) {
    if (c->name() == kDiscoveryServer) {
      server = c.get();
    } else if (c->name() == topics::kServiceRecorder) {
      recorder = c.get();
    } else {
      order.push_back(c.get());
    }
  }
  if (recorder) order.push_back(recorder);
  if (server) order.push_back(server);
  return order;
}

void RigProcesses::stop_all(std::chrono::milliseconds grace) {
  for (ChildProcess* c : stop_order()) c->stop(grace);
}

std::string RigProcesses::log_tail(const std::string& name) const {
  std::ifstream in(work_dir_ + "/" + name + ".log");
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    lines.push_back(line);
    if (lines.size() > kLogTailLines) lines.pop_front();
  }
  std::string out = "\n  last lines of " + name + ".log:";
  for (const std::string& l : lines) out += "\n    " + l;
  return out;
}

void RigProcesses::say(const std::string& text) const {
  if (verbose_) std::fprintf(stderr, "ehs-rig: %s\n", text.c_str());
}

}  // namespace ehs::services
