// An edge's rule for frames that come too late over the cluster (a stalled NATS server's burst).
#include "live/cluster/late_frames.hpp"

#include <gtest/gtest.h>

using server::LateFrames;

TEST(LateFrames, FramesOnTimeAreShownWhateverTheClocksOffsetAndAStallsBacklogIsNot) {
    LateFrames frames;
    const double offset = 3600.5;  // the edge's clock is an hour ahead of the node's
    double t = 1000;
    for (int k = 0; k < 30; ++k, t += 1.0 / 30)
        EXPECT_FALSE(frames.late(t, t + offset + 0.002 * (k % 3))) << k;
    // A stall of 10 s: the frames sent meanwhile arrive together at its end.
    const double resumed = t + 10;
    for (double sent = t; sent < resumed - 1.0; sent += 1.0 / 30)
        EXPECT_TRUE(frames.late(sent, resumed + offset)) << "sent " << sent - t << " s in";
    EXPECT_FALSE(frames.late(resumed - 0.5, resumed + offset)) << "half a second old is shown";
    EXPECT_FALSE(frames.late(resumed + 0.1, resumed + 0.1 + offset + 0.003));
}

TEST(LateFrames, ANodeClockThatStepsBackIsFollowedAfterTenSecondsOfLateFrames) {
    LateFrames frames;
    EXPECT_FALSE(frames.late(100, 100.01));
    // The node's clock steps back by a minute: every frame now looks a minute late.
    double arrived = 101;
    for (; arrived < 111; arrived += 0.5)
        EXPECT_TRUE(frames.late(arrived - 60, arrived));
    EXPECT_FALSE(frames.late(arrived - 60, arrived)) << "ten seconds of late frames: recalibrated";
    EXPECT_FALSE(frames.late(arrived + 0.5 - 60, arrived + 0.5));
}

TEST(LateFrames, AFrameSentBeforeTheLinkCameBackWaitedInABufferAndIsDroppedHoweverFresh) {
    LateFrames frames;
    const double offset = -7.25;  // the edge's clock behind the node's
    double t = 500;
    for (int k = 0; k < 30; ++k, t += 1.0 / 30)
        EXPECT_FALSE(frames.late(t, t + offset + 0.001));
    // Half a second without a link; it comes back, and the node's reconnect buffer hands over
    // the frame it sent as the link went down, well within kLateBy.
    const double died = t;
    const double up = died + 0.5 + offset;
    frames.link_up(up);
    EXPECT_TRUE(frames.late(died, up + 0.1)) << "sent before the link came back";
    EXPECT_FALSE(frames.late(died + 0.6, died + 0.6 + offset + 0.002)) << "sent after it";
}

TEST(LateFrames, ANodeClockThatStepsBackAfterAReconnectionIsStillFollowed) {
    LateFrames frames;
    EXPECT_FALSE(frames.late(100, 100.01));
    frames.link_up(101);
    double arrived = 102;
    for (; arrived < 112; arrived += 0.5)
        EXPECT_TRUE(frames.late(arrived - 30, arrived));
    EXPECT_FALSE(frames.late(arrived - 30, arrived)) << "recalibrated";
}
