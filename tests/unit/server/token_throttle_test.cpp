// A client guessing the operator token is slowed; nobody else is.
#include "live/token_throttle.hpp"

#include <gtest/gtest.h>

using server::TokenThrottle;
using namespace std::chrono_literals;

TEST(TokenThrottle, TenWrongTokensInAMinuteLockTheAddressOutForAMinute) {
    TokenThrottle throttle;
    const TokenThrottle::Clock::time_point t0{};
    for (int k = 0; k < 9; ++k) {
        throttle.wrong("10.0.0.1", t0 + k * 1s);
        EXPECT_EQ(throttle.wait_s("10.0.0.1", t0 + k * 1s), 0) << k;
    }
    throttle.wrong("10.0.0.1", t0 + 9s);
    EXPECT_EQ(throttle.wait_s("10.0.0.1", t0 + 9s), 60);
    EXPECT_EQ(throttle.wait_s("10.0.0.1", t0 + 68500ms), 1);
    EXPECT_EQ(throttle.wait_s("10.0.0.2", t0 + 10s), 0) << "another address is not held up";
    EXPECT_EQ(throttle.wait_s("10.0.0.1", t0 + 69s), 0) << "the lockout ends";
    throttle.wrong("10.0.0.1", t0 + 70s);
    EXPECT_EQ(throttle.wait_s("10.0.0.1", t0 + 70s), 0) << "and the count starts again";
}

TEST(TokenThrottle, WrongTokensFurtherApartThanTheWindowNeverLock) {
    TokenThrottle throttle;
    const TokenThrottle::Clock::time_point t0{};
    for (int k = 0; k < 20; ++k) {
        throttle.wrong("10.0.0.1", t0 + k * 16s);  // four a minute
        EXPECT_EQ(throttle.wait_s("10.0.0.1", t0 + k * 16s), 0) << k;
    }
}

TEST(TokenThrottle, ItsMemoryIsBoundedAndALockedAddressIsKeptOverStaleOnes) {
    TokenThrottle throttle;
    const TokenThrottle::Clock::time_point t0{};
    for (int k = 0; k < TokenThrottle::kMaxWrong; ++k)
        throttle.wrong("guesser", t0);
    for (std::size_t k = 0; k < 2 * TokenThrottle::kMaxAddresses; ++k)
        throttle.wrong("a" + std::to_string(k), t0 + 1s);
    EXPECT_GT(throttle.wait_s("guesser", t0 + 2s), 0);
}
