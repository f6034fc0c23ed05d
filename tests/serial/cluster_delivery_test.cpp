// Delivery through a cluster, measured with nothing else running: a node and two edges on
// Debian's nats-server, a hundred observers split across the edges.
#include <gtest/gtest.h>

#include <atomic>
#include <latch>
#include <thread>

#include "frame_tally.hpp"
#include "live_server.hpp"
#include "nats_server.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using namespace testing_support;

TEST(ClusterDelivery, AHundredObserversSplitAcrossTwoEdgesEachKeepAtLeast99PercentOfTheFrames) {
    NatsServer nats;
    ServerProcess node(server_args({"--nats", nats.url(), "--node-name", "node-a"}));
    std::vector<std::unique_ptr<ServerProcess>> edges;
    for (const char* name : {"edge-one", "edge-two"}) {
        edges.push_back(std::make_unique<ServerProcess>(
            "edge", std::vector<std::string>{"--nats", nats.url(), "--edge-name", name}, 20s));
    }
    // Counted once every observer has joined (as in offenders_test.cpp): the joining is setup.
    constexpr int kObservers = 100;
    std::latch all_joined(kObservers);
    std::vector<std::thread> threads;
    std::vector<FrameTally> tallies(kObservers);
    std::atomic<int> failures{0};
    for (int i = 0; i < kObservers; ++i) {
        threads.emplace_back([&, i] {
            bool counted_down = false;
            try {
                const auto port = edges[i % 2]->port();
                std::unique_ptr<WsClient> client;
                // An edge learns of the node from its first announcement (within a second).
                for (int attempt = 0; attempt < 50 && !client; ++attempt) {
                    auto candidate = std::make_unique<WsClient>(port);
                    candidate->send_text(R"({"type":"hello","role":"observer"})");
                    const auto answer =
                        candidate->read_until([](const WsMessage& m) { return !m.binary; }, 5s);
                    if (answer && answer->data.find("\"welcome\"") != std::string::npos)
                        client = std::move(candidate);
                    else
                        std::this_thread::sleep_for(100ms);
                }
                if (!client)
                    throw std::runtime_error("no welcome");
                client->read_frame();
                all_joined.count_down();
                counted_down = true;
                while (!all_joined.try_wait())
                    client->read_frame();
                tallies[i] = tally_frames(*client, 8s);
            } catch (const std::exception&) {
                ++failures;
                if (!counted_down)
                    all_joined.count_down();
            }
        });
    }
    // What the edges take from NATS while every observer is in: one copy of each frame per edge
    // (and an announcement a second), whatever the number of its clients.
    all_joined.wait();
    const auto messages_in = [&](const ServerProcess& edge) {
        return metric(edge.port(), "swarmpilot_nats_messages_in_total{role=\"edge\"}");
    };
    const auto ticks = [&] { return metric(node.port(), "swarmpilot_ticks_total{mission=\"1\"}"); };
    const double ticks_before = ticks();
    std::vector<double> before;
    for (const auto& edge : edges)
        before.push_back(messages_in(*edge));
    std::this_thread::sleep_for(5s);
    const double ticked = ticks() - ticks_before;
    for (std::size_t e = 0; e < edges.size(); ++e) {
        const double taken = messages_in(*edges[e]) - before[e];
        std::cout << "edge " << e + 1 << ": " << taken << " NATS messages in over " << ticked
                  << " ticks\n";
        EXPECT_LT(taken, 1.2 * ticked + 10) << "an edge gets more than one copy of a frame";
        EXPECT_GT(taken, 0.9 * ticked);
    }
    for (auto& t : threads)
        t.join();
    EXPECT_EQ(failures, 0);
    std::uint64_t worst_received = 0, worst_span = 1;
    for (int i = 0; i < kObservers; ++i) {
        EXPECT_TRUE(tallies[i].kept_at_least(99))
            << "observer " << i << " on edge " << i % 2 + 1 << ": " << tallies[i].received << " of "
            << tallies[i].span;
        if (tallies[i].received * worst_span < worst_received * tallies[i].span || i == 0)
            worst_received = tallies[i].received, worst_span = tallies[i].span;
    }
    std::cout << "worst observer: " << worst_received << " of " << worst_span << " frames\n";
}
