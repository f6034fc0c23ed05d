// The cluster's pieces that need no NATS server: names, subjects, the relayed API's envelope and
// the refusal of credentials in a --nats URL.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "live/cluster_subjects.hpp"
#include "live/nats_link.hpp"
#include "live/relayed_api.hpp"

using namespace server;

TEST(ClusterNames, AreOneSubjectTokenOfSafeCharacters) {
    EXPECT_FALSE(cluster_name_problem("node-1_a"));
    EXPECT_TRUE(cluster_name_problem(""));
    EXPECT_TRUE(cluster_name_problem(std::string(65, 'a')));
    for (const char* bad : {"a.b", "a*", "a>", "a b", "ä"})
        EXPECT_TRUE(cluster_name_problem(bad)) << bad;
}

TEST(ClusterSubjects, AreMadeAndReadInOnePlace) {
    const std::string frame = subjects::mission("node-a", 12, "frame");
    EXPECT_EQ(frame, "swarmpilot.node.node-a.m.12.frame");
    EXPECT_EQ(subjects::token(frame, 2), "node-a");
    EXPECT_EQ(subjects::token(frame, 4), "12");
    EXPECT_EQ(subjects::token(frame, 5), "frame");
    EXPECT_EQ(subjects::token(frame, 6), "");
    EXPECT_EQ(subjects::edge_client("e-1", 7) + ".ctl", "swarmpilot.edge.e-1.7.ctl");
}

TEST(RelayedApi, ARequestAndAReplyCrossUnchanged) {
    ApiRequest request;
    request.method = "GET";
    request.target = "/api/sessions/3/export.csv?every=2";
    const auto back = decode_relayed_request(encode_relayed_request(request));
    ASSERT_TRUE(back);
    EXPECT_EQ(back->method, "GET");
    EXPECT_EQ(back->target, request.target);
    EXPECT_FALSE(decode_relayed_request("{\"method\":1}"));
    EXPECT_FALSE(decode_relayed_request("not json"));

    ApiReply reply;
    reply.status = 404;
    reply.content_type = "text/csv";
    reply.download_name = "a.csv";
    reply.body = std::string("line one\nline two\n\0binary", 26);
    const ApiReply crossed = decode_relayed_reply(encode_relayed_reply(reply));
    EXPECT_EQ(crossed.status, 404);
    EXPECT_EQ(crossed.content_type, "text/csv");
    EXPECT_EQ(crossed.download_name, "a.csv");
    EXPECT_EQ(crossed.body, reply.body);
    EXPECT_EQ(decode_relayed_reply("garbage").status, 502);
    EXPECT_EQ(decode_relayed_reply("{\"status\":\"x\"}\nbody").status, 502);
}

TEST(RelayedApi, AFileIsReadInAndDeletedAndOneTooLargeBecomesA502) {
    const auto dir = std::filesystem::temp_directory_path() / "swarmpilot-relayed-api-test";
    std::filesystem::create_directories(dir);
    ApiReply small;
    small.file = dir / "small.mcap";
    std::ofstream(small.file) << "MCAP bytes";
    EXPECT_EQ(decode_relayed_reply(encode_relayed_reply(small)).body, "MCAP bytes");
    EXPECT_FALSE(std::filesystem::exists(small.file));

    ApiReply large;
    large.file = dir / "large.mcap";
    std::ofstream(large.file) << std::string(kMaxRelayedBody + 1, 'x');
    const ApiReply refused = decode_relayed_reply(encode_relayed_reply(large));
    EXPECT_EQ(refused.status, 502);
    EXPECT_NE(refused.body.find("larger than the cluster carries"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(large.file));
    std::filesystem::remove_all(dir);
}

TEST(NatsLink, RefusesCredentialsInTheUrlAndAMalformedUrl) {
    EXPECT_THROW(NatsLink("nats://user:secret@127.0.0.1:4222", "t", [] {}), std::invalid_argument);
    EXPECT_THROW(NatsLink("nats://127.0.0.1:4222,nats://tok@10.0.0.1:4222", "t", [] {}),
                 std::invalid_argument);
    EXPECT_THROW(NatsLink("127.0.0.1:4222", "t", [] {}), std::invalid_argument);
    EXPECT_NO_THROW(NatsLink("nats://127.0.0.1:1", "t", [] {}));  // not started: no connection
}
