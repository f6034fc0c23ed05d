// Who in a cluster has gone silent: the node's view of its edges and the edge's of nodes and
// other edges share these rules.
#include "live/cluster/liveness.hpp"

#include <gtest/gtest.h>

using server::Liveness;
using namespace std::chrono_literals;

TEST(Liveness, AMemberSilentLongerThanTheLimitIsTakenOnce) {
    const Liveness::Clock::time_point t0{};
    Liveness heard(3s, t0);
    heard.heard("a", t0);
    heard.heard("b", t0 + 2s);
    heard.echoed(t0 + 2s);  // the owner's own heartbeat comes back: the link carries messages
    EXPECT_TRUE(heard.take_silent(t0 + 3s).empty()) << "exactly the limit is not too long";
    EXPECT_EQ(heard.take_silent(t0 + 4s), std::vector<std::string>{"a"});
    EXPECT_TRUE(heard.take_silent(t0 + 4s).empty()) << "a silent member is forgotten";
    heard.echoed(t0 + 5s);
    EXPECT_EQ(heard.take_silent(t0 + 6s), std::vector<std::string>{"b"});
}

TEST(Liveness, HearingAgainOrReconnectingRestartsTheSilence) {
    const Liveness::Clock::time_point t0{};
    Liveness heard(3s, t0);
    heard.heard("a", t0);
    heard.heard("b", t0);
    heard.heard("a", t0 + 3s);
    heard.echoed(t0 + 3s);
    EXPECT_EQ(heard.take_silent(t0 + 4s), std::vector<std::string>{"b"});
    heard.heard("c", t0 + 4s);
    heard.reconnected(t0 + 10s);  // the link was down from 4 s to 10 s: nobody could be heard
    heard.echoed(t0 + 10s);
    EXPECT_TRUE(heard.take_silent(t0 + 12s).empty());
    for (auto at = t0 + 12s; at <= t0 + 20s; at += 2s)
        heard.echoed(at);
    heard.forget("c");
    EXPECT_EQ(heard.take_silent(t0 + 20s), std::vector<std::string>{"a"});
}

// A stalled NATS server: the link looks up but carries nothing, the owner's own heartbeat among
// it. Nobody is taken for silent then, and once the echo is back everyone's silence starts anew.
TEST(Liveness, WithoutItsOwnEchoTheOwnerBlamesTheLinkNotTheOthers) {
    const Liveness::Clock::time_point t0{};
    Liveness heard(3s, t0);
    heard.heard("a", t0);
    heard.echoed(t0 + 1s);
    EXPECT_TRUE(heard.take_silent(t0 + 4s + 500ms).empty()) << "no echo for 3.5 s: the link";
    EXPECT_TRUE(heard.take_silent(t0 + 11s).empty());
    heard.echoed(t0 + 11s);  // the stall is over: what "a" said during it was lost
    EXPECT_TRUE(heard.take_silent(t0 + 13s).empty());
    heard.echoed(t0 + 14s);
    EXPECT_EQ(heard.take_silent(t0 + 14s + 500ms), std::vector<std::string>{"a"});
}
