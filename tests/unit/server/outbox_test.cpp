// What a cluster member queues for NATS: in order, bounded, a frame replacing the one of its
// subject not sent yet.
#include "live/cluster/outbox.hpp"

#include <gtest/gtest.h>

#include <thread>

using server::Outbox;

TEST(Outbox, MessagesGoInOrderAndAFrameTakesThePlaceOfItsUnsentPredecessor) {
    Outbox box(1 << 20);
    ASSERT_TRUE(box.put({"m.1.ctl", "presence", "", false}));
    ASSERT_TRUE(box.put({"m.1.frame", "tick 1", "", true}));
    ASSERT_TRUE(box.put({"m.2.frame", "other tick 1", "", true}));
    ASSERT_TRUE(box.put({"m.1.ctl", "event", "", false}));
    for (int tick = 2; tick <= 300; ++tick)  // a stall: 300 ticks that nobody sends
        ASSERT_TRUE(box.put({"m.1.frame", "tick " + std::to_string(tick), "", true}));
    const auto taken = box.take();
    ASSERT_EQ(taken.size(), 4u);
    EXPECT_EQ(taken[0].data, "presence");
    EXPECT_EQ(taken[1].data, "tick 300") << "the newest frame, in the first one's place";
    EXPECT_EQ(taken[2].data, "other tick 1");
    EXPECT_EQ(taken[3].data, "event");
    EXPECT_EQ(box.queued_bytes(), 0u);
}

TEST(Outbox, BeyondItsBytesAMessageIsDroppedAndCountedAndCloseWakesTheSender) {
    Outbox box(10);
    EXPECT_TRUE(box.put({"a", "12345", "", false}));
    EXPECT_TRUE(box.put({"b", "67890", "", false}));
    EXPECT_FALSE(box.put({"c", "x", "", false}));
    EXPECT_EQ(box.dropped(), 1u);
    EXPECT_EQ(box.take().size(), 2u);
    std::thread sender([&] { EXPECT_TRUE(box.take().empty()); });
    box.close();
    sender.join();
    EXPECT_FALSE(box.put({"d", "y", "", false})) << "closed";
}
