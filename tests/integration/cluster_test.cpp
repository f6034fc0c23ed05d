// The cluster through its real interfaces: Debian's nats-server on a free loopback port, a node
// (`serve --nats`) and edges (`swarmpilot edge`), clients on the edges' sockets and HTTP API.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <functional>
#include <thread>

#include "cluster_harness.hpp"
#include "frame_tally.hpp"
#include "live_server.hpp"

using namespace std::chrono_literals;
using namespace testing_support;
using nlohmann::json;

namespace {

// A frame with its sent_at (header offset 80, the sender's clock) zeroed: two replays made at
// different moments differ there and nowhere else.
std::string without_sent_at(std::string frame) {
    if (frame.size() >= 88)
        std::fill_n(frame.begin() + 80, 8, '\0');
    return frame;
}

std::string error_message(WsClient& client) {
    return client.read_type("error")["message"].get<std::string>();
}

}  // namespace

TEST(Cluster, EdgesListTheNodesMissionsAndRefuseToCreateOne) {
    Cluster c;
    const json missions = missions_of(c.edge1->port());
    ASSERT_EQ(missions.size(), 1u);
    EXPECT_EQ(missions[0]["node"], "node-a");
    EXPECT_EQ(missions[0]["scenario"], missions_of(c.node->port())[0]["scenario"]);
    // A mission's scenario document comes from its node.
    const json detail = json::parse(http_get(c.edge1->port(), "/api/missions/1").body);
    EXPECT_EQ(detail["scenario_json"],
              json::parse(http_get(c.node->port(), "/api/missions/1").body)["scenario_json"]);
    EXPECT_EQ(http_get(c.edge1->port(), "/api/missions/7").status, 404);
    const auto post = http_raw(c.edge1->port(),
                               "POST /api/missions HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\n"
                               "Connection: close\r\n\r\n{}");
    EXPECT_EQ(post.status, 405);
    EXPECT_EQ(http_get(c.edge1->port(), "/healthz").body, "ok\n");
    EXPECT_EQ(metric(c.edge1->port(), "swarmpilot_nats_connected{role=\"edge\"}"), 1);
    EXPECT_EQ(metric(c.node->port(), "swarmpilot_nats_connected{role=\"node\"}"), 1);
    EXPECT_EQ(metric(c.edge1->port(), "swarmpilot_edge_nodes"), 1);
}

