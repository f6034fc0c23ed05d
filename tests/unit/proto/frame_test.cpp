#include "proto/frame.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>

#include "proto_vectors.hpp"
#include "server_process.hpp"

using testing_support::read_file;

namespace {

proto::StateFrame frame_of(std::size_t n) {
    proto::StateFrame f;
    f.tick = 77;
    f.time = 2.5;
    f.sent_at = 1797206400.125;
    f.bounds[2] = 100;
    f.bounds[3] = 50;
    f.summary.polarization = 0.5f;
    for (std::size_t i = 0; i < n; ++i) {
        f.robots.push_back({static_cast<std::uint16_t>(i * 31), static_cast<std::uint16_t>(i * 17),
                            static_cast<std::uint16_t>(i * 13), static_cast<std::uint8_t>(i),
                            static_cast<std::uint8_t>(i % 8)});
    }
    return f;
}

}  // namespace

TEST(Frame, RoundTripsAtEverySize) {
    for (std::size_t n : {0u, 1u, 10u, 100000u}) {
        const auto f = frame_of(n);
        const std::string bytes = proto::encode_frame(f);
        ASSERT_EQ(bytes.size(), 88 + 8 * n);
        const auto decoded = proto::decode_frame(bytes);
        ASSERT_TRUE(std::holds_alternative<proto::StateFrame>(decoded)) << n;
        const auto& g = std::get<proto::StateFrame>(decoded);
        EXPECT_EQ(g.tick, 77u);
        EXPECT_EQ(g.time, 2.5);
        EXPECT_EQ(g.sent_at, 1797206400.125);
        EXPECT_EQ(g.summary.polarization, 0.5f);
        ASSERT_EQ(g.robots.size(), n);
        for (std::size_t i = 0; i < n; i += 997) {
            EXPECT_EQ(g.robots[i].x, f.robots[i].x);
            EXPECT_EQ(g.robots[i].flags, f.robots[i].flags);
        }
        EXPECT_EQ(proto::encode_frame(g), bytes);
    }
}

TEST(Frame, QuantisationIsWithinItsDocumentedPrecision) {
    sim::Scenario scenario = sim::load_scenario("open_field");
    sim::Simulation simulation(scenario);
    for (int t = 0; t < 30; ++t)
        simulation.step({0, 0, 5});
    const auto f = proto::frame_from_simulation(simulation, proto::FrameKind::live, true);
    EXPECT_EQ(f.flags, 1);
    const double step = 60.0 / 65535.0;
    for (std::size_t i = 0; i < f.robots.size(); ++i) {
        const auto& r = simulation.robots()[i];
        EXPECT_NEAR(f.x(i), r.position.x(), step / 2 + 1e-6);
        EXPECT_NEAR(f.y(i), r.position.y(), step / 2 + 1e-6);
        EXPECT_NEAR(std::remainder(f.heading(i) - r.heading, 2 * std::numbers::pi), 0.0,
                    std::numbers::pi / 65536 + 1e-9);
        EXPECT_NEAR(f.mu(i), simulation.decisions()[i].mu, 1.0 / 510 + 1e-6);
    }
}

TEST(Frame, BadFramesSayWhatIsWrong) {
    const std::string good = proto::encode_frame(frame_of(3));
    auto error_of = [](const std::string& bytes) {
        const auto r = proto::decode_frame(bytes);
        return std::holds_alternative<proto::FrameError>(r) ? std::get<proto::FrameError>(r).message
                                                            : std::string("(accepted)");
    };
    EXPECT_EQ(error_of(good.substr(0, 40)), "frame: 40 bytes, shorter than the 88-byte header");
    EXPECT_EQ(error_of(good.substr(0, good.size() - 1)), "frame: 111 bytes do not hold 3 robots");
    EXPECT_EQ(error_of(good + "x"), "frame: 113 bytes do not hold 3 robots");
    std::string bad = good;
    bad[0] = 'X';
    EXPECT_EQ(error_of(bad), "frame: wrong magic");
    bad = good;
    bad[4] = 1;
    EXPECT_EQ(error_of(bad), "frame: version 1 is not 2");
    bad = good;
    bad[5] = 9;
    EXPECT_EQ(error_of(bad), "frame: kind 9 is not 1 or 2");
    bad = good;
    bad[27] = 0x7f;  // a robot count of billions
    EXPECT_NE(error_of(bad).find("do not hold"), std::string::npos);
}

TEST(Vectors, CommittedFilesAreWhatTheGeneratorWrites) {
    const std::filesystem::path dir = std::filesystem::path(SWARM_SOURCE_DIR) / "proto" / "vectors";
    for (const auto& [name, contents] : testing_support::proto_vectors()) {
        EXPECT_EQ(read_file(dir / name), contents)
            << name << " is stale: rerun build/dev/tests/proto_vectors proto/vectors";
    }
}

TEST(Vectors, FramesDecode) {
    const std::filesystem::path dir = std::filesystem::path(SWARM_SOURCE_DIR) / "proto" / "vectors";
    for (int n : {0, 1, 10}) {
        const auto r =
            proto::decode_frame(read_file(dir / ("frame_" + std::to_string(n) + ".bin")));
        ASSERT_TRUE(std::holds_alternative<proto::StateFrame>(r)) << n;
        EXPECT_EQ(std::get<proto::StateFrame>(r).robots.size(), static_cast<std::size_t>(n));
    }
}
