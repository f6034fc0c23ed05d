// Hostile HTTP against a real server: traversal, over-long headers and targets, bodies beyond
// the limit, bad upgrades, garbage, and slow clients that send their headers a byte a second.
// Each is refused, and none holds a connection (a file descriptor of the server) past the
// request timeout.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <thread>

#include "live_server.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using namespace testing_support;

namespace {

constexpr int kRequestTimeoutS = 3;

std::string upgrade(const std::string& path, const std::string& origin, const std::string& key,
                    const std::string& version = "13") {
    return "GET " + path +
           " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
           "Sec-WebSocket-Key: " +
           key + "\r\nSec-WebSocket-Version: " + version + "\r\n" +
           (origin.empty() ? "" : "Origin: " + origin + "\r\n") + "\r\n";
}

// Sends `request` one byte a second until the server closes; returns the seconds that took,
// and whether any answer came.
std::pair<double, bool> trickle(std::uint16_t port, const std::string& request) {
    const int fd = connect_loopback(port);
    const auto began = std::chrono::steady_clock::now();
    bool answered = false;
    for (char c : request) {
        if (send(fd, &c, 1, MSG_NOSIGNAL) != 1)
            break;
        pollfd p{fd, POLLIN, 0};
        if (poll(&p, 1, 1000) > 0) {
            char buffer[256];
            const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
            answered = n > 0;
            break;  // closed (0 or an error) or answered
        }
    }
    close(fd);
    return {std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count(),
            answered};
}

}  // namespace

TEST(HostileHttp, EachIsRefusedAndNoneHoldsAConnectionPastTheTimeout) {
    ServerProcess server(server_args({"--request-timeout", std::to_string(kRequestTimeoutS)}));
    const auto port = server.port();
    http_get(port, "/healthz");
    const std::size_t files_before = open_files(server.pid());

    // Traversal in the forms a server might decode differently.
    for (const std::string target :
         {"/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/%252e%252e/etc/passwd",
          "/js/../../CMakeLists.txt", "/..%5c..%5cetc%5cpasswd", "/%c0%ae%c0%ae/etc/passwd",
          "/./../etc/passwd", "/css/%2e%2e/%2e%2e/CMakeLists.txt"}) {
        EXPECT_EQ(http_get(port, target).status, 404) << target;
    }
    const auto no_slash = http_raw(port, "GET ../etc/passwd HTTP/1.1\r\nHost: x\r\n\r\n");
    EXPECT_TRUE(no_slash.status == 400 || no_slash.status == 404 || no_slash.status == 0)
        << no_slash.status;

    // Over-long headers and targets (8 KiB of headers in all).
    EXPECT_EQ(
        http_raw(port, "GET / HTTP/1.1\r\nHost: x\r\nX-Pad: " + std::string(9000, 'p') + "\r\n\r\n")
            .status,
        431);
    std::string many_headers = "GET / HTTP/1.1\r\nHost: x\r\n";
    for (int i = 0; i < 1000; ++i)
        many_headers += "X-H" + std::to_string(i) + ": v\r\n";
    EXPECT_EQ(http_raw(port, many_headers + "\r\n").status, 431);
    EXPECT_EQ(
        http_raw(port, "GET /" + std::string(10000, 'a') + " HTTP/1.1\r\nHost: x\r\n\r\n").status,
        431);

    // Bodies beyond the 64 KiB limit, announced or chunked.
    const std::string auth = "Authorization: Bearer " + kTestToken + "\r\n";
    EXPECT_EQ(http_raw(port, "POST /api/missions HTTP/1.1\r\nHost: x\r\n" + auth +
                                 "Content-Length: 10000000\r\n\r\n{")
                  .status,
              413);
    std::string chunked =
        "POST /api/missions HTTP/1.1\r\nHost: x\r\n" + auth + "Transfer-Encoding: chunked\r\n\r\n";
    for (int i = 0; i < 80; ++i)
        chunked += "400\r\n" + std::string(1024, ' ') + "\r\n";
    EXPECT_EQ(http_raw(port, chunked + "0\r\n\r\n").status, 413);

    // Bad upgrades: a foreign Origin, a key that is not 16 bytes of base64, a wrong version,
    // another path.
    EXPECT_EQ(
        http_raw(port, upgrade("/ws", "http://evil.example", "dGhlIHNhbXBsZSBub25jZQ==")).status,
        403);
    EXPECT_EQ(websocket_upgrade_status(port, "", "short"), 400);
    EXPECT_EQ(websocket_upgrade_status(port, "", "dGhlIHNhbXBsZSBub25jZQ=!"), 400);
    EXPECT_EQ(websocket_upgrade_status(port, "", "dGhlIHNhbXBsZSBub25jZQ=="), 101);
    EXPECT_EQ(http_raw(port, upgrade("/ws", "", "dGhlIHNhbXBsZSBub25jZQ==", "8")).status, 426);
    EXPECT_EQ(http_raw(port, upgrade("/other", "", "dGhlIHNhbXBsZSBub25jZQ==")).status, 404);

    // Garbage and methods that do not apply.
    EXPECT_EQ(http_raw(port, "HELLO THERE\r\n\r\n").status, 0);  // closed without an answer
    EXPECT_EQ(http_raw(port, std::string("\x16\x03\x01\x02\x00\x01\x00", 7)).status, 0);  // TLS
    EXPECT_EQ(
        http_raw(port, "DELETE /api/missions/1 HTTP/1.1\r\nHost: x\r\n" + auth + "\r\n").status,
        405);

    // Slow clients: headers a byte a second are cut off at the request timeout.
    const auto [seconds, answered] =
        trickle(port, "GET /index.html HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: yes\r\n\r\n");
    std::cout << "a client sending a byte a second was closed after " << seconds << " s\n";
    EXPECT_FALSE(answered);
    EXPECT_LT(seconds, kRequestTimeoutS + 2.0);
    // Fifty that send half a request and wait: all gone after the timeout.
    std::vector<int> stalled;
    for (int i = 0; i < 50; ++i) {
        stalled.push_back(connect_loopback(port));
        send(stalled.back(), "GET / HTTP/1.1\r\nHo", 18, MSG_NOSIGNAL);
    }
    std::size_t peak = 0;
    for (int i = 0; i < 20 && peak < files_before + 50; ++i) {
        std::this_thread::sleep_for(100ms);
        peak = std::max(peak, open_files(server.pid()));
    }
    EXPECT_GE(peak, files_before + 40) << "the server did not take the slow connections";
    // Gone at the timeout; allow a busy machine a few seconds to get round to closing them.
    std::size_t left = peak;
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::seconds(kRequestTimeoutS + 5);
    while (left > files_before + 2 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(100ms);
        left = open_files(server.pid());
    }
    EXPECT_LE(left, files_before + 2);
    for (const int fd : stalled)
        close(fd);

    // And the server still answers everyone else.
    EXPECT_EQ(http_get(port, "/healthz").status, 200);
}