TEST(Cluster, APilotOnAnEdgeSteersAnObserverCannotAndAWrongTokenIsRefusedByTheNode) {
    Cluster c;
    WsClient watcher(c.edge1->port());
    const json welcome = hello_observer(watcher, "watcher on edge one");
    EXPECT_EQ(welcome["role"], "observer");
    EXPECT_EQ(welcome["mission"]["id"], 1);
    const auto first = tick_of(watcher.read_frame());
    EXPECT_GT(tick_of(watcher.read_frame()), first);

    // The edge holds no token: the node refuses a wrong one, with the node's own words.
    WsClient impostor(c.edge1->port());
    impostor.send_text(R"({"type":"hello","role":"operator","token":"wrong-token-0123456789"})");
    EXPECT_EQ(error_message(impostor), "hello.token: not the operator token");
    impostor.send_text(R"({"type":"take_control"})");
    EXPECT_EQ(error_message(impostor), "send hello first");
    EXPECT_FALSE(impostor.read_until([](const WsMessage& m) { return m.binary; }, 500ms))
        << "a refused client got frames";

    // An observer may not steer.
    watcher.send_text(R"({"type":"take_control"})");
    EXPECT_NE(error_message(watcher).find("needs the operator role"), std::string::npos);
    watcher.send_text(R"({"type":"command","seq":1,"d_angle_deg":10})");
    EXPECT_NE(error_message(watcher).find("only the pilot"), std::string::npos);

    // The operator on edge two takes the seat, and the whole cluster sees it.
    WsClient pilot(c.edge2->port());
    const auto pilot_id = become_pilot(pilot, "pilot on edge two");
    await_presence(watcher, pilot_id);
    pilot.send_text(R"({"type":"command","seq":7,"d_speed":0.5,"d_angle_deg":15})");
    const json ack = pilot.read_type("ack");
    EXPECT_EQ(ack["seq"], 7);
    // Paused, the frames stop for everyone (after the one that shows the pause); resumed, they
    // go on from there.
    pilot.send_text(R"({"type":"mission","action":"pause"})");
    std::uint64_t paused_at = 0;
    while (const auto m = watcher.read(500ms)) {
        if (m->binary)
            paused_at = tick_of(m->data);
    }
    ASSERT_GT(paused_at, 0u);
    EXPECT_FALSE(watcher.read_until([](const WsMessage& m) { return m.binary; }, 700ms))
        << "frames while paused";
    pilot.send_text(R"({"type":"mission","action":"resume"})");
    EXPECT_TRUE(watcher.read_until(
        [&](const WsMessage& m) { return m.binary && tick_of(m.data) > paused_at; }, 2s));

    // The node recorded the edge pilot's command like any other.
    const auto session = http_get(c.edge1->port(), "/api/sessions/1");
    ASSERT_EQ(session.status, 200) << session.body;
    const json detail = json::parse(session.body);
    ASSERT_EQ(detail["commands"].size(), 1u);
    EXPECT_EQ(detail["commands"][0]["seq"], 7);
    EXPECT_EQ(detail["commands"][0]["tick"], ack["tick"]);
    EXPECT_NE(detail["commands"][0]["client"].get<std::string>().find("pilot on edge two"),
              std::string::npos);
}

TEST(Cluster, AKilledEdgeLosesOnlyItsClientsAndARestartedNatsServerIsResumedWithin5s) {
    Cluster c;
    WsClient on_one(c.edge1->port()), on_two(c.edge2->port());
    hello_observer(on_one, "on edge one");
    hello_observer(on_two, "on edge two");
    on_one.read_frame();
    const auto clients = [&] { return missions_of(c.node->port())[0]["clients"].get<int>(); };
    ASSERT_TRUE(within(3s, [&] { return clients() == 2; }));

    c.edge1->stop(SIGKILL);
    // Five seconds, 150 ticks: one frame that a busy machine coalesces (latest frame wins) is
    // within 99 %; an edge held up by the other's death would lose dozens.
    const auto tally = tally_frames(on_two, 5s);
    EXPECT_TRUE(tally.kept_at_least(99)) << tally.received << " frames over " << tally.span
                                         << " ticks, " << tally.missed.size() << " missed";
    // The node notices the silent edge and lets its client go.
    EXPECT_TRUE(within(8s, [&] { return clients() == 1; })) << clients();

    // NATS down: the frames stop (those already on their way drain within half a second).
    c.nats.stop();
    const auto stopped = std::chrono::steady_clock::now();
    std::uint64_t last = 0;
    while (const auto m = on_two.read(500ms)) {
        if (m->binary)
            last = tick_of(m->data);
    }
    c.nats.start_again();
    const auto back = std::chrono::steady_clock::now();
    const auto resumed = on_two.read_until(
        [&](const WsMessage& m) { return m.binary && tick_of(m.data) > last; }, 5s);
    ASSERT_TRUE(resumed) << "no frame within 5 s of nats-server's return";
    const auto at = std::chrono::steady_clock::now();
    std::cout << "frames resumed " << std::chrono::duration<double>(at - back).count()
              << " s after nats-server was back (it was down for "
              << std::chrono::duration<double>(back - stopped).count() << " s)\n";
    // The frames a client missed are those of the outage alone.
    EXPECT_GT(tick_of(resumed->data), last + 10);
    EXPECT_TRUE(tally_frames(on_two, 2s).kept_at_least(99));
    EXPECT_TRUE(on_two.is_open());

    // The mission never stopped recording: every tick has its hash.
    c.node->stop(SIGTERM);
    const auto verified = run_swarmpilot("sessions --db " + c.db + " verify 1");
    EXPECT_EQ(verified.exit_code, 0) << verified.output;
    EXPECT_NE(verified.output.find("ok"), std::string::npos) << verified.output;
}

