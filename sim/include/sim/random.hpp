#pragma once
// Counter-based randomness (ARCHITECTURE.md section 2, determinism).
//
// Every random number is a pure function of (seed, tick, robot, purpose): nothing depends on the
// order in which robots are evaluated or on how many threads evaluate them, so a replay that
// re-simulates from a keyframe draws exactly the numbers the live run drew.
#include <cstdint>

namespace sim {

// What a random number is for; part of the key so that two uses in one tick never share a draw.
enum class RandomPurpose : std::uint32_t {
    spawn_x = 1,
    spawn_y = 2,
    spawn_heading = 3,
    turn_noise_u1 = 4,
    turn_noise_u2 = 5,
    link_choice = 6,
    link_burst = 7,  // the radio link's Gilbert-Elliott state (sim/radio_link.hpp)
    link_loss = 8,
    link_jitter = 9,
    downlink_jitter = 10,
};

struct RandomKey {
    std::uint64_t seed = 0;
    std::uint64_t tick = 0;
    std::uint32_t robot = 0;
    RandomPurpose purpose = RandomPurpose::spawn_x;
};

// 64 well-mixed bits for the key.
std::uint64_t random_bits(const RandomKey& key);

// Uniform in [0, 1), 53 bits of resolution.
double random_uniform(const RandomKey& key);

// Standard normal (mean 0, standard deviation 1) by Box-Muller from two keyed uniforms:
// `key` and the same key with `second_purpose`.
double random_normal(const RandomKey& key, RandomPurpose second_purpose);

}  // namespace sim
