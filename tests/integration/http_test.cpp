// The server's HTTP side through its real interface: `swarmpilot serve` as a child process on an
// ephemeral loopback port, plain HTTP requests (and a WebSocket where an API result is joined).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "live_server.hpp"
#include "scratch.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using nlohmann::json;
using namespace testing_support;

TEST(HttpApi, MissionsAreCreatedWithTheTokenAndJoinedOverTheSocket) {
    ServerProcess server(server_args());
    const std::string body = R"({"scenario":"open_field","name":"drill","seed":7})";
    auto post = [&](const std::string& auth, const std::string& b) {
        return http_raw(server.port(), "POST /api/missions HTTP/1.1\r\nHost: x\r\n" + auth +
                                           "Content-Length: " + std::to_string(b.size()) +
                                           "\r\nConnection: close\r\n\r\n" + b);
    };
    EXPECT_EQ(post("", body).status, 401);
    EXPECT_EQ(post("Authorization: Bearer wrong-wrong-wrong-wrong\r\n", body).status, 401);
    EXPECT_EQ(metric(server.port(), "swarmpilot_operator_token_refused_total{via=\"api\"}"), 2);
    const std::string auth = "Authorization: Bearer " + kTestToken + "\r\n";
    const auto bad = post(auth, R"({"scenario":"../../etc/passwd"})");
    EXPECT_EQ(bad.status, 400);
    EXPECT_EQ(post(auth, R"({"scenario":{"name":"x","swarm":{"count":"many"}}})").status, 400);
    const auto created = post(auth, body);
    ASSERT_EQ(created.status, 201) << created.body;
    EXPECT_EQ(json::parse(created.body)["id"], 2);
    const json list = json::parse(http_get(server.port(), "/api/missions").body);
    ASSERT_EQ(list.size(), 2u);
    EXPECT_EQ(list[1]["name"], "drill");
    EXPECT_EQ(list[1]["robots"], 30);
    EXPECT_EQ(list[1]["seed"], 7);
    const json detail = json::parse(http_get(server.port(), "/api/missions/2").body);
    EXPECT_TRUE(detail["scenario_json"]["world"].is_object());
    EXPECT_EQ(http_get(server.port(), "/api/missions/9").status, 404);

    WsClient client(server.port());
    client.send_text(R"({"type":"hello","mission":2})");
    const json welcome = client.read_type("welcome");
    EXPECT_EQ(welcome["mission"]["name"], "drill");
    EXPECT_EQ(decode(client.read_frame()).robots.size(), 30u);
    const auto later = decode(client.read_frame());  // a tick of mission 2's own loop
    EXPECT_GE(metric(server.port(), "swarmpilot_ticks_total{mission=\"2\"}"), later.tick);
}

TEST(Http, TraversalAttemptsGet404) {
    const auto web = testing_support::scratch_dir() / "web";
    std::filesystem::remove_all(web);
    std::filesystem::create_directories(web);
    std::ofstream(web / "index.html") << "<title>swarmpilot console</title>";
    std::filesystem::create_symlink("/etc/hostname", web / "outside.txt");
    ServerProcess server(server_args({"--web", web.string()}));
    for (const std::string target :
         {"/../CMakeLists.txt", "/%2e%2e/CMakeLists.txt", "/%2E%2E%2FCMakeLists.txt",
          "/..%2fCMakeLists.txt", "/.%2e/.%2e/etc/passwd", "//etc/passwd", "/outside.txt",
          "/%00index.html", "/index.html%00", "/..\\CMakeLists.txt"}) {
        EXPECT_EQ(http_get(server.port(), target).status, 404) << target;
    }
    EXPECT_EQ(http_get(server.port(), "/index.html").status, 200);
    std::filesystem::remove_all(web);
}

// Keep-alive HTTP connections do not count against --max-clients, so a client can exhaust the
// server's file descriptors. accept() then fails with EMFILE; the server must not stop accepting
// for good, but take connections again once descriptors are free.
TEST(Http, TheServerAcceptsAgainAfterRunningOutOfFileDescriptors) {
    ServerProcess server(server_args());
    ASSERT_EQ(http_get(server.port(), "/healthz").status, 200);
    // Room for a few more descriptors only (prlimit on the running child, as `prlimit(1)` does;
    // the limit caps the descriptor's number, so a hole in the table leaves a little more room).
    const rlim_t room = open_files(server.pid()) + 4;
    const rlimit low{room, room};
    ASSERT_EQ(prlimit(server.pid(), RLIMIT_NOFILE, &low, nullptr), 0);
    std::vector<int> held;
    const std::string keep_alive = "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
    for (int k = 0; k < 40; ++k) {
        held.push_back(connect_loopback(server.port()));  // completes in the kernel's backlog
        ASSERT_GT(send(held.back(), keep_alive.data(), keep_alive.size(), MSG_NOSIGNAL), 0);
    }
    // The server takes what it can and fails the rest of its accepts, retrying every 100 ms.
    std::this_thread::sleep_for(500ms);
    for (const int fd : held)
        close(fd);
    // Descriptors free again: a new client is served (http_raw gives up after 15 s).
    HttpReply reply;
    try {
        reply = http_get(server.port(), "/healthz");
    } catch (const std::exception& e) {
        const int status = server.stop(SIGKILL);
        FAIL() << e.what() << "; server status " << status << ", its output:\n" << server.output();
    }
    EXPECT_EQ(reply.status, 200);
    EXPECT_GE(metric(server.port(), "swarmpilot_accept_errors_total"), 1);
    const int status = server.stop(SIGTERM);  // also reads the rest of its output
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
    EXPECT_NE(server.output().find("accept failed (Too many open files)"), std::string::npos)
        << server.output();
    EXPECT_NE(server.output().find("accepting again after"), std::string::npos);
}

// The console's pages run only their own code, may not be framed by another site, and send no
// Referer that could carry the operator token; every response says what it is.
TEST(Http, ResponsesCarryTheSecurityHeaders) {
    ServerProcess server(server_args());
    const auto page = http_get(server.port(), "/");
    ASSERT_EQ(page.status, 200);
    for (const char* header :
         {"Content-Security-Policy: default-src 'self'; script-src 'self'; style-src 'self';",
          "frame-ancestors 'none'", "X-Frame-Options: DENY", "Referrer-Policy: no-referrer",
          "X-Content-Type-Options: nosniff"}) {
        EXPECT_NE(page.headers.find(header), std::string::npos) << header << "\n" << page.headers;
    }
    for (const char* target : {"/api/missions", "/api/nothing", "/healthz"}) {
        const auto api = http_get(server.port(), target);
        for (const char* header :
             {"Content-Security-Policy: default-src 'self'", "X-Frame-Options: DENY",
              "Referrer-Policy: no-referrer", "X-Content-Type-Options: nosniff"}) {
            EXPECT_NE(api.headers.find(header), std::string::npos) << target << ": " << header;
        }
    }
}

// A console asks every server for the edges it may reconnect through; one outside a cluster
// lists itself, so that the question is never refused.
TEST(Http, AServerOutsideAClusterListsItselfAsItsOnlyEdge) {
    ServerProcess server(server_args());
    const auto reply = http_get(server.port(), "/api/edges");
    ASSERT_EQ(reply.status, 200) << reply.body;
    EXPECT_EQ(json::parse(reply.body),
              json::parse(R"([{"edge": "", "url": "http://127.0.0.1:)" +
                          std::to_string(server.port()) + R"(/", "self": true}])"));
}
