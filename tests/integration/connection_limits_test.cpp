// Descriptor exhaustion from outside: a server limited to 96 descriptors (prlimit on the running
// child, as `prlimit(1)` does) and 200 keep-alive connections. It must keep its WebSocket clients,
// answer the excess at once (503) instead of leaving it in the backlog, and serve again when the
// connections close. And one address cannot take what --max-per-ip leaves to the others.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <thread>
#include <vector>

#include "live_server.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using namespace testing_support;

namespace {

const std::string kKeepAlive = "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";

// A TCP connection to 127.0.0.1:port from the loopback address `source` (127.0.0.0/8 is all
// loopback on Linux, so a test can be several clients).
int connect_from(const char* source, std::uint16_t port) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in from{};
    from.sin_family = AF_INET;
    inet_pton(AF_INET, source, &from.sin_addr);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
    if (bind(fd, reinterpret_cast<sockaddr*>(&from), sizeof from) != 0 ||
        connect(fd, reinterpret_cast<sockaddr*>(&to), sizeof to) != 0) {
        close(fd);
        throw std::runtime_error(std::string("cannot connect from ") + source);
    }
    return fd;
}

// The status of the first reply on `fd` (0: closed without one, -1: nothing within `timeout`).
int reply_status(int fd, std::chrono::milliseconds timeout) {
    std::string got;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    char chunk[1024];
    while (got.find("\r\n") == std::string::npos) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        pollfd p{fd, POLLIN, 0};
        if (left.count() <= 0 || poll(&p, 1, static_cast<int>(left.count())) <= 0)
            return -1;
        const ssize_t n = recv(fd, chunk, sizeof chunk, 0);
        if (n <= 0)
            return 0;
        got.append(chunk, static_cast<std::size_t>(n));
    }
    return std::stoi(got.substr(9, 3));
}

int send_keep_alive(int fd) {
    return static_cast<int>(send(fd, kKeepAlive.data(), kKeepAlive.size(), MSG_NOSIGNAL));
}

}  // namespace

TEST(ConnectionLimits, ADescriptorStarvedServerKeepsItsClientsRefusesTheExcessAndRecovers) {
    ServerProcess server(server_args({"--max-http-connections", "40"}));
    std::vector<std::unique_ptr<WsClient>> watchers;
    for (int k = 0; k < 3; ++k) {
        watchers.push_back(std::make_unique<WsClient>(server.port()));
        hello_observer(*watchers.back());
    }
    const rlimit low{96, 96};
    ASSERT_EQ(prlimit(server.pid(), RLIMIT_NOFILE, &low, nullptr), 0);

    std::vector<int> held;
    for (int k = 0; k < 200; ++k) {
        held.push_back(connect_loopback(server.port()));
        ASSERT_GT(send_keep_alive(held.back()), 0);
    }
    int served = 0, refused = 0, dropped = 0, silent = 0;
    std::vector<int> served_fds;
    const auto asked = std::chrono::steady_clock::now();
    for (const int fd : held) {
        const int status = reply_status(fd, 10s);
        if (status == 200)
            served_fds.push_back(fd);
        served += status == 200;
        refused += status == 503;
        dropped += status == 0;
        silent += status == -1;
    }
    std::printf(
        "200 connections answered in %.0f ms: %d served, %d refused (503), %d closed\n",
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - asked).count(),
        served, refused, dropped);
    // The first 40 are served and stay open; every other one is answered, none left waiting.
    EXPECT_EQ(served, 40);
    EXPECT_EQ(silent, 0) << "connections left in the backlog";
    EXPECT_EQ(refused + dropped, 160);
    EXPECT_GE(refused, 100) << "most of the excess should be told why";
    // One served connection goes, so that /metrics itself gets a place: 39 held and its own.
    ASSERT_FALSE(served_fds.empty());
    shutdown(served_fds.front(), SHUT_RDWR);
    std::this_thread::sleep_for(300ms);
    EXPECT_EQ(metric(server.port(), "swarmpilot_http_connections"), 40);
    EXPECT_GE(metric(server.port(), R"(swarmpilot_connections_refused_total{reason="http_full"})"),
              refused);
    for (auto& watcher : watchers) {
        for (int k = 0; k < 30; ++k)
            watcher->read_frame();  // the existing clients were never cut off
        EXPECT_TRUE(watcher->is_open());
    }

    for (const int fd : held)
        close(fd);
    // Room again: a request is served and a new WebSocket client joins.
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (metric(server.port(), "swarmpilot_http_connections") > 1 &&
           std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(50ms);
    EXPECT_EQ(http_get(server.port(), "/healthz").status, 200);
    WsClient newcomer(server.port());
    hello_observer(newcomer);
    newcomer.read_frame();
}

TEST(ConnectionLimits, OneAddressGetsAtMostMaxPerIpAndTheOthersAreServed) {
    ServerProcess server(server_args({"--max-per-ip", "5"}));
    std::vector<int> mine;
    for (int k = 0; k < 5; ++k) {
        mine.push_back(connect_from("127.0.0.7", server.port()));
        ASSERT_GT(send_keep_alive(mine.back()), 0);
        EXPECT_EQ(reply_status(mine.back(), 5s), 200);
    }
    const int sixth = connect_from("127.0.0.7", server.port());
    ASSERT_GT(send_keep_alive(sixth), 0);
    EXPECT_EQ(reply_status(sixth, 5s), 503);
    close(sixth);
    // Another address is not held up.
    const int other = connect_from("127.0.0.8", server.port());
    ASSERT_GT(send_keep_alive(other), 0);
    EXPECT_EQ(reply_status(other, 5s), 200);
    close(other);
    EXPECT_EQ(metric(server.port(), R"(swarmpilot_connections_refused_total{reason="per_ip"})"), 1);
    // One of the five goes: its address may connect again.
    close(mine.back());
    mine.pop_back();
    std::this_thread::sleep_for(200ms);
    const int again = connect_from("127.0.0.7", server.port());
    ASSERT_GT(send_keep_alive(again), 0);
    EXPECT_EQ(reply_status(again, 5s), 200);
    close(again);
    for (const int fd : mine)
        close(fd);
}
