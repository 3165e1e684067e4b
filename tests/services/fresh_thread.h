#pragma once
// Runs a test body on a thread of its own and waits for it: scheduling policy
// and CPU affinity are per thread, so what the body sets leaves the test
// runner's own thread as it was.

#include <thread>

namespace ehs::services::testing_support {

template <class F>
void on_fresh_thread(F body) {
  std::thread(body).join();
}

}  // namespace ehs::services::testing_support
