#include "services/pubsub/in_memory_bus.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace ehs::services {
namespace {

TEST(InMemoryBus, DeliversInPublicationOrderOnPump) {
  InMemoryBus bus;
  std::vector<int> got;
  bus.subscribe<int>("a", [&](const int& v, std::int64_t) { got.push_back(v); });
  Publisher<int>& pub = bus.publisher<int>("a");
  EXPECT_EQ(pub.matched_readers(), 1);
  pub.publish(1);
  pub.publish(2);
  EXPECT_TRUE(got.empty());  // nothing before pump
  EXPECT_EQ(bus.pump(), 2u);
  EXPECT_EQ(got, (std::vector<int>{1, 2}));
  EXPECT_TRUE(bus.idle());
}

TEST(InMemoryBus, ChainsPublishedFromHandlersAndStampsReceiveTime) {
  InMemoryBus bus;
  Publisher<int>& a = bus.publisher<int>("a");
  Publisher<std::string>& b = bus.publisher<std::string>("b");
  std::vector<std::string> got;
  std::int64_t when = 0;
  bus.subscribe<int>("a", [&](const int& v, std::int64_t) { b.publish(std::to_string(v * 10)); });
  bus.subscribe<std::string>("b", [&](const std::string& v, std::int64_t now) {
    got.push_back(v);
    when = now;
  });
  bus.set_now(42);
  a.publish(3);
  EXPECT_EQ(bus.pump(), 2u);
  EXPECT_EQ(got, (std::vector<std::string>{"30"}));
  EXPECT_EQ(when, 42);
}

TEST(InMemoryBus, DropsAndDeathsCanBeInjected) {
  InMemoryBus bus;
  std::vector<int> got;
  std::vector<bool> alive;
  ReaderEvents ev;
  ev.on_liveliness = [&](const SampleOrigin&, bool a, std::int64_t) { alive.push_back(a); };
  bus.subscribe<int>("a", [&](const int& v, std::int64_t) { got.push_back(v); }, ev);
  Publisher<int>& pub = bus.publisher<int>("a");
  bus.drop_next("a", 1);
  pub.publish(1);
  pub.publish(2);
  bus.pump();
  EXPECT_EQ(got, (std::vector<int>{2}));
  EXPECT_EQ(bus.published("a"), 2u);
  bus.set_writer_alive("a", false);
  EXPECT_EQ(alive, (std::vector<bool>{false}));
}

TEST(InMemoryBus, OneTypePerTopic) {
  InMemoryBus bus;
  bus.publisher<int>("a");
  EXPECT_THROW(bus.publisher<double>("a"), std::logic_error);
}

}  // namespace
}  // namespace ehs::services
