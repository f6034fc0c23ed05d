// Encoding and decoding a 10,000-robot state frame, and its size against the same state as JSON.
#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>

#include "proto/frame.hpp"

namespace {

sim::Simulation& field() {
    static sim::Simulation simulation = [] {
        sim::Scenario s = sim::load_scenario("open_field");
        s.world.bounds = {0, 0, 190, 190};
        s.swarm.count = 10000;
        s.swarm.spawn = {1, 1, 189, 189};
        s.route.clear();
        s.goal.reset();
        sim::Simulation sim(s);
        sim.step();
        return sim;
    }();
    return simulation;
}

void BM_QuantiseFrame10k(benchmark::State& state) {
    for (auto _ : state) {
        benchmark::DoNotOptimize(
            proto::frame_from_simulation(field(), proto::FrameKind::live, false));
    }
}

void BM_EncodeFrame10k(benchmark::State& state) {
    const auto frame = proto::frame_from_simulation(field(), proto::FrameKind::live, false);
    std::string bytes;
    for (auto _ : state) {
        proto::encode_frame(frame, bytes);
        benchmark::DoNotOptimize(bytes.data());
    }
    state.counters["bytes"] = static_cast<double>(bytes.size());
    state.counters["bytes_per_robot"] = static_cast<double>(bytes.size() - 80) / 10000.0;
}

void BM_DecodeFrame10k(benchmark::State& state) {
    const std::string bytes =
        proto::encode_frame(proto::frame_from_simulation(field(), proto::FrameKind::live, false));
    for (auto _ : state)
        benchmark::DoNotOptimize(proto::decode_frame(bytes));
}

void BM_SameStateAsJson(benchmark::State& state) {
    std::string text;
    for (auto _ : state) {
        nlohmann::json robots = nlohmann::json::array();
        const auto& s = field();
        for (std::size_t i = 0; i < s.robots().size(); ++i) {
            const auto& r = s.robots()[i];
            robots.push_back(
                {r.position.x(), r.position.y(), r.heading, s.decisions()[i].mu, r.link_up});
        }
        text = nlohmann::json{{"tick", s.tick()}, {"robots", robots}}.dump();
        benchmark::DoNotOptimize(text.data());
    }
    state.counters["bytes"] = static_cast<double>(text.size());
}

}  // namespace

BENCHMARK(BM_QuantiseFrame10k)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EncodeFrame10k)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DecodeFrame10k)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SameStateAsJson)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
