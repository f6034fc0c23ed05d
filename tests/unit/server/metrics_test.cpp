// The /metrics histogram and its Prometheus text.
#include <gtest/gtest.h>

#include "live/api/metrics.hpp"

using namespace server;

TEST(Metrics, HistogramIsCumulativeAndRendered) {
    Histogram h({0.001, 0.005});
    h.observe(0.0005);
    h.observe(0.002);
    h.observe(0.002);
    h.observe(0.5);
    const auto s = h.snapshot();
    EXPECT_EQ(s.cumulative, (std::vector<std::uint64_t>{1, 3, 4}));
    EXPECT_NEAR(s.sum, 0.5045, 1e-9);

    ServerMetrics m;
    m.of(WireProtocol::native).frames_sent = 12;
    m.of(WireProtocol::foxglove).frames_sent = 5;
    m.of(WireProtocol::foxglove).observers = 2;
    m.count_rejection(proto::ErrorCode::rate_limited);
    MissionMetrics mission;
    mission.id = 3;
    mission.ticks = 4;
    mission.tick_seconds = s;
    const std::string text = render_metrics(m, {mission}, {});
    EXPECT_NE(text.find("swarmpilot_tick_duration_seconds_bucket{mission=\"3\",le=\"0.005\"} 3"),
              std::string::npos);
    EXPECT_NE(text.find("swarmpilot_tick_duration_seconds_bucket{mission=\"3\",le=\"+Inf\"} 4"),
              std::string::npos);
    EXPECT_NE(text.find("swarmpilot_frames_sent_total{protocol=\"native\"} 12"), std::string::npos);
    EXPECT_NE(text.find("swarmpilot_frames_sent_total{protocol=\"foxglove\"} 5"),
              std::string::npos);
    EXPECT_NE(text.find("swarmpilot_clients{protocol=\"foxglove\",role=\"observer\"} 2"),
              std::string::npos);
    EXPECT_NE(text.find("swarmpilot_messages_rejected_total{reason=\"rate_limited\"} 1"),
              std::string::npos);
    EXPECT_NE(text.find("# TYPE swarmpilot_ticks_total counter"), std::string::npos);
    EXPECT_GT(resident_memory_bytes(), 1u << 20);
}