TEST(Cluster, ANodeThatDiesLeavesDiscoveryWithin5sAndItsClientsAreTold) {
    Cluster c;
    WsClient watcher(c.edge1->port());
    hello_observer(watcher, "watcher");
    watcher.read_frame();
    c.node->stop(SIGKILL);
    const auto killed = std::chrono::steady_clock::now();
    const auto told = watcher.read_until(
        [](const WsMessage& m) {
            return !m.binary && m.data.find("\"error\"") != std::string::npos;
        },
        5s);
    ASSERT_TRUE(told) << "no error within 5 s of the node's death";
    EXPECT_NE(told->data.find("node node-a stopped answering"), std::string::npos) << told->data;
    EXPECT_FALSE(watcher.read(2s));
    EXPECT_EQ(watcher.close_code(), 1001);
    EXPECT_TRUE(within(1s, [&] { return missions_of(c.edge1->port()).empty(); }));
    EXPECT_TRUE(within(2s, [&] { return missions_of(c.edge2->port()).empty(); }));
    std::cout << "the edge dropped the dead node after "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count()
              << " s\n";
    // A hello now finds no mission, and says why.
    WsClient late(c.edge2->port());
    late.send_text(R"({"type":"hello","role":"observer"})");
    EXPECT_NE(error_message(late).find("no node of the cluster"), std::string::npos);

    // The restarted node marks the session crashed and the edges find it again.
    c.node = std::make_unique<ServerProcess>(node_args(c.nats, c.db));
    ASSERT_TRUE(within(5s, [&] { return missions_of(c.edge2->port()).size() == 1; }));
    json sessions;
    EXPECT_TRUE(within(3s, [&] {  // the new session's row is written by the recorder's thread
        sessions = json::parse(http_get(c.edge2->port(), "/api/sessions").body);
        return sessions["total"] == 2;
    })) << sessions.dump();
    EXPECT_EQ(sessions["sessions"][1]["end_reason"], "crashed") << sessions.dump();
    // The crashed session verifies, every stored tick of it.
    const auto verified = run_swarmpilot("sessions --db " + c.db + " verify 1");
    std::cout << verified.output;
    EXPECT_EQ(verified.exit_code, 0) << verified.output;
    const auto last = sessions["sessions"][1]["last_tick"].get<std::int64_t>();
    EXPECT_NE(verified.output.find("ok"), std::string::npos) << verified.output;
    EXPECT_NE(verified.output.find("to " + std::to_string(last)), std::string::npos)
        << "not verified to its last stored tick " << last << ": " << verified.output;
}

