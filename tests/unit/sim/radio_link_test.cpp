// The link model (control.link) through the simulation: range, walls, loss alone and in bursts,
// latency, relaying, and what the operator sees through a late downlink.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/headless_run.hpp"
#include "sim/simulation.hpp"

namespace {

// Robots in a big room with zones too small to see each other or the walls: only commands turn
// them. A wall from (50, 40) to (50, 60) stands between the base at (40, 50) and anything east.
sim::Scenario room(int count, const std::string& link, double dt = 0.1, std::uint64_t seed = 1,
                   const std::string& control_extra = "") {
    return sim::parse_scenario(
        R"({"name": "room", "world": {"bounds": [0, 0, 200, 100],
              "walls": [[50, 40, 50, 60]]},
            "swarm": {"count": )" +
        std::to_string(count) + R"(, "spawn": {"box": [30, 45, 35, 55]}, "heading_deg": 90,
                      "speed": 0.5, "zones": {"zor": 0.05, "zoo": 0.06, "zoa": 0.07}},
            "control": {)" +
        control_extra + (control_extra.empty() ? "" : ", ") + R"("link": )" + link + R"(},
            "sim": {"dt": )" +
        std::to_string(dt) + R"(, "seed": )" + std::to_string(seed) + "}}");
}

// Puts robot i at positions[i] (the spawn is random), keeping everything else.
void place(sim::Simulation& s, const std::vector<sim::Vec2>& positions) {
    sim::SimulationState state = s.state();
    for (std::size_t i = 0; i < positions.size(); ++i)
        state.robots[i].position = positions[i];
    ASSERT_TRUE(s.restore(state));
}

// The first tick (1-based: the number of steps taken) after which robot i has turned.
std::vector<int> turn_ticks(sim::Simulation& s, const sim::ManualCommand& command, int ticks) {
    std::vector<int> turned(s.robots().size(), -1);
    for (int t = 0; t < ticks; ++t) {
        s.step(t == 0 ? command : sim::ManualCommand{});
        for (std::size_t i = 0; i < turned.size(); ++i) {
            if (turned[i] < 0 && std::abs(s.robots()[i].heading - std::numbers::pi / 2) > 1e-12)
                turned[i] = static_cast<int>(s.tick());
        }
    }
    return turned;
}

const std::string kOpen = R"({"base": [40, 50]})";

}  // namespace

TEST(RadioLink, ACommandWithOneSecondOfLatencyActsThirtyTicksLater) {
    sim::Simulation s(room(1, R"({"base": [40, 50], "uplink": {"latency_ms": 1000}})", 1.0 / 30));
    const auto turned = turn_ticks(s, {0, 0, 10}, 40);
    EXPECT_EQ(turned[0], 31);  // sent with step 1 (tick 0), acts in the step of tick 30

    sim::Simulation now(room(1, kOpen, 1.0 / 30));
    EXPECT_EQ(turn_ticks(now, {0, 0, 10}, 5)[0], 1);
}

TEST(RadioLink, APerfectLinkMovesExactlyLikeNoLinkModel) {
    sim::Scenario plain = room(5, kOpen);
    plain.control.link.reset();
    sim::Simulation a(plain), b(room(5, kOpen));
    for (int t = 0; t < 60; ++t) {
        const sim::ManualCommand c{t % 7 == 0 ? 0.03 : 0.0, t % 11 == 0 ? -0.02 : 0.0,
                                   t % 3 == 0 ? 8.0 : 0.0};
        a.step(c);
        b.step(c);
    }
    for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(a.robots()[i].position, b.robots()[i].position);
        EXPECT_EQ(a.robots()[i].speed, b.robots()[i].speed);
        EXPECT_EQ(a.robots()[i].zone_scale, b.robots()[i].zone_scale);
    }
}

TEST(RadioLink, LossOfEveryPacketEqualsEveryLinkFailed) {
    for (const std::string lost : {"", R"("lost_channels": ["angle"])"}) {
        sim::Scenario failed = room(6, kOpen, 0.1, 3, lost);
        failed.control.link.reset();
        for (int i = 0; i < 6; ++i)
            failed.control.failed_links.push_back(i);
        sim::Simulation a(failed);
        sim::Simulation b(
            room(6, R"({"base": [40, 50], "loss": {"model": "bernoulli", "p": 1}})", 0.1, 3, lost));
        for (int t = 0; t < 50; ++t) {
            const sim::ManualCommand c{0.02, t % 2 ? 0.01 : 0.0, 12.0};
            a.step(c);
            b.step(c);
        }
        for (std::size_t i = 0; i < 6; ++i) {
            EXPECT_EQ(a.robots()[i].position, b.robots()[i].position) << lost;
            EXPECT_EQ(a.robots()[i].speed, b.robots()[i].speed) << lost;
            EXPECT_EQ(b.state().link.recent_losses[i], 0xff);
        }
        // Speed commands reach failed robots only in the paper's literal variant.
        EXPECT_EQ(b.robots()[0].speed == 0.5, lost.empty()) << lost;
    }
}

