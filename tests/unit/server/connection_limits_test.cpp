#include "live/transport/connection_limits.hpp"

#include <gtest/gtest.h>

using server::ConnectionLimits;

TEST(ConnectionLimits, HttpPlacesAreCappedAndComeBackWhenReleasedOrUpgraded) {
    std::atomic<std::int64_t> gauge{0};
    ConnectionLimits limits(2, 100, gauge);
    auto a = limits.admit("10.0.0.1");
    auto b = limits.admit("10.0.0.2");
    ASSERT_TRUE(a.hold && b.hold);
    const auto third = limits.admit("10.0.0.3");
    EXPECT_FALSE(third.hold);
    EXPECT_EQ(third.refusal, ConnectionLimits::Refusal::http_full);
    EXPECT_EQ(gauge.load(), 2);
    a.hold->upgraded();  // a WebSocket now: it leaves the HTTP count
    a.hold->upgraded();  // twice changes nothing
    EXPECT_EQ(gauge.load(), 1);
    EXPECT_TRUE(limits.admit("10.0.0.3").hold);  // and is given back at once
    b.hold.reset();
    EXPECT_EQ(limits.http_connections(), 0u);  // the one admitted above is gone too
    a.hold.reset();
    EXPECT_EQ(gauge.load(), 0);
}

TEST(ConnectionLimits, OneAddressIsCappedWhateverItsConnectionsAre) {
    std::atomic<std::int64_t> gauge{0};
    ConnectionLimits limits(100, 2, gauge);
    auto first = limits.admit("10.0.0.1");
    first.hold->upgraded();  // a WebSocket still counts against its address
    auto second = limits.admit("10.0.0.1");
    const auto third = limits.admit("10.0.0.1");
    EXPECT_FALSE(third.hold);
    EXPECT_EQ(third.refusal, ConnectionLimits::Refusal::per_ip);
    EXPECT_TRUE(limits.admit("10.0.0.2").hold);  // another address is not affected
    first.hold.reset();
    EXPECT_TRUE(limits.admit("10.0.0.1").hold);
}
