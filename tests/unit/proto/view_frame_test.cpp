// View frames: which robots a view holds, the density grid of the others, the bytes both ways,
// and the decoder's refusals.
#include "proto/view_frame.hpp"

#include <gtest/gtest.h>

#include <numeric>

#include "sim/random.hpp"

namespace {

// `n` robots scattered over a 100 x 50 m world.
proto::StateFrame scattered(std::uint32_t n) {
    proto::StateFrame f;
    f.tick = 9;
    f.bounds[2] = 100;
    f.bounds[3] = 50;
    for (std::uint32_t i = 0; i < n; ++i) {
        const auto q = [&](sim::RandomPurpose p) {
            return static_cast<std::uint16_t>(sim::random_uniform({4, 0, i, p}) * 65535.0);
        };
        f.robots.push_back({q(sim::RandomPurpose::spawn_x), q(sim::RandomPurpose::spawn_y),
                            static_cast<std::uint16_t>(i), static_cast<std::uint8_t>(i % 256),
                            static_cast<std::uint8_t>(i % 8)});
    }
    return f;
}

const proto::ViewRequest kCorner{10, 5, 30, 20, 320, 160};  // a 40 x 20 cell grid

}  // namespace

TEST(ViewFrame, HoldsTheRobotsInsideAndCountsEveryOtherInItsCell) {
    const auto full = scattered(5000);
    const auto view = proto::view_of(full, kCorner);
    ASSERT_TRUE(view.view.has_value());
    const proto::ViewSection& v = *view.view;
    EXPECT_EQ(view.flags & proto::frame_flags::view, proto::frame_flags::view);
    EXPECT_EQ(v.swarm_count, 5000u);
    EXPECT_EQ(v.cols, 40);
    EXPECT_EQ(v.rows, 20);
    std::vector<std::uint16_t> expected(40 * 20, 0);
    std::vector<std::uint32_t> inside;
    for (std::size_t i = 0; i < full.robots.size(); ++i) {
        const double x = full.x(i), y = full.y(i);
        if (x >= 10 && x <= 30 && y >= 5 && y <= 20) {
            inside.push_back(static_cast<std::uint32_t>(i));
        } else {
            const int cx = full.robots[i].x * 40 / 65536;
            const int cy = full.robots[i].y * 20 / 65536;
            ++expected[static_cast<std::size_t>(cy * 40 + cx)];
        }
    }
    EXPECT_EQ(v.robot_index, inside);
    EXPECT_EQ(v.density, expected);
    ASSERT_EQ(view.robots.size(), inside.size());
    for (std::size_t k = 0; k < inside.size(); ++k)
        EXPECT_EQ(view.robots[k].heading, full.robots[inside[k]].heading);
    EXPECT_GT(inside.size(), 200u);  // the corner is 6% of the world
}

// The quantised bounds of the rectangle must select exactly what decoding each robot would: on
// the edges too, for rectangles that start and end on quantisation steps and between them.
TEST(ViewFrame, RobotsOnTheRectanglesEdgesAreInside) {
    proto::StateFrame full;
    full.bounds[2] = 100;
    full.bounds[3] = 50;
    for (std::uint32_t q = 0; q < 65536; q += 7)
        full.robots.push_back(
            {static_cast<std::uint16_t>(q), static_cast<std::uint16_t>(q), 0, 0, 0});
    for (const double edge : {0.0, 10.0, full.x(300), full.x(301) - 1e-9, 99.99, 100.0}) {
        const proto::ViewRequest request{edge, 0, 100, 50, 64, 64};
        const auto view = proto::view_of(full, request);
        std::vector<std::uint32_t> inside;
        for (std::size_t i = 0; i < full.robots.size(); ++i) {
            if (full.x(i) >= edge && full.y(i) <= 50)
                inside.push_back(static_cast<std::uint32_t>(i));
        }
        EXPECT_EQ(view.view->robot_index, inside) << "left edge " << edge;
    }
}

TEST(ViewFrame, EncodesAndDecodesToTheSameFrame) {
    const auto view = proto::view_of(scattered(3000), kCorner);
    const std::string bytes = proto::encode_frame(view);
    EXPECT_EQ(bytes.size(), 88 + 24 + 12 * view.robots.size() + 2 * 40 * 20);
    const auto decoded = std::get<proto::StateFrame>(proto::decode_frame(bytes));
    ASSERT_TRUE(decoded.view.has_value());
    EXPECT_EQ(decoded.view->swarm_count, 3000u);
    EXPECT_EQ(decoded.view->robot_index, view.view->robot_index);
    EXPECT_EQ(decoded.view->density, view.view->density);
    EXPECT_EQ(decoded.robots.size(), view.robots.size());
    EXPECT_EQ(proto::encode_frame(decoded), bytes);
}

TEST(ViewFrame, TheDecoderRefusesSectionsThatDoNotAddUp) {
    const std::string good = proto::encode_frame(proto::view_of(scattered(500), kCorner));
    const auto refused = [](std::string bytes, const std::string& words) {
        const auto result = proto::decode_frame(bytes);
        ASSERT_TRUE(std::holds_alternative<proto::FrameError>(result));
        EXPECT_NE(std::get<proto::FrameError>(result).message.find(words), std::string::npos)
            << std::get<proto::FrameError>(result).message;
    };
    refused(good.substr(0, good.size() - 1), "do not hold");
    refused(good.substr(0, 100), "shorter than its 112-byte header");
    std::string swapped = good;  // the first two records' indices, out of order
    std::swap_ranges(swapped.begin() + 112, swapped.begin() + 116, swapped.begin() + 124);
    refused(swapped, "must ascend");
    std::string small_swarm = good;  // the swarm's count below the records
    small_swarm[24] = 1, small_swarm[25] = 0;
    refused(small_swarm, "more robots in the view than in the swarm");
}

TEST(ViewFrame, AViewOverMostOfTheSwarmIsSentWhole) {
    const auto full = scattered(4000);
    EXPECT_FALSE(proto::encode_view_of(full, {-1, -1, 101, 51, 1440, 900}).has_value());
    const auto corner = proto::encode_view_of(full, kCorner);
    ASSERT_TRUE(corner.has_value());
    EXPECT_LT(corner->size(), proto::encode_frame(full).size() / 4);
}

TEST(ViewFrame, TheGridHasACellPerEightPixelsAndAtMost128APerAxis) {
    const auto full = scattered(10);
    const auto wide = proto::view_of(full, {0, 0, 1, 1, 16384, 16});
    EXPECT_EQ(wide.view->cols, 128);
    EXPECT_EQ(wide.view->rows, 2);
    const auto tiny = proto::view_of(full, {0, 0, 1, 1, 20, 20});
    EXPECT_EQ(tiny.view->cols, 2);
    EXPECT_EQ(std::accumulate(tiny.view->density.begin(), tiny.view->density.end(), 0u) +
                  tiny.robots.size(),
              10u);
}
