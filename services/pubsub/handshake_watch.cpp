#include "services/pubsub/handshake_watch.h"

#include <algorithm>

namespace ehs::services {

void HandshakeWatch::discovered(const Prefix& p, const std::string& name, bool secure,
                                std::int64_t now_ns) {
  auto [it, inserted] = peers_.try_emplace(p);
  if (!inserted) {
    it->second.name = name;  // a later announcement may carry the name
    return;
  }
  it->second.name = name;
  it->second.state = secure ? State::kPending : State::kInsecure;
  it->second.discovered_ns = now_ns;
  it->second.order = next_order_++;
}

void HandshakeWatch::authorized(const Prefix& p) { peers_[p].state = State::kAuthorized; }

void HandshakeWatch::refused(const Prefix& p) {
  Peer& peer = peers_[p];
  if (peer.state != State::kAuthorized) peer.state = State::kRefused;
}

std::vector<std::string> HandshakeWatch::stalled(std::int64_t now_ns, std::int64_t min_age_ns,
                                                 const std::set<std::string>& names) const {
  std::vector<const Peer*> found;
  for (const auto& [prefix, peer] : peers_) {
    if (peer.state == State::kPending && now_ns - peer.discovered_ns >= min_age_ns &&
        names.count(peer.name) > 0) {
      found.push_back(&peer);
    }
  }
  std::sort(found.begin(), found.end(),
            [](const Peer* a, const Peer* b) { return a->order < b->order; });
  std::vector<std::string> out;
  for (const Peer* p : found) out.push_back(p->name);
  return out;
}

std::string HandshakeWatch::unauthenticated() const {
  std::string out;
  for (const auto& [prefix, peer] : peers_) {
    // (A handshake event may come before the discovery callback: no name yet.)
    if (peer.state != State::kAuthorized && !peer.name.empty()) {
      out += (out.empty() ? "" : ", ") + peer.name;
    }
  }
  return out;
}

}  // namespace ehs::services
