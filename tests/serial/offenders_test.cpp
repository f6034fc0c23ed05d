// A stalled client, a slow one and a flooding one beside 100 healthy observers (RUN_SERIAL, as
// the stalled-client test): the healthy keep at least 99% of the frames, the tick's p99 stays
// within its period, the server's memory stays bounded, the stalled and the flooding clients are
// dropped, and the slow one keeps getting the newest frames.
#include <gtest/gtest.h>

#include <atomic>
#include <latch>
#include <map>
#include <sstream>
#include <thread>

#include "frame_tally.hpp"
#include "live_server.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using namespace testing_support;

namespace {

// Cumulative tick-duration histogram of mission 1: upper bound (s) -> ticks at or under it.
std::map<double, double> tick_histogram(std::uint16_t port) {
    std::map<double, double> buckets;
    std::istringstream lines(http_get(port, "/metrics").body);
    const std::string prefix = "swarmpilot_tick_duration_seconds_bucket{mission=\"1\",le=\"";
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind(prefix, 0) != 0)
            continue;
        const std::string le =
            line.substr(prefix.size(), line.find('"', prefix.size()) - prefix.size());
        const double upper = le == "+Inf" ? 1e9 : std::stod(le);
        buckets[upper] = std::stod(line.substr(line.rfind(' ') + 1));
    }
    return buckets;
}

// The smallest bucket bound under which 99% of the ticks between the two snapshots fell.
double p99_bound(const std::map<double, double>& before, const std::map<double, double>& after) {
    const double total = after.rbegin()->second - before.rbegin()->second;
    for (const auto& [upper, count] : after) {
        if (count - before.at(upper) >= 0.99 * total)
            return upper;
    }
    return 1e9;
}

}  // namespace

TEST(Offenders, StalledSlowAndFloodingClientsBesideAHundredHealthyObservers) {
    // ASan keeps freed memory in quarantine (256 MiB by default), which would read as growth.
    setenv("ASAN_OPTIONS", "quarantine_size_mb=8", 1);
    ServerProcess server(server_args({"--scenario", temp_scenario("offenders", 500),
                                      "--stall-timeout", "2", "--send-buffer", "65536"}));
    unsetenv("ASAN_OPTIONS");
    const auto port = server.port();
    const auto ticks_before = tick_histogram(port);

    // The frames are counted from the moment all the healthy have joined: a hundred clients
    // joining at once is the test's setup, not the offenders' doing, and on this 2-core machine
    // a busy moment during it costs those already in a few frames.
    constexpr int kHealthy = 100;
    std::latch all_joined(kHealthy);
    std::vector<std::thread> threads;
    std::vector<FrameTally> tallies(kHealthy);
    std::atomic<int> failures{0};
    for (int i = 0; i < kHealthy; ++i) {
        threads.emplace_back([&, i] {
            bool counted_down = false;
            try {
                WsClient client(port);
                hello_observer(client, "healthy " + std::to_string(i));
                client.read_frame();
                all_joined.count_down();
                counted_down = true;
                while (!all_joined.try_wait())
                    client.read_frame();
                tallies[i] = tally_frames(client, 8s);
            } catch (const std::exception&) {
                ++failures;
                if (!counted_down)
                    all_joined.count_down();
            }
        });
    }
    all_joined.wait();
    // Stalled: joins, then never reads (a 4 KiB receive buffer fills in a tick or two).
    WsClient stalled(port, WsOptions{"", 4096});
    hello_observer(stalled, "stalled");
    // Slow: takes one message every 50 ms, two thirds of the frame rate, through a small buffer.
    std::uint64_t slow_first = 0, slow_last = 0;
    std::thread slow([&] {
        WsClient client(port, WsOptions{"", 16384});
        hello_observer(client, "slow");
        slow_first = decode(client.read_frame()).tick;
        const auto until = std::chrono::steady_clock::now() + 8s;
        while (std::chrono::steady_clock::now() < until) {
            std::this_thread::sleep_for(50ms);
            if (const auto m = client.read(1s); m && m->binary)
                slow_last = decode(m->data).tick;
        }
    });
    // Flooding: 1,000 pings a second (20 times the allowed rate), reading what comes back in
    // between. (Faster would only measure this machine's two cores, which the flooder shares
    // with the server and the hundred readers.)
    std::optional<int> flood_close;
    double flood_seconds = 0;
    std::thread flood([&] {
        const auto began = std::chrono::steady_clock::now();
        WsClient client(port);
        hello_observer(client, "flooder");
        try {
            for (int i = 0; i < 20000 && client.is_open(); ++i) {
                client.send_text(R"({"type":"ping","t":1})");
                if (i % 20 == 0) {
                    while (client.read(1ms)) {
                    }
                }
                std::this_thread::sleep_for(1ms);
            }
        } catch (const std::exception&) {
            // closed under the flood
        }
        while (client.read(2s)) {
        }
        flood_close = client.close_code();
        flood_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    });
    std::this_thread::sleep_for(2s);  // the offenders have joined and begun
    const auto rss_joined = resident_kib(server.pid());
    for (auto& t : threads)
        t.join();
    slow.join();
    flood.join();

    EXPECT_EQ(failures, 0);
    int full = 0;
    for (int i = 0; i < kHealthy; ++i) {
        EXPECT_TRUE(tallies[i].kept_at_least(99))
            << "healthy client " << i << " got " << tallies[i].received << " of " << tallies[i].span
            << " frames, missing " << testing::PrintToString(tallies[i].missed);
        full += tallies[i].missed.empty();
    }
    const double p99 = p99_bound(ticks_before, tick_histogram(port));
    const auto rss_end = resident_kib(server.pid());
    std::cout << full << " of " << kHealthy
              << " healthy clients got every frame; tick p99 <= " << p99 * 1000 << " ms; RSS "
              << rss_joined / 1024 << " -> " << rss_end / 1024 << " MiB; slow client at tick "
              << slow_last << " (began at " << slow_first << "); the flooder was closed after "
              << flood_seconds << " s; ticks late "
              << metric(port, "swarmpilot_ticks_late_total{mission=\"1\"}") << ", frames dropped "
              << metric(port, "swarmpilot_frames_dropped_total{protocol=\"native\"}") << "\n";
    EXPECT_LE(p99, 0.033) << "the tick p99 is beyond its 33 ms period";
    EXPECT_EQ(
        metric(port, "swarmpilot_connections_closed_total{protocol=\"native\",reason=\"stalled\"}"),
        1);
    EXPECT_EQ(
        metric(port,
               "swarmpilot_connections_closed_total{protocol=\"native\",reason=\"flooding\"}"),
        1);
    EXPECT_TRUE(flood_close == 1008 || flood_close == 1006) << flood_close.value_or(0);
    // The slow client is not dropped: it gets the newest frame whenever it reads.
    EXPECT_GT(slow_last, slow_first + 60);
    EXPECT_LT(metric(port, "swarmpilot_outbound_queued_bytes"), 110 * 9000);
    // Once everyone is in, six more seconds of frames, floods and drops add little.
    EXPECT_LT(rss_end, rss_joined + 32 * 1024);
}
