#include "services/pubsub/endpoint_matches.h"

namespace ehs::services {

void EndpointMatches::matched(Side side, const std::string& topic, int current_count) {
  std::lock_guard<std::mutex> lock(mu_);
  (side == Side::kWriter ? writers_ : readers_)[topic] = current_count;
}

std::string EndpointMatches::describe() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::string out;
  const auto add = [&out](const char* side, const std::string& topic, int n, const char* peers) {
    out += (out.empty() ? "" : "; ") + std::string(side) + " " + topic + ": " +
           std::to_string(n) + " " + peers;
  };
  for (const auto& [topic, n] : writers_) add("writer", topic, n, "reader(s)");
  for (const auto& [topic, n] : readers_) add("reader", topic, n, "writer(s)");
  return out.empty() ? "no endpoints" : out;
}

}  // namespace ehs::services
