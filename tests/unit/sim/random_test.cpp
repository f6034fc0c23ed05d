#include "sim/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using sim::RandomKey;
using sim::RandomPurpose;

TEST(Random, SameKeySameNumber) {
    const RandomKey key{42, 7, 3, RandomPurpose::turn_noise_u1};
    EXPECT_EQ(sim::random_bits(key), sim::random_bits(key));
}

TEST(Random, EveryKeyPartChangesTheNumber) {
    const RandomKey base{42, 7, 3, RandomPurpose::turn_noise_u1};
    std::set<std::uint64_t> seen = {sim::random_bits(base)};
    RandomKey k = base;
    k.seed = 43;
    seen.insert(sim::random_bits(k));
    k = base;
    k.tick = 8;
    seen.insert(sim::random_bits(k));
    k = base;
    k.robot = 4;
    seen.insert(sim::random_bits(k));
    k = base;
    k.purpose = RandomPurpose::turn_noise_u2;
    seen.insert(sim::random_bits(k));
    EXPECT_EQ(seen.size(), 5u);
}

TEST(Random, UniformAndNormalHaveTheRightMoments) {
    constexpr int kCount = 200000;
    double sum_u = 0, sum_n = 0, sum_n2 = 0;
    for (int i = 0; i < kCount; ++i) {
        const RandomKey key{1, static_cast<std::uint64_t>(i), 0, RandomPurpose::turn_noise_u1};
        const double u = sim::random_uniform(key);
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        sum_u += u;
        const double n = sim::random_normal(key, RandomPurpose::turn_noise_u2);
        ASSERT_TRUE(std::isfinite(n));
        sum_n += n;
        sum_n2 += n * n;
    }
    EXPECT_NEAR(sum_u / kCount, 0.5, 0.005);
    EXPECT_NEAR(sum_n / kCount, 0.0, 0.01);
    EXPECT_NEAR(sum_n2 / kCount, 1.0, 0.02);
}
