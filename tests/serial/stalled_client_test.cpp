// Tests that measure delivery under load: they run alone (ctest RUN_SERIAL), because on a 2-core
// machine another test's CPU would starve the server and cost frames that no slow client caused.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "frame_tally.hpp"
#include "live_server.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using namespace testing_support;

TEST(WebSocket, AStalledClientIsDroppedWithoutSlowingTheOthers) {
    // 1,000 robots: 8 KB frames, so that a client that does not read fills its buffers in
    // seconds. 49 healthy observers read on their own threads.
    ServerProcess server(server_args({"--scenario", temp_scenario("stall", 1000), "--stall-timeout",
                                      "1", "--send-buffer", "65536"}));
    WsClient stalled(server.port(), WsOptions{"", 4096});
    hello_observer(stalled, "stalled");
    const auto rss_start = resident_kib(server.pid());
    constexpr int kHealthy = 49;
    std::vector<std::thread> readers;
    std::vector<FrameTally> tallies(kHealthy);
    std::atomic<int> failures{0};
    for (int i = 0; i < kHealthy; ++i) {
        readers.emplace_back([&, i] {
            try {
                WsClient client(server.port());
                hello_observer(client, "healthy " + std::to_string(i));
                tallies[i] = tally_frames(client, 8s);
            } catch (const std::exception&) {
                ++failures;
            }
        });
    }
    for (auto& t : readers)
        t.join();
    EXPECT_EQ(failures, 0);
    for (int i = 0; i < kHealthy; ++i) {
        EXPECT_TRUE(tallies[i].kept_at_least(99))
            << "client " << i << " got " << tallies[i].received << " of " << tallies[i].span;
    }
    EXPECT_EQ(metric(server.port(),
                     "swarmpilot_connections_closed_total{protocol=\"native\",reason=\"stalled\"}"),
              1);
    EXPECT_GE(metric(server.port(), "swarmpilot_frames_dropped_total{protocol=\"native\"}"), 1);
    // What is queued is at most a frame and a few control messages a client, not a backlog.
    EXPECT_LT(metric(server.port(), "swarmpilot_outbound_queued_bytes"), 60 * 9000);
    EXPECT_LT(resident_kib(server.pid()), rss_start + 64 * 1024);
}

// A Foxglove client gets the same treatment: subscribed to the robots (a 1,000-robot point
// cloud is about 27 KB a tick) and never reading, it loses whole ticks, then is dropped, while
// a native observer beside it keeps every frame.
TEST(WebSocket, AStalledFoxgloveClientLosesTicksAndIsDroppedWithoutSlowingTheOthers) {
    ServerProcess server(server_args({"--scenario", temp_scenario("stall", 1000), "--stall-timeout",
                                      "1", "--send-buffer", "65536"}));
    WsOptions foxglove{"", 4096};
    foxglove.subprotocols = "foxglove.websocket.v1";
    WsClient stalled(server.port(), foxglove);
    stalled.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
    WsClient healthy(server.port());
    hello_observer(healthy, "healthy");
    const FrameTally tally = tally_frames(healthy, 6s);
    EXPECT_TRUE(tally.kept_at_least(99)) << tally.received << " of " << tally.span;
    EXPECT_GE(metric(server.port(), "swarmpilot_frames_dropped_total{protocol=\"foxglove\"}"), 1);
    EXPECT_EQ(
        metric(server.port(),
               "swarmpilot_connections_closed_total{protocol=\"foxglove\",reason=\"stalled\"}"),
        1);
    EXPECT_EQ(metric(server.port(),
                     "swarmpilot_connections_closed_total{protocol=\"native\",reason=\"stalled\"}"),
              0);
}
