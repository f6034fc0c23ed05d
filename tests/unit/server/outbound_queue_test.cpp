// A connection's send queue: control messages kept, only the newest frame.
#include <gtest/gtest.h>

#include "live/outbound_queue.hpp"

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
