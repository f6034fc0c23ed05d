// A connection's send queue: control messages kept, only the newest frame.
#include <gtest/gtest.h>

#include "live/transport/outbound_queue.hpp"

using namespace server;

TEST(OutboundQueue, KeepsEveryControlMessageAndOnlyTheNewestFrame) {
    OutboundQueue q;
    auto text = [](std::string s) { return std::make_shared<const std::string>(std::move(s)); };
    q.offer_frame(text("frame 1"));
    q.push_control(text("ack 1"));
    q.offer_frame(text("frame 2"));
    q.push_control(text("presence"));
    q.offer_frame(text("frame 3"));
    EXPECT_EQ(q.frames_dropped(), 2u);
    EXPECT_EQ(q.queued_bytes(), std::string("ack 1presenceframe 3").size());
    auto next = q.take();
    EXPECT_EQ(*next->data, "ack 1");
    EXPECT_FALSE(next->binary);
    EXPECT_EQ(*q.take()->data, "presence");
    next = q.take();
    EXPECT_EQ(*next->data, "frame 3");
    EXPECT_TRUE(next->binary);
    EXPECT_FALSE(q.take().has_value());
    EXPECT_EQ(q.queued_bytes(), 0u);
}

// A frame of several parts (a Foxglove tick) is replaced whole while not begun, and once begun
// its parts go out together, before any newer frame.
TEST(OutboundQueue, AFrameOfSeveralPartsIsReplacedWholeAndSentWhole) {
    OutboundQueue q;
    auto bytes = [](std::string s) { return std::make_shared<const std::string>(std::move(s)); };
    q.offer_frame({bytes("t1"), bytes("robots 1"), bytes("metrics 1")});
    q.offer_frame({bytes("t2"), bytes("robots 2"), bytes("metrics 2")});
    EXPECT_EQ(q.frames_dropped(), 1u);
    EXPECT_EQ(q.queued_bytes(), std::string("t2robots 2metrics 2").size());
    auto first = q.take();
    EXPECT_EQ(*first->data, "t2");
    EXPECT_TRUE(first->frame_start);
    q.offer_frame({bytes("t3"), bytes("robots 3")});
    q.push_control(bytes("world"), true);
    auto next = q.take();
    EXPECT_EQ(*next->data, "world");  // control first, and binary as asked
    EXPECT_TRUE(next->binary);
    EXPECT_FALSE(next->frame_start);
    EXPECT_EQ(*q.take()->data, "robots 2");  // the begun frame goes on
    next = q.take();
    EXPECT_EQ(*next->data, "metrics 2");
    EXPECT_FALSE(next->frame_start);
    next = q.take();
    EXPECT_EQ(*next->data, "t3");
    EXPECT_TRUE(next->frame_start);
    EXPECT_EQ(*q.take()->data, "robots 3");
    EXPECT_FALSE(q.take().has_value());
    EXPECT_EQ(q.queued_bytes(), 0u);
    EXPECT_EQ(q.frames_dropped(), 1u);
}
