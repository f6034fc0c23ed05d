// Churn: 10,000 WebSocket connect/disconnect cycles (joins, hand-overs, abrupt closes) leave the
// server with no more open files and no more memory than after a warm-up.
#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "live_server.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using namespace testing_support;

namespace {

// One cycle of four kinds in turn: join and close cleanly; join as the pilot and drop the TCP
// connection; connect and close before hello; a TCP connection that never upgrades.
void cycle(std::uint16_t port, int k) {
    switch (k % 4) {
        case 0: {
            WsClient c(port);
            hello_observer(c, "churn");
            c.close();
            break;
        }
        case 1: {
            WsClient c(port);
            become_pilot(c, "churn pilot");
            break;  // the destructor drops the connection without a close handshake
        }
        case 2: {
            WsClient c(port);
            c.close();
            break;
        }
        default:
            close(connect_loopback(port));
    }
}

// Open files settle once the server has seen every close; wait for that (at most 5 s).
std::size_t settled_files(pid_t pid, std::size_t at_most) {
    std::size_t n = open_files(pid);
    for (int i = 0; i < 50 && n > at_most; ++i) {
        std::this_thread::sleep_for(100ms);
        n = open_files(pid);
    }
    return n;
}

}  // namespace

TEST(Churn, TenThousandConnectionsLeaveNoGrowthInMemoryOrOpenFiles) {
    setenv("ASAN_OPTIONS", "quarantine_size_mb=8", 1);  // see offenders_test.cpp
    ServerProcess server(server_args());
    unsetenv("ASAN_OPTIONS");
    const auto port = server.port();
    for (int k = 0; k < 1000; ++k)
        cycle(port, k);
    const std::size_t files_warm = settled_files(server.pid(), 0);
    const auto rss_warm = resident_kib(server.pid());
    const auto began = std::chrono::steady_clock::now();
    for (int k = 0; k < 10000; ++k)
        cycle(port, k);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    const std::size_t files_end = settled_files(server.pid(), files_warm);
    const auto rss_end = resident_kib(server.pid());
    std::cout << "10000 cycles in " << seconds << " s; open files " << files_warm << " -> "
              << files_end << "; RSS " << rss_warm << " -> " << rss_end << " KiB\n";
    EXPECT_LE(files_end, files_warm);
    EXPECT_LT(rss_end, rss_warm + 16 * 1024);
    EXPECT_EQ(metric(port, "swarmpilot_clients{protocol=\"native\",role=\"observer\"}"), 0);
    EXPECT_EQ(metric(port, "swarmpilot_clients{protocol=\"native\",role=\"operator\"}"), 0);
    // Still serving.
    WsClient last(port);
    hello_observer(last, "after the churn");
    decode(last.read_frame());
}
