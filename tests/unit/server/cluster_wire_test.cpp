// The cluster's pieces that need no NATS server: names, subjects, the relayed API's envelope and
// the refusal of credentials in a --nats URL.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "live/cluster/cluster_subjects.hpp"
#include "live/cluster/nats_link.hpp"
#include "live/cluster/relayed_api.hpp"
#include "live/cluster/relayed_foxglove.hpp"
#include "server_process.hpp"

using namespace server;
using testing_support::read_file;

TEST(ClusterNames, AreOneSubjectTokenOfSafeCharacters) {
    EXPECT_FALSE(cluster_name_problem("node-1_a"));
    EXPECT_TRUE(cluster_name_problem(""));
    EXPECT_TRUE(cluster_name_problem(std::string(65, 'a')));
    for (const char* bad : {"a.b", "a*", "a>", "a b", "ä"})
        EXPECT_TRUE(cluster_name_problem(bad)) << bad;
}

TEST(AdvertisedUrls, AreHttpUrlsWithAHostAndNothingAfterThePath) {
    EXPECT_FALSE(advertised_url_problem("http://127.0.0.1:8081/"));
    EXPECT_FALSE(advertised_url_problem("https://edge-1.example.org/swarm/"));
    EXPECT_EQ(advertised_url_problem("ftp://x/"), "must start with http:// or https://");
    EXPECT_EQ(advertised_url_problem("http:///"), "has no host");
    EXPECT_EQ(advertised_url_problem("http://x"), "must end in /");
    for (const char* bad : {"http://u:p@x/", "http://x/?a=1/", "http://x/#f/", "http://x y/"})
        EXPECT_TRUE(advertised_url_problem(bad)) << bad;
    EXPECT_TRUE(advertised_url_problem("http://" + std::string(250, 'a') + "/"));
}

TEST(ClusterSubjects, WhatTheBuildersMakeTheReadersReadBack) {
    // The readers' views point into the subject they read: each subject is kept while read.
    const std::string frame_subject = subjects::mission("node-a", 12, "frame");
    const auto frame = subjects::mission_subject(frame_subject);
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->node, "node-a");
    EXPECT_EQ(frame->mission, 12);
    EXPECT_EQ(frame->what, "frame");
    const std::string to_client = subjects::to_edge_client("e-1", 7, "ctl");
    EXPECT_EQ(to_client, "swarmpilot.edge.e-1.7.ctl");
    const auto client = subjects::edge_client_subject(to_client);
    ASSERT_TRUE(client);
    EXPECT_EQ(client->edge, "e-1");
    EXPECT_EQ(client->client, 7);
    EXPECT_EQ(client->what, "ctl");
    const std::string from_subject = subjects::from_edge("node-a", "e-1", "leave");
    const auto from = subjects::from_edge_subject(from_subject);
    ASSERT_TRUE(from);
    EXPECT_EQ(from->node, "node-a");
    EXPECT_EQ(from->edge, "e-1");
    EXPECT_EQ(from->verb, "leave");
    const std::string announce = subjects::announce("node-a"), bye = subjects::bye("node-a"),
                      alive = subjects::alive("e-1");
    EXPECT_EQ(subjects::node_saying(announce, "announce"), "node-a");
    EXPECT_EQ(subjects::node_saying(bye, "bye"), "node-a");
    EXPECT_EQ(subjects::alive_edge(alive), "e-1");
    EXPECT_EQ(subjects::api("node-a"), "swarmpilot.node.node-a.api");
    EXPECT_EQ(subjects::foxglove_admission("node-a"), "swarmpilot.node.node-a.foxglove");
    EXPECT_EQ(subjects::for_edge("e-1"), "swarmpilot.edge.e-1.>");
    EXPECT_EQ(subjects::from_edges("node-a"), "swarmpilot.node.node-a.edge.>");
}