TEST(Cluster, AReplayThroughAnEdgeEqualsTheReplayOnTheNodeByteForByte) {
    Cluster c;
    {
        WsClient pilot(c.node->port());
        become_pilot(pilot, "pilot");
        pilot.send_text(R"({"type":"command","seq":1,"d_angle_deg":20})");
        pilot.read_type("ack");
        std::this_thread::sleep_for(2s);
        pilot.send_text(R"({"type":"mission","action":"reset"})");  // session 1 ends
        pilot.read_type("event");
    }
    const auto replay = [](std::uint16_t port) {
        WsClient viewer(port);
        viewer.send_text(R"({"type":"hello","replay":1})");
        EXPECT_EQ(viewer.read_type("welcome")["role"], "replay");
        viewer.read_type("replay_status");
        std::vector<std::string> frames;
        const auto frame_at = [&](std::uint64_t tick) {
            const auto m = viewer.read_until(
                [&](const WsMessage& m) { return m.binary && tick_of(m.data) == tick; }, 5s);
            frames.push_back(m ? m->data : "no frame at tick " + std::to_string(tick));
        };
        for (int tick : {0, 1, 17, 45, 30}) {
            viewer.send_text(R"({"type":"replay","action":"seek","tick":)" + std::to_string(tick) +
                             "}");
            frame_at(static_cast<std::uint64_t>(tick));
        }
        viewer.send_text(R"({"type":"view","rect":[-5,-5,5,5],"pixels":[64,64]})");
        viewer.send_text(R"({"type":"replay","action":"step","ticks":3})");
        frame_at(33);
        return frames;
    };
    const auto on_node = replay(c.node->port());
    const auto via_edge = replay(c.edge1->port());
    ASSERT_EQ(on_node.size(), via_edge.size());
    for (std::size_t i = 0; i < on_node.size(); ++i)
        EXPECT_EQ(without_sent_at(on_node[i]), without_sent_at(via_edge[i])) << "frame " << i;
    // The session API answers alike.
    for (const std::string target :
         {"/api/sessions", "/api/sessions/1", "/api/sessions/1/export.csv", "/api/sessions/9"}) {
        const auto direct = http_get(c.node->port(), target);
        const auto relayed = http_get(c.edge1->port(), target);
        EXPECT_EQ(relayed.status, direct.status) << target;
        EXPECT_EQ(relayed.body, direct.body) << target;
    }
}

TEST(Cluster, CredentialsComeFromTheEnvironmentNeverFromTheUrl) {
    const auto refused = run_swarmpilot("edge --nats nats://user:secret@127.0.0.1:4222");
    EXPECT_NE(refused.exit_code, 0);
    EXPECT_NE(refused.output.find("no credentials in the URL"), std::string::npos)
        << refused.output;
    EXPECT_EQ(refused.output.find("secret"), std::string::npos) << "the password was echoed";
    const auto bad_name = run_swarmpilot("edge --nats nats://127.0.0.1:4222 --edge-name a.b");
    EXPECT_NE(bad_name.exit_code, 0);
    EXPECT_NE(bad_name.output.find("is not one of"), std::string::npos) << bad_name.output;

    NatsServer nats("cluster-token-0123456789");
    setenv("SWARMPILOT_NATS_TOKEN", "cluster-token-0123456789", 1);
    ServerProcess node(node_args(nats, fresh_temp_dir("cluster-auth") + "/node.db"));
    auto edge = start_edge(nats, "edge-with-token");
    setenv("SWARMPILOT_NATS_TOKEN", "not-the-token", 1);
    const auto wrong = run_swarmpilot("edge --port 0 --nats " + nats.url());
    unsetenv("SWARMPILOT_NATS_TOKEN");
    EXPECT_NE(wrong.exit_code, 0);
    EXPECT_NE(wrong.output.find("Authorization"), std::string::npos) << wrong.output;
    WsClient watcher(edge->port());
    hello_observer(watcher, "watcher");
    watcher.read_frame();
    EXPECT_EQ(node.output().find("cluster-token"), std::string::npos);
}

TEST(Cluster, AViewOnAnEdgeGivesTheViewFrameANodeGivesAtOnceAlsoWhilePaused) {
    NatsServer nats;
    ServerProcess node(node_args(nats, fresh_temp_dir("cluster-view") + "/node.db",
                                 {"--scenario", temp_scenario("view_field", 1000)}));
    auto edge = start_edge(nats, "edge-view");
    WsClient pilot(node.port()), on_node(node.port()), on_edge(edge->port());
    become_pilot(pilot, "pilot");
    hello_observer(on_node, "on the node");
    hello_observer(on_edge, "on the edge");
    on_edge.read_frame();
    pilot.send_text(R"({"type":"mission","action":"pause"})");
    on_node.read_type("event");
    on_edge.read_type("event");
    for (auto* client : {&on_node, &on_edge}) {
        while (client->read(300ms)) {
        }
    }
    const std::string view = R"({"type":"view","rect":[10,10,20,20],"pixels":[256,256]})";
    on_node.send_text(view);
    on_edge.send_text(view);
    const auto from_node = on_node.read_frame(2s);
    const auto from_edge = on_edge.read_frame(2s);
    EXPECT_TRUE(decode(from_edge).flags & 2) << "not a view frame";
    EXPECT_LT(from_edge.size(), 88u + 8u * 1000u);
    EXPECT_EQ(without_sent_at(from_edge), without_sent_at(from_node));
}