// A client that upgrades and then sends nothing, not even a pong to the server's pings, is closed
// at --idle-timeout; an observer that only reads stays, because its pongs count as data.
TEST(HostileHttp, AWebSocketThatNeverAnswersIsClosedAtTheIdleTimeoutAndAQuietReaderIsNot) {
    constexpr int kIdleS = 2;
    ServerProcess server(server_args({"--idle-timeout", std::to_string(kIdleS)}));
    const auto port = server.port();
    WsClient quiet(port);
    hello_observer(quiet, "quiet");
    // Counted once the server has settled (its recorder opens the database on a thread of its
    // own), with the quiet observer's socket in.
    for (const auto until = std::chrono::steady_clock::now() + 500ms;
         std::chrono::steady_clock::now() < until;)
        quiet.read_frame();
    const std::size_t files_before = open_files(server.pid());

    const int silent = connect_loopback(port);
    const std::string request = upgrade("/ws", "", "dGhlIHNhbXBsZSBub25jZQ==");
    ASSERT_EQ(send(silent, request.data(), request.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(request.size()));
    const auto began = std::chrono::steady_clock::now();  // the idle clock starts after this

    std::string received;
    for (;;) {
        // The quiet observer reads all the while, and so answers its own pings.
        while (quiet.read(1ms)) {
        }
        ASSERT_LT(std::chrono::steady_clock::now() - began, std::chrono::seconds(kIdleS + 5))
            << "the silent client is still open";
        pollfd p{silent, POLLIN, 0};
        if (poll(&p, 1, 50) <= 0)
            continue;
        char buffer[4096];
        const ssize_t n = recv(silent, buffer, sizeof buffer, 0);
        if (n <= 0)
            break;
        received.append(buffer, static_cast<std::size_t>(n));
    }
    const double open_for =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    close(silent);
    std::cout << "the silent client was closed after " << open_for << " s\n";
    const auto head_end = received.find("\r\n\r\n");
    ASSERT_NE(head_end, std::string::npos);
    EXPECT_EQ(received.rfind("HTTP/1.1 101", 0), 0u) << received.substr(0, head_end);
    // The server pinged before it gave up (an unmasked ping frame starts with 0x89).
    ASSERT_GT(received.size(), head_end + 4);
    EXPECT_EQ(static_cast<unsigned char>(received[head_end + 4]), 0x89);
    EXPECT_GE(open_for, kIdleS - 0.2);
    EXPECT_LE(open_for, kIdleS + 4.0);  // a busy machine may be slow to get round to it
    // Counted when the server's read ends, which may come just after the socket closed.
    const std::string idle_closes =
        "swarmpilot_connections_closed_total{protocol=\"native\",reason=\"idle\"}";
    for (int i = 0; i < 50 && metric(port, idle_closes) != 1; ++i)
        std::this_thread::sleep_for(20ms);
    EXPECT_EQ(metric(port, idle_closes), 1);

    // The quiet observer, twice the timeout later, still gets frames and answers a ping.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(kIdleS);
    while (std::chrono::steady_clock::now() < until)
        quiet.read_frame();
    EXPECT_TRUE(quiet.is_open());
    quiet.send_text(R"({"type":"ping","t":7})");
    EXPECT_TRUE(quiet.read_until(
        [](const WsMessage& m) {
            return !m.binary && m.data.find("\"pong\"") != std::string::npos;
        },
        5s));
    EXPECT_LE(open_files(server.pid()), files_before);  // the silent client's socket is gone
}
