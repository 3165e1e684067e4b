#include "services/app/start_gate.h"

#include <atomic>
#include <csignal>

namespace ehs::services {
namespace {

// A signal handler can reach only a global (as stop_signal.cpp).
std::atomic<bool> g_released{false};

extern "C" void on_start_signal(int /*sig*/) { g_released.store(true); }

}  // namespace

void install_start_gate() {
  struct sigaction sa {};
  sa.sa_handler = on_start_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(kStartGateSignal, &sa, nullptr);
}

bool start_released() { return g_released.load(); }

}  // namespace ehs::services
