// The cluster under the faults a field deployment meets, each with real processes (Debian's
// nats-server, a node, two edges): a stalled NATS server, a node killed and restarted on its
// store, a relayed export cut by a NATS restart. What the users see is checked from their side.
#include <gtest/gtest.h>
#include <signal.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "cluster_harness.hpp"
#include "live_server.hpp"

using namespace std::chrono_literals;
using namespace testing_support;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point since) {
    return std::chrono::duration<double>(Clock::now() - since).count();
}

// The resident memory of the node and both edges, in KiB.
std::array<std::uint64_t, 3> memory_of(const Cluster& c) {
    return {resident_kib(c.node->pid()), resident_kib(c.edge1->pid()),
            resident_kib(c.edge2->pid())};
}

}  // namespace

TEST(ClusterFaults, AStalledNatsServerLeavesEveryoneUpWithBoundedMemoryAndTheLatestFrameFirst) {
    Cluster c;
    WsClient watcher(c.edge1->port());
    hello_observer(watcher, "watcher");
    watcher.read_frame();
    std::this_thread::sleep_for(2s);
    const auto before = memory_of(c);

    ASSERT_EQ(kill(c.nats.pid(), SIGSTOP), 0);
    const auto stalled = Clock::now();
    std::uint64_t last = 0;  // the last tick seen before or during the stall
    auto during = before;
    bool looked = false;
    while (seconds_since(stalled) < 10) {
        if (const auto m = watcher.read(200ms); m && m->binary)
            last = tick_of(m->data);
        if (!looked && seconds_since(stalled) > 6) {  // the pings have timed out by now
            looked = true;
            EXPECT_EQ(metric(c.node->port(), R"(swarmpilot_nats_connected{role="node"})"), 0);
            EXPECT_EQ(metric(c.edge1->port(), R"(swarmpilot_nats_connected{role="edge"})"), 0);
            EXPECT_EQ(missions_of(c.node->port()).size(), 1u) << "the node's own API answers";
        }
        const auto now = memory_of(c);
        for (std::size_t k = 0; k < now.size(); ++k)
            during[k] = std::max(during[k], now[k]);
    }
    const auto node_tick = missions_of(c.node->port())[0].value("tick", 0);
    ASSERT_EQ(kill(c.nats.pid(), SIGCONT), 0);
    const auto resumed = Clock::now();
    std::printf("the node's mission was at tick %d when the stall ended\n", node_tick);

    // Frames come again within 5 s on the same connection, the newest first: not the stall's
    // 300 ticks replayed as a burst.
    const auto first = watcher.read_until(
        [&](const WsMessage& m) { return m.binary && tick_of(m.data) > last; }, 5s);
    ASSERT_TRUE(first) << "no frame within 5 s of nats-server's return";
    const double after_s = seconds_since(resumed);
    const auto first_tick = tick_of(first->data);
    int next_second = 0;
    const auto counting = Clock::now();
    while (seconds_since(counting) < 1) {
        if (const auto m = watcher.read(100ms); m && m->binary)
            ++next_second;
    }
    std::this_thread::sleep_for(2s);
    const auto after = memory_of(c);
    std::printf(
        "frames resumed %.2f s after the stall ended, at tick %llu (last before: %llu); "
        "%d frames in the next second\n",
        after_s, static_cast<unsigned long long>(first_tick), static_cast<unsigned long long>(last),
        next_second);
    const char* names[] = {"node", "edge-one", "edge-two"};
    for (std::size_t k = 0; k < before.size(); ++k) {
        std::printf("%s resident memory: %llu KiB before, at most %llu during, %llu after\n",
                    names[k], static_cast<unsigned long long>(before[k]),
                    static_cast<unsigned long long>(during[k]),
                    static_cast<unsigned long long>(after[k]));
        EXPECT_LT(during[k], before[k] + 64 * 1024) << names[k];
        EXPECT_LT(after[k], before[k] + 64 * 1024) << names[k];
    }
    EXPECT_GT(first_tick, last + 200) << "a stale frame came first";
    EXPECT_LE(next_second, 60) << "what queued during the stall was replayed";
    EXPECT_TRUE(watcher.is_open());
    for (const auto* server : {c.node.get(), c.edge1.get(), c.edge2.get()})
        EXPECT_EQ(http_get(server->port(), "/healthz").status, 200);
    EXPECT_EQ(missions_of(c.edge2->port()).size(), 1u);
}

// An export relayed in parts, cut by a NATS restart: the edge answers 502 naming the part it
// stopped at and keeps no file of it; once NATS is back the same export crosses whole. The node is
// held (SIGSTOP) once the first part reaches the edge and NATS stops then, so that the cut lands
// in the middle however fast this machine moves the parts.
TEST(ClusterFaults, ARelayedExportCutByANatsRestartIs502NamingThePartAndLeavesNoFile) {
    NatsServer nats;
    const std::string dir = fresh_temp_dir("cluster-cut");
    ServerProcess node(
        node_args(nats, dir + "/node.db", {"--scenario", temp_scenario("export_field", 1000)}));
    const std::string spool = dir + "/edge-tmp";
    std::filesystem::create_directories(spool);
    setenv("TMPDIR", spool.c_str(), 1);  // the edge spools long answers here
    auto edge = start_edge(nats, "edge-one");
    unsetenv("TMPDIR");
    {
        WsClient pilot(node.port());
        become_pilot(pilot, "pilot");
        std::this_thread::sleep_for(3s);
        pilot.send_text(R"({"type":"mission","action":"reset"})");  // session 1 ends
        pilot.read_type("event");
    }
    const std::string target = "/api/sessions/1/export.csv?every=1";
    const auto spooled = [&] {
        return std::distance(std::filesystem::directory_iterator(spool),
                             std::filesystem::directory_iterator{});
    };
    std::thread cut([&] {
        const auto deadline = Clock::now() + 20s;
        while (spooled() == 0 && Clock::now() < deadline)
            std::this_thread::sleep_for(1ms);  // the parts cross in tens of milliseconds
        kill(node.pid(), SIGSTOP);
        nats.stop();
    });
    const auto relayed = http_get(edge->port(), target);
    cut.join();
    nats.start_again();  // from this thread: the server dies with the thread that started it
    kill(node.pid(), SIGCONT);
    EXPECT_EQ(relayed.status, 502) << relayed.body.substr(0, 300);
    const auto said = relayed.body.find("stopped after ");
    ASSERT_NE(said, std::string::npos) << relayed.body.substr(0, 300);
    int got = 0, of = 0;
    ASSERT_EQ(std::sscanf(relayed.body.c_str() + said, "stopped after %d of %d parts", &got, &of),
              2)
        << relayed.body.substr(said, 100);
    std::printf("the relayed export stopped after %d of %d parts\n", got, of);
    EXPECT_GE(got, 1);
    EXPECT_LT(got, of);
    EXPECT_EQ(spooled(), 0) << "the edge kept the cut answer's file";

    const auto direct = http_get(node.port(), target);
    ASSERT_EQ(direct.status, 200);
    HttpReply again;
    EXPECT_TRUE(within(15s,
                       [&] {
                           again = http_get(edge->port(), target);
                           return again.status == 200;
                       }))
        << again.status << ": " << again.body.substr(0, 200);
    EXPECT_TRUE(again.body == direct.body) << again.body.size() << " of " << direct.body.size();
    EXPECT_EQ(spooled(), 0);
}
