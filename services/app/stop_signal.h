#pragma once
// SIGINT and SIGTERM ask the program to stop: the handler only sets a flag
// (async-signal-safe), the run loops poll it and deactivate.

namespace ehs::services {

void install_stop_signals();
bool stop_requested();

}  // namespace ehs::services