TEST(Cluster, TwoNodesRunningMissionOneAreToldApartByTheHellosNode) {
    NatsServer nats;
    const std::string dir = fresh_temp_dir("cluster-two-nodes");
    ServerProcess a(node_args(nats, dir + "/a.db", {"--scenario", "open_field"}, "node-a"));
    ServerProcess b(node_args(nats, dir + "/b.db", {"--scenario", "zigzag"}, "node-b"));
    auto edge = start_edge(nats, "edge-one", 2);
    const json missions = missions_of(edge->port());
    ASSERT_EQ(missions.size(), 2u);
    EXPECT_EQ(missions[0]["node"], "node-a");
    EXPECT_EQ(missions[1]["node"], "node-b");
    const std::string scenario_b = missions[1]["scenario"];
    ASSERT_NE(missions[0]["scenario"], scenario_b);

    WsClient client(edge->port());
    client.send_text(R"({"type":"hello","mission":1})");
    EXPECT_EQ(error_message(client),
              "hello.mission: mission 1 runs on several nodes (node-a, node-b); name one in "
              "hello.node");
    client.send_text(R"({"type":"hello","mission":1,"node":"node-c"})");
    EXPECT_EQ(error_message(client), "hello.node: no node node-c in the cluster");
    client.send_text(R"({"type":"hello","mission":2,"node":"node-b"})");
    EXPECT_EQ(error_message(client), "hello.mission: no mission 2 on node node-b");
    client.send_text(R"({"type":"hello","mission":1,"node":"node-b"})");
    EXPECT_EQ(client.read_type("welcome")["mission"]["scenario"], scenario_b);
    // The edge fans each mission out to its own members only: mission 1 of node-a (open_field,
    // 30 robots) beside mission 1 of node-b (zigzag, 10), on the same edge.
    WsClient watcher_a(edge->port());
    watcher_a.send_text(R"({"type":"hello","mission":1,"node":"node-a"})");
    watcher_a.read_type("welcome");
    for (int k = 0; k < 10; ++k) {
        EXPECT_EQ(decode(client.read_frame()).robots.size(), 10u);
        EXPECT_EQ(decode(watcher_a.read_frame()).robots.size(), 30u);
    }

    // A replay and the session API go to the node named, each node's own store.
    WsClient viewer(edge->port());
    viewer.send_text(R"({"type":"hello","replay":1,"node":"node-b"})");
    EXPECT_EQ(viewer.read_type("welcome")["mission"]["scenario"], scenario_b);
    const auto relayed = http_get(edge->port(), "/api/sessions/1?node=node-b");
    EXPECT_EQ(relayed.status, 200);
    EXPECT_EQ(json::parse(relayed.body)["scenario"], scenario_b);
    EXPECT_EQ(json::parse(http_get(edge->port(), "/api/missions/1?node=node-b").body)["scenario"],
              scenario_b);

    // A node refuses a hello meant for another, and a server outside a cluster any.
    WsClient direct(a.port());
    direct.send_text(R"({"type":"hello","node":"node-b"})");
    EXPECT_EQ(error_message(direct), "hello.node: this is node node-a");
    direct.send_text(R"({"type":"hello","node":"node-a"})");
    EXPECT_EQ(direct.read_type("welcome")["mission"]["scenario"], missions[0]["scenario"]);
    ServerProcess alone({"--db", dir + "/alone.db"});
    WsClient outside(alone.port());
    outside.send_text(R"({"type":"hello","node":"node-a"})");
    EXPECT_EQ(error_message(outside), "hello.node: this server is not part of a cluster");
}