// Every reader checks the whole shape: the prefix, the fixed words, the count, the ids.
TEST(ClusterSubjects, ReadersRefuseSubjectsOfAnotherShape) {
    for (const char* bad : {"swarmpilot.node.a.m.12", "swarmpilot.node.a.m.12.frame.x",
                            "swarmpilot.node.a.x.12.frame", "swarmpilot.node.a.m.twelve.frame",
                            "swarmpilot.node.a.m.0.frame", "swarmpilot.node.a.m.-3.frame",
                            "swarmpilot.edge.a.m.12.frame", "other.node.a.m.12.frame",
                            "swarmpilot.node..m.12.frame", "swarmpilot.node.a.m.12."})
        EXPECT_FALSE(subjects::mission_subject(bad)) << bad;
    for (const char* bad : {"swarmpilot.edge.e.alive", "swarmpilot.edge.e.x.ctl",
                            "swarmpilot.node.e.7.ctl", "swarmpilot.edge.e.7"})
        EXPECT_FALSE(subjects::edge_client_subject(bad)) << bad;
    for (const char* bad : {"swarmpilot.node.a.edge.e", "swarmpilot.node.a.edges.e.in",
                            "swarmpilot.edge.a.edge.e.in", "swarmpilot.node.a.edge..in"})
        EXPECT_FALSE(subjects::from_edge_subject(bad)) << bad;
    EXPECT_FALSE(subjects::node_saying("swarmpilot.node.a.bye", "announce"));
    EXPECT_FALSE(subjects::node_saying("swarmpilot.node.a.announce.x", "announce"));
    EXPECT_FALSE(subjects::alive_edge("swarmpilot.node.e.alive"));
    EXPECT_FALSE(subjects::alive_edge("swarmpilot.edge.e.7.alive"));
}