TEST(RadioLink, TheSameSeedLosesTheSamePacketsAndAnotherSeedOthers) {
    const std::string bursty = R"({"base": [40, 50], "loss": {"model": "gilbert_elliott",
        "loss_good": 0.05, "loss_bad": 0.9, "good_to_bad": 0.1, "bad_to_good": 0.3},
        "uplink": {"latency_ms": 300, "jitter_ms": 200}})";
    auto run = [&](std::uint64_t seed) {
        sim::Simulation s(room(8, bursty, 0.1, seed));
        std::vector<std::uint8_t> losses;
        for (int t = 0; t < 80; ++t) {
            s.step({0, 0, t % 2 ? 5.0 : -5.0});
            losses.insert(losses.end(), s.state().link.recent_losses.begin(),
                          s.state().link.recent_losses.end());
        }
        return std::pair{losses, s.state_hash()};
    };
    const auto first = run(4), again = run(4), other = run(5);
    EXPECT_EQ(first.first, again.first);
    EXPECT_EQ(first.second, again.second);
    EXPECT_NE(first.first, other.first);
    EXPECT_NE(first.second, other.second);
}

TEST(RadioLink, BernoulliAndBurstyLossLoseTheirMeanButBurstsComeTogether) {
    const sim::PacketLoss bursty{0.0, 1.0, 0.05, 0.2};
    EXPECT_DOUBLE_EQ(bursty.mean(), 0.2);
    auto measure = [](const std::string& loss) {
        sim::Simulation s(room(20, R"({"base": [40, 50], "loss": )" + loss + "}"));
        int lost = 0, sent = 0, repeats = 0;
        std::vector<bool> previous(20, false);
        for (int t = 0; t < 1000; ++t) {
            s.step({0, 0, t % 2 ? 1.0 : -1.0});
            for (std::size_t i = 0; i < 20; ++i) {
                const bool now = s.state().link.recent_losses[i] & 1;
                lost += now;
                repeats += now && previous[i];
                previous[i] = now;
                ++sent;
            }
        }
        return std::pair{static_cast<double>(lost) / sent, static_cast<double>(repeats) / lost};
    };
    const auto [bernoulli_mean, bernoulli_repeat] = measure(R"({"model": "bernoulli", "p": 0.2})");
    const auto [burst_mean, burst_repeat] = measure(R"({"model": "gilbert_elliott",
        "loss_good": 0, "loss_bad": 1, "good_to_bad": 0.05, "bad_to_good": 0.2})");
    EXPECT_NEAR(bernoulli_mean, 0.2, 0.02);
    EXPECT_NEAR(burst_mean, 0.2, 0.03);
    // After a loss, the next packet is lost with probability p alone, 1 - bad_to_good in bursts.
    EXPECT_NEAR(bernoulli_repeat, 0.2, 0.03);
    EXPECT_NEAR(burst_repeat, 0.8, 0.03);
}

TEST(RadioLink, AWallBetweenBaseAndRobotCutsTheLinkOrAddsItsLoss) {
    sim::Simulation cut(room(2, kOpen));
    place(cut, {{45, 50}, {60, 50}});  // the second behind the wall
    EXPECT_EQ(cut.radio()->hops()[0], 0);
    EXPECT_EQ(cut.radio()->hops()[1], sim::kUnreachable);
    const auto turned = turn_ticks(cut, {0, 0, 10}, 3);
    EXPECT_EQ(turned[0], 1);
    EXPECT_EQ(turned[1], -1);

    sim::Simulation lossy(room(40, R"({"base": [40, 50], "wall_loss": 0.5})"));
    std::vector<sim::Vec2> behind;
    for (int i = 0; i < 40; ++i)
        behind.push_back({60.0 + 2.0 * (i % 10), 44.0 + 3.0 * (i / 10)});
    place(lossy, behind);
    lossy.step({0, 0, 10});
    int lost = 0;
    for (int i = 0; i < 40; ++i) {
        EXPECT_EQ(lossy.radio()->hops()[static_cast<std::size_t>(i)], 0);
        lost += lossy.state().link.recent_losses[static_cast<std::size_t>(i)] & 1;
    }
    EXPECT_GT(lost, 8);  // about half of 40
    EXPECT_LT(lost, 32);
}

