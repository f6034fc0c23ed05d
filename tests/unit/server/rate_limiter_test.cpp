// The per-connection token bucket.
#include <gtest/gtest.h>

#include <chrono>

#include "live/transport/rate_limiter.hpp"

using namespace server;

TEST(RateLimiter, AllowsTheBurstThenTheRate) {
    RateLimiter limiter(10, 20);
    const auto t0 = RateLimiter::Clock::now();
    int allowed = 0;
    for (int i = 0; i < 50; ++i)
        allowed += limiter.allow(t0);
    EXPECT_EQ(allowed, 20);
    EXPECT_FALSE(limiter.allow(t0 + std::chrono::milliseconds(50)));  // half a token
    EXPECT_TRUE(limiter.allow(t0 + std::chrono::milliseconds(100)));
    // A long pause refills to the burst, not beyond.
    allowed = 0;
    for (int i = 0; i < 50; ++i)
        allowed += limiter.allow(t0 + std::chrono::seconds(60));
    EXPECT_EQ(allowed, 20);
}