namespace {

// The messages send_relayed_reply makes of `reply`.
std::vector<std::string> messages_of(ApiReply reply) {
    std::vector<std::string> messages;
    send_relayed_reply(std::move(reply), [&](std::string_view m) {
        messages.emplace_back(m);
        return true;
    });
    return messages;
}

// The reply a reader puts together from `messages`, its file (if any) read in and deleted.
ApiReply crossed(const std::vector<std::string>& messages, const std::filesystem::path& spool) {
    RelayedReplyReader reader(spool);
    for (const auto& m : messages) {
        if (!reader.add(m))
            break;
    }
    ApiReply reply = reader.finish();
    if (!reply.file.empty()) {
        reply.body = read_file(reply.file);
        std::filesystem::remove(reply.file);
    }
    return reply;
}

std::filesystem::path scratch(const std::string& tag) {
    const auto dir = std::filesystem::temp_directory_path() / ("swarmpilot-relayed-api-" + tag);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace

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

    const auto spool = scratch("small");
    ApiReply reply;
    reply.status = 404;
    reply.content_type = "text/csv";
    reply.download_name = "a.csv";
    reply.body = std::string("line one\nline two\n\0binary", 26);
    const auto messages = messages_of(reply);
    ASSERT_EQ(messages.size(), 1u);
    const ApiReply back_reply = crossed(messages, spool);
    EXPECT_EQ(back_reply.status, 404);
    EXPECT_EQ(back_reply.content_type, "text/csv");
    EXPECT_EQ(back_reply.download_name, "a.csv");
    EXPECT_EQ(back_reply.body, reply.body);
    EXPECT_TRUE(back_reply.file.empty()) << "one part stays in memory";
    EXPECT_EQ(crossed({"garbage"}, spool).status, 502);
    EXPECT_EQ(crossed({"{\"status\":\"x\"}\nbody"}, spool).status, 502);
    EXPECT_EQ(crossed({}, spool).status, 502);
    EXPECT_TRUE(std::filesystem::is_empty(spool));
    std::filesystem::remove_all(spool);
}

TEST(RelayedApi, ALargeFileCrossesInPartsToAFileAndAShortAnswerIsA502) {
    const auto dir = scratch("large");
    const auto spool = scratch("large-spool");
    std::string body;
    for (std::size_t i = 0; body.size() < 2 * kRelayedPartBytes + 12345; ++i)
        body += std::to_string(i * 7919) + (i % 3 ? "," : "\n");
    ApiReply large;
    large.file = dir / "large.csv";
    large.content_type = "text/csv";
    large.download_name = "session-1.csv";
    std::ofstream(large.file, std::ios::binary) << body;
    const auto messages = messages_of(large);
    EXPECT_FALSE(std::filesystem::exists(large.file)) << "the node's file is deleted once sent";
    ASSERT_EQ(messages.size(), 3u);
    for (const auto& m : messages)
        EXPECT_LE(m.size(), kRelayedPartBytes + 200);
    {
        RelayedReplyReader reader(spool);
        EXPECT_TRUE(reader.add(messages[0]));
        EXPECT_TRUE(reader.add(messages[1]));
        EXPECT_FALSE(reader.add(messages[2]));
        ApiReply whole = reader.finish();
        ASSERT_FALSE(whole.file.empty());
        EXPECT_EQ(whole.download_name, "session-1.csv");
        EXPECT_EQ(read_file(whole.file), body);
        std::filesystem::remove(whole.file);
    }
    // Two of three parts: a 502 that says so, and no file left behind.
    const ApiReply shortened = crossed({messages[0], messages[1]}, spool);
    EXPECT_EQ(shortened.status, 502);
    EXPECT_NE(shortened.body.find("stopped after 2 of 3 parts"), std::string::npos)
        << shortened.body;
    EXPECT_TRUE(std::filesystem::is_empty(spool));
    // A file that is not there any more is answered, not sent half.
    ApiReply gone;
    gone.file = dir / "gone.csv";
    EXPECT_EQ(crossed(messages_of(gone), spool).status, 502);
    std::filesystem::remove_all(dir);
    std::filesystem::remove_all(spool);
}

TEST(NatsLink, RefusesCredentialsInTheUrlAndAMalformedUrl) {
    EXPECT_THROW(NatsLink("nats://user:secret@127.0.0.1:4222", "t", [] {}), std::invalid_argument);
    EXPECT_THROW(NatsLink("nats://127.0.0.1:4222,nats://tok@10.0.0.1:4222", "t", [] {}),
                 std::invalid_argument);
    EXPECT_THROW(NatsLink("127.0.0.1:4222", "t", [] {}), std::invalid_argument);
    EXPECT_NO_THROW(NatsLink("nats://127.0.0.1:1", "t", [] {}));  // not started: no connection
}

TEST(RelayedFoxglove, ATicksFiguresAndPointsCrossUnchanged) {
    FoxgloveTick tick;
    tick.points = std::string("\x01\x00\xff binary points\n\0end", 23);
    auto& s = tick.sample;
    s = {.tick = 77,
         .time_ns = 2'566'666'667,
         .mean_mu = 0.1 + 0.2,
         .min_mu = 1e-300,
         .polarization = 0.987654321,
         .largest_group_fraction = 0.7,
         .largest_group_tick = 70,
         .robot_contacts = 3,
         .wall_contacts = 4,
         .pilot = 12,
         .paused = true};
    const auto back = decode_foxglove_tick(encode_foxglove_tick(tick));
    ASSERT_TRUE(back);
    EXPECT_EQ(back->points, tick.points);
    EXPECT_EQ(back->sample.tick, 77u);
    EXPECT_EQ(back->sample.time_ns, 2'566'666'667u);
    EXPECT_EQ(back->sample.mean_mu, 0.1 + 0.2) << "doubles cross exactly";
    EXPECT_EQ(back->sample.min_mu, 1e-300);
    EXPECT_EQ(back->sample.polarization, 0.987654321);
    EXPECT_EQ(back->sample.largest_group_tick, 70u);
    EXPECT_EQ(back->sample.robot_contacts, 3u);
    EXPECT_EQ(back->sample.wall_contacts, 4u);
    EXPECT_EQ(back->sample.pilot, 12);
    EXPECT_TRUE(back->sample.paused);
    // The same figures make the same /swarm/metrics and /swarm/robots messages.
    EXPECT_EQ(proto::foxglove::metrics_message(back->sample),
              proto::foxglove::metrics_message(tick.sample));
    tick.sample.pilot.reset();
    EXPECT_FALSE(decode_foxglove_tick(encode_foxglove_tick(tick))->sample.pilot);
    EXPECT_FALSE(decode_foxglove_tick("no newline"));
    EXPECT_FALSE(decode_foxglove_tick("{\"tick\":1}\npoints"));
}

TEST(RelayedFoxglove, AJoinAndARefusalCrossAndGarbageIsA502) {
    const auto join = decode_foxglove_join(encode_foxglove_join({3, "tok"}));
    ASSERT_TRUE(join);
    EXPECT_EQ(join->mission, 3);
    EXPECT_EQ(join->token, "tok");
    const auto observer = decode_foxglove_join(encode_foxglove_join({std::nullopt, std::nullopt}));
    ASSERT_TRUE(observer);
    EXPECT_FALSE(observer->mission);
    EXPECT_FALSE(observer->token);
    EXPECT_FALSE(decode_foxglove_join("{\"mission\":\"3\"}"));
    EXPECT_FALSE(decode_foxglove_join("[]"));

    FoxgloveAdmission refused;
    refused.status = 403;
    refused.error = "token: not the operator token";
    const auto back = decode_foxglove_admission(encode_foxglove_admission(refused));
    EXPECT_EQ(back.status, 403);
    EXPECT_EQ(back.error, "token: not the operator token");
    EXPECT_EQ(decode_foxglove_admission("garbage").status, 502);
    EXPECT_EQ(decode_foxglove_admission("{\"status\":200}").status, 502);
}
