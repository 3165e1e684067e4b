#include "services/pubsub/qos_mismatch.h"

#include <cstdio>

#include <fastdds/dds/core/policy/QosPolicies.hpp>

namespace ehs::services {

std::string qos_policy_name(std::uint32_t policy_id) {
  namespace dds = eprosima::fastdds::dds;
  switch (static_cast<dds::QosPolicyId_t>(policy_id)) {
    case dds::USERDATA_QOS_POLICY_ID: return "USER_DATA";
    case dds::DURABILITY_QOS_POLICY_ID: return "DURABILITY";
    case dds::PRESENTATION_QOS_POLICY_ID: return "PRESENTATION";
    case dds::DEADLINE_QOS_POLICY_ID: return "DEADLINE";
    case dds::LATENCYBUDGET_QOS_POLICY_ID: return "LATENCY_BUDGET";
    case dds::OWNERSHIP_QOS_POLICY_ID: return "OWNERSHIP";
    case dds::OWNERSHIPSTRENGTH_QOS_POLICY_ID: return "OWNERSHIP_STRENGTH";
    case dds::LIVELINESS_QOS_POLICY_ID: return "LIVELINESS";
    case dds::TIMEBASEDFILTER_QOS_POLICY_ID: return "TIME_BASED_FILTER";
    case dds::PARTITION_QOS_POLICY_ID: return "PARTITION";
    case dds::RELIABILITY_QOS_POLICY_ID: return "RELIABILITY";
    case dds::DESTINATIONORDER_QOS_POLICY_ID: return "DESTINATION_ORDER";
    case dds::HISTORY_QOS_POLICY_ID: return "HISTORY";
    case dds::RESOURCELIMITS_QOS_POLICY_ID: return "RESOURCE_LIMITS";
    case dds::LIFESPAN_QOS_POLICY_ID: return "LIFESPAN";
    case dds::DATAREPRESENTATION_QOS_POLICY_ID: return "DATA_REPRESENTATION";
    case dds::TYPECONSISTENCYENFORCEMENT_QOS_POLICY_ID: return "TYPE_CONSISTENCY_ENFORCEMENT";
    case dds::DISABLEPOSITIVEACKS_QOS_POLICY_ID: return "DISABLE_POSITIVE_ACKS";
    default: return "policy " + std::to_string(policy_id);
  }
}

void log_incompatible_qos(const std::string& participant, const std::string& topic,
                          const char* side, std::uint32_t policy_id) {
  std::fprintf(stderr, "%s: incompatible QoS on %s: this %s and a remote one disagree on %s; not matched\n",
               participant.c_str(), topic.c_str(), side, qos_policy_name(policy_id).c_str());
  std::fflush(stderr);
}

void QosMismatches::incompatible(Side side, const std::string& topic, std::uint32_t policy_id,
                                 std::uint64_t total_count) {
  std::lock_guard<std::mutex> lock(mu_);
  Entry& e = (side == Side::kReader ? readers_ : writers_)[topic];
  e.incompatible = true;
  e.policy = qos_policy_name(policy_id);
  e.count = total_count;
}

void QosMismatches::reader_matched(const std::string& topic, int matched) {
  std::lock_guard<std::mutex> lock(mu_);
  readers_[topic].matched = matched;
}

std::string QosMismatches::describe(const std::string& topic, Side side, const Entry& e) {
  return topic + (side == Side::kReader ? " (reader requests " : " (writer offers less ") +
         e.policy + " than a matching " + (side == Side::kReader ? "writer offers" : "reader requests") +
         ", " + std::to_string(e.count) + " time(s))";
}

std::string QosMismatches::unmatched_readers() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::string out;
  for (const auto& [topic, e] : readers_) {
    if (!e.incompatible || e.matched > 0) continue;
    out += (out.empty() ? "" : "; ") + describe(topic, Side::kReader, e);
  }
  return out;
}

std::string QosMismatches::summary() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::string out;
  for (const auto& [topic, e] : readers_) {
    if (e.incompatible) out += (out.empty() ? "" : "; ") + describe(topic, Side::kReader, e);
  }
  for (const auto& [topic, e] : writers_) {
    if (e.incompatible) out += (out.empty() ? "" : "; ") + describe(topic, Side::kWriter, e);
  }
  return out;
}

}  // namespace ehs::services
