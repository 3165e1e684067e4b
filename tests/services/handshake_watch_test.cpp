#include "services/pubsub/handshake_watch.h"

#include <gtest/gtest.h>

namespace ehs::services {
namespace {

constexpr std::int64_t kS = 1'000'000'000;
const std::set<std::string> kRig = {"ehs-plant", "ehs-filter", "ehs-supervisor", "ehs-rig"};

HandshakeWatch::Prefix prefix(std::uint8_t n) {
  HandshakeWatch::Prefix p{};
  p[11] = n;
  return p;
}

TEST(HandshakeWatch, APendingHandshakeStallsOnlyAfterTheTimeout) {
  HandshakeWatch w;
  w.discovered(prefix(1), "ehs-filter", true, 10 * kS);
  EXPECT_TRUE(w.stalled(12 * kS, 3 * kS, kRig).empty());
  EXPECT_EQ(w.stalled(13 * kS, 3 * kS, kRig), std::vector<std::string>{"ehs-filter"});
}

TEST(HandshakeWatch, AuthenticatedOrRefusedPeersNeverStall) {
  HandshakeWatch w;
  w.discovered(prefix(1), "ehs-filter", true, 0);
  w.discovered(prefix(2), "ehs-plant", true, 0);
  w.authorized(prefix(1));
  w.refused(prefix(2));  // another CA: a refusal is an answer
  EXPECT_TRUE(w.stalled(100 * kS, kS, kRig).empty());
  EXPECT_EQ(w.unauthenticated(), "ehs-plant");
}

TEST(HandshakeWatch, StrangersAndInsecureParticipantsAreNotTheRigsBusiness) {
  HandshakeWatch w;
  w.discovered(prefix(1), "intruder", true, 0);    // secure, not a rig process
  w.discovered(prefix(2), "ehs-plant", false, 0);  // no identity token: no handshake at all
  EXPECT_TRUE(w.stalled(100 * kS, kS, kRig).empty());
  EXPECT_EQ(w.unauthenticated(), "intruder, ehs-plant");
}

TEST(HandshakeWatch, ARepeatedAnnouncementKeepsTheFirstDiscoveryTime) {
  HandshakeWatch w;
  w.discovered(prefix(1), "ehs-rig", true, 0);
  w.discovered(prefix(1), "ehs-rig", true, 50 * kS);
  EXPECT_EQ(w.stalled(5 * kS, 3 * kS, kRig), std::vector<std::string>{"ehs-rig"});
}

TEST(HandshakeWatch, StalledPeersComeInDiscoveryOrder) {
  HandshakeWatch w;
  w.discovered(prefix(9), "ehs-supervisor", true, 0);
  w.discovered(prefix(1), "ehs-filter", true, kS);
  EXPECT_EQ(w.stalled(10 * kS, kS, kRig),
            (std::vector<std::string>{"ehs-supervisor", "ehs-filter"}));
}

TEST(HandshakeWatch, AnAuthenticationBeforeTheDiscoveryCallbackStillCounts) {
  HandshakeWatch w;
  w.authorized(prefix(3));
  w.discovered(prefix(3), "ehs-plant", true, 0);
  EXPECT_TRUE(w.stalled(100 * kS, kS, kRig).empty());
}

TEST(HandshakeWatch, ARefusalBeforeAnyDiscoveryNamesNobody) {
  HandshakeWatch w;
  w.refused(prefix(4));
  EXPECT_EQ(w.unauthenticated(), "");
  w.discovered(prefix(4), "ehs-filter", true, 0);
  EXPECT_EQ(w.unauthenticated(), "ehs-filter");
  EXPECT_TRUE(w.stalled(100 * kS, kS, kRig).empty());  // refused: not pending
}

}  // namespace
}  // namespace ehs::services
