#pragma once
// Incompatible QoS seen by one participant's readers and writers:
// Fast DDS never matches a reader that requests more than a writer offers (a
// RELIABLE loop reader against a BEST_EFFORT writer) and says so only in a
// listener callback. Each such event is logged by topic and policy name, and
// kept here so a service whose loop input never matched can exit with its
// start-up-timeout code naming the mismatch (service_loop.h).

#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace ehs::services {

// The DDS name of a QoS policy id (eprosima::fastdds::dds::QosPolicyId_t):
// "RELIABILITY", "DURABILITY", ...; "policy <id>" for an unknown one.
std::string qos_policy_name(std::uint32_t policy_id);

// One line on stderr: "<participant>: incompatible QoS on <topic>: this
// <reader|writer> and a remote one disagree on <POLICY>; not matched".
void log_incompatible_qos(const std::string& participant, const std::string& topic,
                          const char* side, std::uint32_t policy_id);

class QosMismatches {
 public:
  enum class Side { kReader, kWriter };

  // An incompatible-QoS event: total count so far, the last policy.
  void incompatible(Side side, const std::string& topic, std::uint32_t policy_id,
                    std::uint64_t total_count);
  // A reader's current number of matched writers.
  void reader_matched(const std::string& topic, int matched);

  // "ehs/valve_request (reader requests RELIABILITY)" for every reader of
  // `topic`-s that saw an incompatible writer and has matched none; empty
  // when there is none. Joined by "; ".
  std::string unmatched_readers() const;
  // Every incompatibility seen, readers and writers, same format.
  std::string summary() const;

 private:
  struct Entry {
    std::string policy;
    std::uint64_t count = 0;
    int matched = 0;
    bool incompatible = false;
  };
  static std::string describe(const std::string& topic, Side side, const Entry& e);

  mutable std::mutex mu_;
  std::map<std::string, Entry> readers_;
  std::map<std::string, Entry> writers_;
};

}  // namespace ehs::services
