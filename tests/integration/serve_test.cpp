// `swarmpilot serve` through its real interface: a child process on an ephemeral port.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>
#include <filesystem>

#include "scratch.hpp"
#include "server_process.hpp"

using testing_support::http_get;
using testing_support::http_raw;
using testing_support::ServerProcess;

namespace {

std::string temp_db() {
    return (testing_support::scratch_dir() / "serve.db").string();
}

}  // namespace

TEST(Serve, ServesTheConsoleAndHealth) {
    ServerProcess server({"--db", temp_db()});
    EXPECT_NE(server.output().find("console: http://127.0.0.1:"), std::string::npos);

    const auto index = http_get(server.port(), "/");
    EXPECT_EQ(index.status, 200);
    EXPECT_NE(index.headers.find("Content-Type: text/html"), std::string::npos);
    EXPECT_NE(index.body.find("<title>swarmpilot console</title>"), std::string::npos);

    const auto css = http_get(server.port(), "/css/console.css");
    EXPECT_EQ(css.status, 200);
    EXPECT_NE(css.headers.find("Content-Type: text/css"), std::string::npos);

    EXPECT_EQ(http_get(server.port(), "/healthz").status, 200);
}

TEST(Serve, RefusesTraversalAndBadMethods) {
    ServerProcess server({"--db", temp_db()});
    EXPECT_EQ(http_get(server.port(), "/../CMakeLists.txt").status, 404);
    EXPECT_EQ(http_get(server.port(), "/%2e%2e/CMakeLists.txt").status, 404);
    const auto post = http_raw(server.port(),
                               "POST / HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\n"
                               "Connection: close\r\n\r\n");
    EXPECT_EQ(post.status, 405);
    const std::string huge_header(20000, 'a');
    const auto big =
        http_raw(server.port(), "GET / HTTP/1.1\r\nHost: x\r\nX-Big: " + huge_header + "\r\n\r\n");
    EXPECT_EQ(big.status, 431);
}

TEST(Serve, StopsCleanlyOnSigterm) {
    ServerProcess server({"--db", temp_db()});
    const int status = server.stop(SIGTERM);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(Serve, BusyPortIsAClearError) {
    ServerProcess first({"--db", temp_db()});
    const auto result =
        std::system((testing_support::swarmpilot_binary() + " serve --port " +
                     std::to_string(first.port()) + " --db " + temp_db() + " > /dev/null 2>&1")
                        .c_str());
    EXPECT_EQ(WEXITSTATUS(result), 1);
}
