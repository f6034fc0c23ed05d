// Who in a cluster has gone silent: the node's view of its edges and the edge's of nodes and
// other edges share these rules.
#include "live/cluster/liveness.hpp"

#include <gtest/gtest.h>

using server::Liveness;
using namespace std::chrono_literals;

TEST(Liveness, AMemberSilentLongerThanTheLimitIsTakenOnce) {
    Liveness heard(3s);
    const Liveness::Clock::time_point t0{};
    heard.heard("a", t0);
    heard.heard("b", t0 + 2s);
    EXPECT_TRUE(heard.take_silent(t0 + 3s).empty()) << "exactly the limit is not too long";
    EXPECT_EQ(heard.take_silent(t0 + 4s), std::vector<std::string>{"a"});
    EXPECT_TRUE(heard.take_silent(t0 + 4s).empty()) << "a silent member is forgotten";
    EXPECT_EQ(heard.take_silent(t0 + 6s), std::vector<std::string>{"b"});
}

TEST(Liveness, HearingAgainOrReconnectingRestartsTheSilence) {
    Liveness heard(3s);
    const Liveness::Clock::time_point t0{};
    heard.heard("a", t0);
    heard.heard("b", t0);
    heard.heard("a", t0 + 3s);
    EXPECT_EQ(heard.take_silent(t0 + 4s), std::vector<std::string>{"b"});
    heard.heard("c", t0 + 4s);
    heard.reconnected(t0 + 10s);  // the link was down from 4 s to 10 s: nobody could be heard
    EXPECT_TRUE(heard.take_silent(t0 + 12s).empty());
    heard.forget("c");
    EXPECT_EQ(heard.take_silent(t0 + 20s), std::vector<std::string>{"a"});
}