TEST(RadioLink, OutOfRangeRobotsHearOnlyThroughARelayChainWithTheSummedLatency) {
    const std::string chain = R"({"base": [10, 50], "range_m": 5,
        "uplink": {"latency_ms": 200}, "relay": {"range_m": 4.5, "hop_latency_ms": 100}})";
    sim::Simulation s(room(4, chain));
    place(s, {{14, 50}, {18, 50}, {22, 50}, {26, 50}});
    EXPECT_EQ(std::vector<int>(s.radio()->hops().begin(), s.radio()->hops().end()),
              (std::vector<int>{0, 1, 2, 3}));
    // dt 0.1 s: 200 ms is 2 ticks, each hop one more. Sent with the first step (tick 0).
    EXPECT_EQ(turn_ticks(s, {0, 0, 10}, 10), (std::vector<int>{3, 4, 5, 6}));

    sim::Scenario no_relay = room(4, chain);
    no_relay.control.link->relay.reset();
    sim::Simulation alone(no_relay);
    place(alone, {{14, 50}, {18, 50}, {22, 50}, {26, 50}});
    EXPECT_EQ(turn_ticks(alone, {0, 0, 10}, 10), (std::vector<int>{3, -1, -1, -1}));
}

TEST(RadioLink, ADeadRadioNeitherHearsNorRelays) {
    sim::Simulation s(room(3, R"({"base": [10, 50], "range_m": 5,
        "relay": {"range_m": 4.5}})"));
    place(s, {{14, 50}, {18, 50}, {22, 50}});
    ASSERT_TRUE(s.set_link(1, false));
    EXPECT_EQ(s.radio()->hops()[1], sim::kUnreachable);
    EXPECT_EQ(s.radio()->hops()[2], sim::kUnreachable);
    ASSERT_TRUE(s.set_link(1, true));
    EXPECT_EQ(s.radio()->hops()[2], 2);
}

TEST(RadioLink, TheOperatorSeesTheSwarmAsTheDownlinkDelaysIt) {
    sim::Simulation s(room(1, R"({"base": [40, 50], "downlink": {"latency_ms": 1000}})", 0.1));
    sim::OperatorPicture picture;
    for (int t = 0; t < 25; ++t) {
        const sim::SwarmView view = picture.next(s);
        EXPECT_EQ(view.tick, s.tick());
        EXPECT_EQ(view.picture_tick, s.tick() >= 10 ? s.tick() - 10 : 0);
        s.step();
    }
    sim::Simulation jittery(
        room(1, R"({"base": [40, 50], "downlink": {"latency_ms": 500, "jitter_ms": 300}})", 0.1));
    sim::OperatorPicture late;
    std::uint64_t last = 0;
    for (int t = 0; t < 200; ++t) {
        const sim::SwarmView view = late.next(jittery);
        EXPECT_GE(view.picture_tick, last);  // never goes back in time
        if (view.tick >= 8) {                // 2 to 8 ticks late
            EXPECT_GE(view.picture_tick + 8, view.tick);
            EXPECT_LE(view.picture_tick + 2, view.tick);
        }
        last = view.picture_tick;
        jittery.step();
    }
}

TEST(RadioLink, TheScenarioNamesTheKeyOfABadLink) {
    auto problem = [](const std::string& link) {
        try {
            room(1, link);
        } catch (const sim::ScenarioError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_EQ(problem(R"({"base": [400, 50]})"),
              "scenario: control.link.base: must lie inside world.bounds");
    EXPECT_EQ(problem(R"({"base": [4, 5], "loss": {"model": "lossy"}})"),
              "scenario: control.link.loss.model: must be \"bernoulli\" or \"gilbert_elliott\", "
              "got \"lossy\"");
    EXPECT_NE(problem(R"({"base": [4, 5], "loss": {"model": "bernoulli", "p": 1.5}})")
                  .find("control.link.loss.p"),
              std::string::npos);
    EXPECT_NE(problem(R"({"base": [4, 5], "uplink": {"latency": 10}})").find("control.link.uplink"),
              std::string::npos);
    EXPECT_NE(problem(R"({"base": [4, 5], "relay": {}})").find("control.link.relay.range_m"),
              std::string::npos);
    EXPECT_NE(problem(R"({"base": [4, 5], "range_m": -1})").find("control.link.range_m"),
              std::string::npos);
    EXPECT_EQ(problem(kOpen), "accepted");
}
