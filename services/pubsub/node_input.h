#pragma once
// One input of a node wired to its topic: the node's handler for the samples
// and, where the node judges the writer, its handlers for the writer's
// liveliness, missed deadlines and a writer gone (nullptr: not handled).
// The mains name the handlers; the lambdas that forward to them live here.

#include <cstdint>
#include <memory>
#include <string>

#include "services/pubsub/dds_participant.h"

namespace ehs::services {

template <class Node, class M>
struct NodeInput {
  void (Node::*sample)(const M&, const SampleOrigin&, std::int64_t);
  void (Node::*liveliness)(const SampleOrigin&, bool, std::int64_t) = nullptr;
  void (Node::*deadline)(std::uint64_t, std::int64_t) = nullptr;
  void (Node::*writer_gone)(const WriterId&, std::int64_t) = nullptr;
};

// The caller keeps the node alive as long as the subscription.
template <class M, class Node>
std::unique_ptr<Subscription> subscribe_node_input(DdsParticipant& dds, const std::string& topic,
                                                   TopicKind kind, Node& node,
                                                   const NodeInput<Node, M>& in) {
  ReaderEvents ev;
  if (in.liveliness != nullptr) {
    ev.on_liveliness = [&node, f = in.liveliness](const SampleOrigin& w, bool alive,
                                                  std::int64_t now) { (node.*f)(w, alive, now); };
  }
  if (in.deadline != nullptr) {
    ev.on_deadline_missed = [&node, f = in.deadline](std::uint64_t n, std::int64_t now) {
      (node.*f)(n, now);
    };
  }
  if (in.writer_gone != nullptr) {
    ev.on_writer_gone = [&node, f = in.writer_gone](const WriterId& w, std::int64_t now) {
      (node.*f)(w, now);
    };
  }
  return dds.subscribe_from<M>(
      topic, kind,
      [&node, f = in.sample](const M& m, const SampleOrigin& from, std::int64_t now) {
        (node.*f)(m, from, now);
      },
      std::move(ev));
}

}  // namespace ehs::services
