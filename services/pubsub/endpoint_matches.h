#pragma once
// How many remote endpoints each of one participant's writers and readers is
// matched with now. A loop input that never delivers is either not matched
// (discovery, QoS, or DDS-Security never paired the two endpoints) or matched
// and silent (the writer does not publish); the start-up timeout names which,
// per endpoint, so a failed start says on which side of which topic it hangs.

#include <map>
#include <mutex>
#include <string>

namespace ehs::services {

class EndpointMatches {
 public:
  enum class Side { kWriter, kReader };

  // An endpoint exists (matched with nobody yet) or its matched count changed.
  void matched(Side side, const std::string& topic, int current_count);

  // "writer ehs/a: 1 reader(s); reader ehs/b: 0 writer(s)", writers first,
  // topics in name order; "no endpoints" when there is none.
  std::string describe() const;

 private:
  mutable std::mutex mu_;
  std::map<std::string, int> writers_;
  std::map<std::string, int> readers_;
};

}  // namespace ehs::services
