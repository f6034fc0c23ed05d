#include "sim/random.hpp"

#include <cmath>
#include <numbers>

namespace sim {
namespace {

// The SplitMix64 finaliser: a bijection on 64 bits with full avalanche.
std::uint64_t mix(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

}  // namespace

std::uint64_t random_bits(const RandomKey& key) {
    std::uint64_t h = mix(key.seed);
    h = mix(h ^ key.tick);
    h = mix(h ^ ((static_cast<std::uint64_t>(key.robot) << 32) |
                 static_cast<std::uint64_t>(key.purpose)));
    return h;
}

double random_uniform(const RandomKey& key) {
    return static_cast<double>(random_bits(key) >> 11) * 0x1.0p-53;
}

double random_normal(const RandomKey& key, RandomPurpose second_purpose) {
    RandomKey second = key;
    second.purpose = second_purpose;
    const double u1 = 1.0 - random_uniform(key);  // (0, 1]: log stays finite
    const double u2 = random_uniform(second);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace sim
