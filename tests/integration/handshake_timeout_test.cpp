// Clients that open a connection and never finish saying who they are: an upgrade request sent
// half-way, and an upgraded WebSocket that never sends its hello. Each would otherwise hold a
// descriptor (and, for the second, a --max-clients seat) for as long as it liked.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>

#include "live_server.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using namespace testing_support;

namespace {

// Seconds until the server closes `fd` (recv returns 0 or an error), or -1 after `limit`.
double seconds_until_closed(int fd, std::chrono::seconds limit) {
    const auto start = std::chrono::steady_clock::now();
    char sink[4096];
    while (std::chrono::steady_clock::now() - start < limit) {
        pollfd p{fd, POLLIN, 0};
        if (poll(&p, 1, 100) > 0 && recv(fd, sink, sizeof sink, 0) <= 0)
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    return -1;
}

}  // namespace

TEST(HandshakeTimeout, AClientThatNeverSaysHelloIsClosedAndOneThatDoesStays) {
    ServerProcess server(server_args({"--handshake-timeout", "2", "--request-timeout", "2"}));
    WsClient silent(server.port()), polite(server.port());
    std::this_thread::sleep_for(1s);
    hello_observer(polite);
    // The silent one gets 1008 once its two seconds are up; the polite one keeps its frames.
    const auto deadline = std::chrono::steady_clock::now() + 6s;
    while (silent.is_open() && std::chrono::steady_clock::now() < deadline)
        silent.read(200ms);
    EXPECT_EQ(silent.close_code(), 1008);
    for (int k = 0; k < 60; ++k)
        polite.read_frame();
    EXPECT_TRUE(polite.is_open());
    EXPECT_EQ(
        metric(server.port(),
               R"(swarmpilot_connections_closed_total{protocol="native",reason="handshake"})"),
        1);
}

TEST(HandshakeTimeout, AnUpgradeRequestSentHalfWayIsDroppedWithinTheRequestTimeout) {
    ServerProcess server(server_args({"--handshake-timeout", "2", "--request-timeout", "2"}));
    const int fd = connect_loopback(server.port());
    const std::string half =
        "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n";
    ASSERT_EQ(send(fd, half.data(), half.size(), MSG_NOSIGNAL), static_cast<ssize_t>(half.size()));
    const double closed_after = seconds_until_closed(fd, 10s);
    close(fd);
    EXPECT_GE(closed_after, 1.5);
    EXPECT_GT(closed_after, 0) << "the half-way upgrade was never dropped";
    EXPECT_LT(closed_after, 6);
    // Nothing else was held up meanwhile.
    EXPECT_EQ(http_get(server.port(), "/healthz").status, 200);
    WsClient later(server.port());
    hello_observer(later);
    later.read_frame();
}
