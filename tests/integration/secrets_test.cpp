// Privilege and secrets: nobody without the token changes a mission over HTTP, and the operator
// token, right or wrong, never reaches the server's output, its database or /metrics. (That no
// observer and no operator other than the pilot can change a mission over the socket is the
// hostile corpus's "observer ..." and "operator ..." cases.)
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "live_server.hpp"
#include "scratch.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using nlohmann::json;
using namespace testing_support;

namespace {

const std::string kWrongToken = "not-the-token-but-looks-like-one-42";

std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

int post_mission(std::uint16_t port, const std::string& token) {
    const std::string body = R"({"scenario":"open_field"})";
    return http_raw(port, "POST /api/missions HTTP/1.1\r\nHost: 127.0.0.1\r\n" +
                              (token.empty() ? "" : "Authorization: Bearer " + token + "\r\n") +
                              "Content-Type: application/json\r\nContent-Length: " +
                              std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body)
        .status;
}

}  // namespace

TEST(Secrets, TheTokenNeverReachesTheOutputTheDatabaseOrMetrics) {
    const auto args = server_args();
    const std::string db = args[1];
    ServerProcess server(args);
    {
        WsClient pilot(server.port());
        become_pilot(pilot, "pilot");
        pilot.send_text(R"({"type":"command","seq":1,"d_angle_deg":5})");
        pilot.read_type("ack");
        WsClient guesser(server.port());
        guesser.send_text(R"({"type":"hello","role":"operator","token":")" + kWrongToken + R"("})");
        EXPECT_EQ(guesser.read_type("error")["code"], "forbidden");
        EXPECT_EQ(post_mission(server.port(), ""), 401);
        EXPECT_EQ(post_mission(server.port(), kWrongToken), 401);
        EXPECT_EQ(json::parse(http_get(server.port(), "/api/missions").body).size(), 1u)
            << "a mission was created without the token";
        EXPECT_EQ(post_mission(server.port(), kTestToken), 201);
        pilot.send_text(R"({"type":"mission","action":"reset"})");  // ends a session, begins one
        pilot.read_type("event");
    }
    const std::string metrics = http_get(server.port(), "/metrics").body;
    const std::string api = http_get(server.port(), "/api/sessions").body +
                            http_get(server.port(), "/api/sessions/1").body +
                            http_get(server.port(), "/api/missions/1").body;
    ASSERT_EQ(WEXITSTATUS(server.stop(SIGTERM)), 0);
    const std::string stored = file_bytes(db) + file_bytes(db + "-wal") + file_bytes(db + "-shm");
    ASSERT_GT(stored.size(), 4096u);
    for (const std::string& secret : {kTestToken, kWrongToken}) {
        EXPECT_EQ(server.output().find(secret), std::string::npos) << "in the output:\n"
                                                                   << server.output();
        EXPECT_EQ(metrics.find(secret), std::string::npos) << "in /metrics";
        EXPECT_EQ(api.find(secret), std::string::npos) << "in the API";
        EXPECT_EQ(stored.find(secret), std::string::npos) << "in the database";
    }
}

TEST(Secrets, AGeneratedTokenIsPrintedOnceForTheOperatorAndWorks) {
    const auto db = testing_support::scratch_dir() / "secret.db";
    ServerProcess server({"--db", db.string()});
    const std::string output = server.output();
    const auto at = output.find("?token=");
    ASSERT_NE(at, std::string::npos) << output;
    const std::string token = output.substr(at + 7, 32);
    ASSERT_EQ(token.find_first_not_of("0123456789abcdef"), std::string::npos) << output;
    EXPECT_EQ(output.substr(at + 7 + 32, 2), "  ") << output;
    WsClient op(server.port());
    op.send_text(R"({"type":"hello","role":"operator","token":")" + token + R"("})");
    EXPECT_EQ(op.read_type("welcome")["role"], "operator");
    server.stop(SIGTERM);
    const std::string all = server.output();
    EXPECT_EQ(all.find(token), all.rfind(token)) << "printed more than once:\n" << all;
    std::filesystem::remove(db);
}
