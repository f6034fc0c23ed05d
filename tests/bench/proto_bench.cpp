// Quantising, encoding and decoding a state frame of 10,000 and 100,000 robots, and its size
// against the same state as JSON; what a Foxglove client costs the server each tick at 1,000
// and 10,000 robots (the point cloud and the figures), beside the native frame of the same size.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "proto/foxglove_topics.hpp"
#include "proto/frame.hpp"
#include "proto/view_frame.hpp"

namespace {

// The open field's density (0.3 robots per m^2) for `count` robots, one step in.
const sim::Simulation& field(int count) {
    static std::map<int, std::unique_ptr<sim::Simulation>> fields;
    auto& simulation = fields[count];
    if (!simulation) {
        sim::Scenario s = sim::load_scenario("open_field");
        const double side = std::sqrt(count / 0.3) + 2.0;
        s.world.bounds = {0, 0, side, side};
        s.swarm.count = count;
        s.swarm.spawn = {1, 1, side - 1, side - 1};
        s.route.clear();
        s.goal.reset();
        simulation = std::make_unique<sim::Simulation>(s);
        simulation->step();
    }
    return *simulation;
}

int robots(const benchmark::State& state) {
    return static_cast<int>(state.range(0));
}

void BM_QuantiseFrame(benchmark::State& state) {
    const auto& simulation = field(robots(state));
    for (auto _ : state) {
        benchmark::DoNotOptimize(
            proto::frame_from_simulation(simulation, proto::FrameKind::live, false));
    }
}

void BM_EncodeFrame(benchmark::State& state) {
    const auto frame =
        proto::frame_from_simulation(field(robots(state)), proto::FrameKind::live, false);
    std::string bytes;
    for (auto _ : state) {
        proto::encode_frame(frame, bytes);
        benchmark::DoNotOptimize(bytes.data());
    }
    state.counters["bytes"] = static_cast<double>(bytes.size());
    state.counters["bytes_per_robot"] = static_cast<double>(bytes.size() - 80) / robots(state);
}

// What the server does once a tick for every live frame.
void BM_QuantiseAndEncodeFrame(benchmark::State& state) {
    const auto& simulation = field(robots(state));
    std::string bytes;
    for (auto _ : state) {
        proto::encode_frame(proto::frame_from_simulation(simulation, proto::FrameKind::live, false),
                            bytes);
        benchmark::DoNotOptimize(bytes.data());
    }
}

// What a zoomed-in observer costs and gets: a 30 x 20 m view in the middle of the field on a
// 1440 x 900 drawing, built from the tick's whole frame.
void BM_ViewFrame(benchmark::State& state) {
    const auto full =
        proto::frame_from_simulation(field(robots(state)), proto::FrameKind::live, false);
    const double mid = (full.bounds[2] - full.bounds[0]) / 2;
    const proto::ViewRequest view{mid - 15, mid - 10, mid + 15, mid + 10, 1440, 900};
    std::optional<std::string> bytes;
    for (auto _ : state) {
        bytes = proto::encode_view_of(full, view);
        benchmark::DoNotOptimize(bytes);
    }
    const auto whole = static_cast<double>(proto::encode_frame(full).size());
    state.counters["bytes"] = bytes ? static_cast<double>(bytes->size()) : whole;
    state.counters["of_whole_frame"] = state.counters["bytes"] / whole;
}

void BM_DecodeFrame(benchmark::State& state) {
    const std::string bytes = proto::encode_frame(
        proto::frame_from_simulation(field(robots(state)), proto::FrameKind::live, false));
    for (auto _ : state)
        benchmark::DoNotOptimize(proto::decode_frame(bytes));
}

void BM_SameStateAsJson(benchmark::State& state) {
    std::string text;
    for (auto _ : state) {
        nlohmann::json robots = nlohmann::json::array();
        const auto& s = field(10000);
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

// The tick's share, made once for every Foxglove client: the robots packed at float32, and the
// swarm's figures (the largest group is a union-find over the neighbour pairs).
void BM_FoxgloveTick(benchmark::State& state) {
    const auto& simulation = field(robots(state));
    std::string points;
    for (auto _ : state) {
        proto::foxglove::pack_robot_points(simulation, points);
        benchmark::DoNotOptimize(proto::foxglove::swarm_sample(simulation));
    }
}

// The /swarm/robots message: foxglove.PointCloud JSON with the points in base64, made once a
// tick and shared; then its 13-byte messageData header per client.
void BM_FoxgloveRobotsMessage(benchmark::State& state) {
    const auto& simulation = field(robots(state));
    std::string points;
    proto::foxglove::pack_robot_points(simulation, points);
    std::string message;
    for (auto _ : state) {
        message = proto::foxglove::robots_message(points, 1000);
        benchmark::DoNotOptimize(message.data());
    }
    state.counters["bytes"] = static_cast<double>(message.size());
    state.counters["bytes_per_robot"] = static_cast<double>(message.size()) / robots(state);
    state.counters["native_frame_bytes"] = static_cast<double>(
        proto::encode_frame(proto::frame_from_simulation(simulation, proto::FrameKind::live, false))
            .size());
}

}  // namespace

BENCHMARK(BM_FoxgloveTick)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FoxgloveRobotsMessage)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QuantiseAndEncodeFrame)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QuantiseFrame)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EncodeFrame)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QuantiseAndEncodeFrame)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ViewFrame)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DecodeFrame)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SameStateAsJson)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
