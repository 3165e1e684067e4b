#pragma once
// In-memory twin of the DDS transport: topics by name, FIFO delivery when
// pump() is called, a settable clock for receive times, and hooks to drop
// samples or declare a writer dead. Lets the four nodes of the rig run in one
// process, deterministically, with no middleware (tests/services/).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <typeindex>
#include <utility>
#include <vector>

#include "services/pubsub/publisher.h"

namespace ehs::services {

class InMemoryBus {
 public:
  InMemoryBus() = default;
  InMemoryBus(const InMemoryBus&) = delete;
  InMemoryBus& operator=(const InMemoryBus&) = delete;

  // The bus's notion of wall-clock time (receive times), ns.
  void set_now(std::int64_t now_ns) { now_ns_ = now_ns; }
  std::int64_t now() const { return now_ns_; }

  // A publisher of T on `topic`, owned by the bus. Throws std::logic_error if
  // the topic already carries another type.
  template <class T>
  Publisher<T>& publisher(const std::string& topic) {
    Topic& t = topic_of<T>(topic);
    publishers_.push_back(std::make_unique<Writer<T>>(this, &t));
    return static_cast<Writer<T>&>(*publishers_.back());
  }

  template <class T>
  void subscribe(const std::string& topic, SampleHandler<T> handler, ReaderEvents events = {}) {
    Topic& t = topic_of<T>(topic);
    t.handlers.push_back([h = std::move(handler)](const void* sample, std::int64_t now) {
      h(*static_cast<const T*>(sample), now);
    });
    t.events.push_back(std::move(events));
  }

  // Delivers queued samples in publication order (including those published
  // while delivering) until the queue is empty or `max` were delivered.
  std::size_t pump(std::size_t max = static_cast<std::size_t>(-1)) {
    std::size_t delivered = 0;
    while (!queue_.empty() && delivered < max) {
      auto next = std::move(queue_.front());
      queue_.pop_front();
      next();
      ++delivered;
    }
    return delivered;
  }
  bool idle() const { return queue_.empty(); }

  // Fault injection: the next n samples published on `topic` vanish.
  void drop_next(const std::string& topic, int n) { drops_[topic] += n; }
  // Fault injection: every subscriber of `topic` is told its writer died / revived.
  void set_writer_alive(const std::string& topic, bool alive) {
    for (auto& e : topics_.at(topic).events) {
      if (e.on_liveliness) e.on_liveliness(SampleOrigin{}, alive, now_ns_);
    }
  }

  std::uint64_t published(const std::string& topic) const {
    const auto it = topics_.find(topic);
    return it == topics_.end() ? 0 : it->second.published;
  }

 private:
  struct Topic {
    std::type_index type = typeid(void);
    std::vector<std::function<void(const void*, std::int64_t)>> handlers;
    std::vector<ReaderEvents> events;
    std::uint64_t published = 0;
  };
  struct AnyWriter {
    virtual ~AnyWriter() = default;
  };
  template <class T>
  class Writer final : public Publisher<T>, public AnyWriter {
   public:
    Writer(InMemoryBus* bus, Topic* topic) : bus_(bus), topic_(topic) {}
    void publish(const T& sample) override { bus_->enqueue(topic_, sample); }
    int matched_readers() const override { return static_cast<int>(topic_->handlers.size()); }
    // Delivery is synchronous (pump()): nothing is ever unacknowledged.
    bool wait_acknowledged(double) override { return true; }
    // The twin has no clock of its own: it offers no deadline.
    std::uint64_t offered_deadline_misses() const override { return 0; }

   private:
    InMemoryBus* bus_;
    Topic* topic_;
  };

  template <class T>
  Topic& topic_of(const std::string& name) {
    auto [it, inserted] = topics_.try_emplace(name);
    if (inserted) it->second.type = typeid(T);
    if (it->second.type != std::type_index(typeid(T))) {
      throw std::logic_error("topic " + name + " already carries another type");
    }
    names_[&it->second] = name;
    return it->second;
  }

  template <class T>
  void enqueue(Topic* topic, const T& sample) {
    ++topic->published;
    int& drops = drops_[names_.at(topic)];
    if (drops > 0) {
      --drops;
      return;
    }
    // Delivered to the subscribers present when the queue reaches it.
    queue_.push_back([this, topic, copy = sample]() {
      for (auto& h : topic->handlers) h(&copy, now_ns_);
    });
  }

  std::int64_t now_ns_ = 0;
  std::map<std::string, Topic> topics_;  // std::map: element addresses are stable
  std::map<const Topic*, std::string> names_;
  std::map<std::string, int> drops_;
  std::vector<std::unique_ptr<AnyWriter>> publishers_;
  std::deque<std::function<void()>> queue_;
};

}  // namespace ehs::services
