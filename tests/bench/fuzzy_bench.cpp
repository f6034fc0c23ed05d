// One controller evaluation: our exact centroid against fuzzylite's sampled centroid
// (resolution 1,000) on the shipped rule base.
#include <benchmark/benchmark.h>

#include "fuzzylite_engine.hpp"
#include "sim/random.hpp"

namespace {

constexpr std::uint32_t kInputs = 1024;

std::pair<double, double> input(std::uint32_t k) {
    return {sim::random_uniform({5, k, 0, sim::RandomPurpose::spawn_x}),
            sim::random_uniform({5, k, 0, sim::RandomPurpose::spawn_y})};
}

void BM_FuzzyOurs(benchmark::State& state) {
    const sim::FuzzyController controller(sim::default_fuzzy());
    std::uint32_t k = 0;
    for (auto _ : state) {
        const auto [d, s] = input(k++ % kInputs);
        benchmark::DoNotOptimize(controller.integrity(d, s));
    }
}

void BM_FuzzyliteResolution1000(benchmark::State& state) {
    testing_support::FuzzyliteController controller(sim::default_fuzzy(), 1000);
    std::uint32_t k = 0;
    for (auto _ : state) {
        const auto [d, s] = input(k++ % kInputs);
        benchmark::DoNotOptimize(controller.integrity(d, s));
    }
}

}  // namespace

BENCHMARK(BM_FuzzyOurs);
BENCHMARK(BM_FuzzyliteResolution1000);

BENCHMARK_MAIN();
