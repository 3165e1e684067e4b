#pragma once
// The DDS-Security handshakes of one participant with the secure participants
// it discovered: which of them neither authenticated nor refused it after a
// given time. Fast DDS 2.9.1 can leave one pair's handshake unfinished for
// ever (docs/security.md, "Known limits"); such a pair matches none of its
// endpoints, so a service waiting for its first input would only time out.
// Pure: the participant's listener (participant_names.h) feeds it, the
// service loop asks it (service_loop.h).

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace ehs::services {

class HandshakeWatch {
 public:
  using Prefix = std::array<std::uint8_t, 12>;

  // A participant announced itself. Only secure ones (with an identity
  // token) take part in a handshake; a second announcement changes nothing.
  void discovered(const Prefix& p, const std::string& name, bool secure, std::int64_t now_ns);
  // The handshake ended: authenticated, or refused (another CA, bad
  // permissions). Either way it is not pending any more.
  void authorized(const Prefix& p);
  void refused(const Prefix& p);

  // The names, in discovery order, of the secure participants discovered at
  // least min_age_ns before now whose handshake is still pending and whose
  // name is one of `names` (the rig's own processes: a stranger's pending
  // handshake is none of the rig's business).
  std::vector<std::string> stalled(std::int64_t now_ns, std::int64_t min_age_ns,
                                   const std::set<std::string>& names) const;
  // The names of every discovered participant not authenticated (pending,
  // refused or insecure), joined by ", "; empty when there is none.
  std::string unauthenticated() const;

 private:
  enum class State { kPending, kAuthorized, kRefused, kInsecure };
  struct Peer {
    std::string name;
    State state = State::kPending;
    std::int64_t discovered_ns = 0;
    std::uint64_t order = 0;
  };
  std::map<Prefix, Peer> peers_;
  std::uint64_t next_order_ = 0;
};

}  // namespace ehs::services