TEST(Cluster, EdgesListEachOtherForConsolesAndAcceptEachOthersPagesAfterTheyGo) {
    Cluster c;
    auto far = start_edge(c.nats, "edge-far", 1, {"--advertise", "https://Edge3.example.org:8443"});
    const auto listed = [&](std::size_t count) {
        return within(5s, [&] { return edges_of(c.edge1->port()).size() == count; });
    };
    ASSERT_TRUE(listed(3)) << edges_of(c.edge1->port()).dump();
    const json edges = edges_of(c.edge1->port());
    int own = 0;
    for (const auto& e : edges) {
        const std::string url = e["url"];
        if (e["self"] == true) {
            ++own;
            EXPECT_EQ(url, "http://127.0.0.1:" + std::to_string(c.edge1->port()) + "/");
        }
        EXPECT_TRUE(url == "https://Edge3.example.org:8443/" ||
                    url.starts_with("http://127.0.0.1:"))
            << url;
    }
    EXPECT_EQ(own, 1);
    // A page of the far edge may open a socket here; a page of another site may not.
    EXPECT_EQ(websocket_upgrade_status(c.edge1->port(), "https://edge3.example.org:8443"), 101);
    EXPECT_EQ(websocket_upgrade_status(c.edge1->port(), "https://edge4.example.org:8443"), 403);
    far->stop(SIGKILL);
    EXPECT_TRUE(listed(2)) << edges_of(c.edge1->port()).dump();
    EXPECT_EQ(websocket_upgrade_status(c.edge1->port(), "https://edge3.example.org:8443"), 101);
    // A node lists itself alone; a bad --advertise stops the edge with the reason.
    const json node_edges = edges_of(c.node->port());
    ASSERT_EQ(node_edges.size(), 1u) << node_edges.dump();
    EXPECT_EQ(node_edges[0]["url"], "http://127.0.0.1:" + std::to_string(c.node->port()) + "/");
    EXPECT_EQ(node_edges[0]["self"], true);
    const auto bad = run_swarmpilot("edge --nats " + c.nats.url() + " --advertise ftp://x/");
    EXPECT_NE(bad.exit_code, 0);
    EXPECT_NE(bad.output.find("--advertise: must start with http:// or https://"),
              std::string::npos)
        << bad.output;
}

TEST(Cluster, AnExportLargerThanOneNatsMessageCrossesAnEdgeWhole) {
    NatsServer nats;
    ServerProcess node(node_args(nats, fresh_temp_dir("cluster-export") + "/node.db",
                                 {"--scenario", temp_scenario("export_field", 1000)}));
    auto edge = start_edge(nats, "edge-one");
    {
        WsClient pilot(node.port());
        become_pilot(pilot, "pilot");
        std::this_thread::sleep_for(2s);
        pilot.send_text(R"({"type":"mission","action":"reset"})");  // session 1 ends
        pilot.read_type("event");
    }
    // The recorder stores the session's last rows and its end together, a moment after the reset.
    ASSERT_TRUE(within(5s, [&] {
        const auto session = http_get(node.port(), "/api/sessions/1");
        return session.status == 200 && !json::parse(session.body)["end_reason"].is_null();
    }));
    for (const std::string target :
         {"/api/sessions/1/export.csv?every=1", "/api/sessions/1/export.mcap"}) {
        const auto direct = http_get(node.port(), target);
        const auto relayed = http_get(edge->port(), target);
        ASSERT_EQ(direct.status, 200) << target;
        EXPECT_EQ(relayed.status, 200) << target << ": " << relayed.body.substr(0, 200);
        EXPECT_GT(direct.body.size(), 1'048'576u) << target << ": fits one NATS message";
        EXPECT_TRUE(relayed.body == direct.body)
            << target << ": " << relayed.body.size() << " bytes relayed, " << direct.body.size()
            << " on the node";
        EXPECT_NE(relayed.headers.find("attachment"), std::string::npos) << relayed.headers;
    }
}
