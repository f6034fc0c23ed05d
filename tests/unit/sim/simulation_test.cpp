#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include "sim/headless_run.hpp"
#include "sim/worker_pool.hpp"
#include "test_scenarios.hpp"

using sim::Vec2;

namespace {

std::uint64_t hash_after(sim::Scenario scenario, int ticks, sim::SimulationOptions options = {}) {
    sim::Simulation simulation(std::move(scenario), std::move(options));
    for (int t = 0; t < ticks; ++t) {
        sim::ManualCommand command;
        if (t % 3 == 0)
            command.d_angle_deg = (t % 60 < 30) ? 5.0 : -5.0;
        if (t % 50 == 0)
            command.d_zones = 0.05;
        simulation.step(command);
    }
    return simulation.state_hash();
}

sim::Scenario noisy(int count, std::uint64_t seed) {
    return test_scenarios::open_square(count, 30.0, seed, R"(, "noise_rad": 0.05)");
}

}  // namespace

TEST(Simulation, SameSeedSameHash) {
    EXPECT_EQ(hash_after(noisy(60, 3), 300), hash_after(noisy(60, 3), 300));
}

TEST(Simulation, AnotherSeedAnotherHash) {
    EXPECT_NE(hash_after(noisy(60, 3), 300), hash_after(noisy(60, 4), 300));
}

TEST(Simulation, TwoThreadsGiveBitIdenticalResults) {
    sim::WorkerPool pool(2, 1);  // every range split, however small
    ASSERT_EQ(pool.threads(), 2) << "this test needs a machine with two cores";
    sim::SimulationOptions two;
    two.parallel_for = pool.parallel_for();
    for (int count : {1, 7, 200}) {
        EXPECT_EQ(hash_after(noisy(count, 9), 200), hash_after(noisy(count, 9), 200, two)) << count;
    }
}

TEST(Simulation, GridAndAllPairsSeeTheSameSwarm) {
    // Same neighbours, possibly summed in another order: the states agree to rounding.
    sim::Simulation grid(noisy(80, 5));
    sim::SimulationOptions reference;
    reference.search = sim::NeighborSearch::all_pairs;
    sim::Simulation all_pairs(noisy(80, 5), reference);
    for (int t = 0; t < 100; ++t) {
        grid.step();
        all_pairs.step();
    }
    for (std::size_t i = 0; i < grid.robots().size(); ++i) {
        EXPECT_NEAR((grid.robots()[i].position - all_pairs.robots()[i].position).norm(), 0.0, 1e-9);
        EXPECT_EQ(grid.decisions()[i].rule, all_pairs.decisions()[i].rule);
    }
}

TEST(Simulation, HashCoversEveryPartOfTheState) {
    sim::Simulation simulation(noisy(5, 1));
    const auto base = simulation.state_hash();
    auto state = simulation.state();
    state.robots[2].speed += 1e-12;
    sim::Simulation other(noisy(5, 1));
    ASSERT_TRUE(other.restore(state));
    EXPECT_NE(other.state_hash(), base);
    ASSERT_TRUE(simulation.set_link(4, false));
    EXPECT_NE(simulation.state_hash(), base);
    EXPECT_FALSE(simulation.set_link(5, false));
    EXPECT_FALSE(simulation.set_link(-1, false));
}

TEST(Simulation, RestoreResumesExactly) {
    sim::Simulation a(noisy(40, 2));
    for (int t = 0; t < 50; ++t)
        a.step();
    const auto keyframe = a.state();
    for (int t = 0; t < 50; ++t)
        a.step();
    sim::Simulation b(noisy(40, 2));
    ASSERT_TRUE(b.restore(keyframe));
    for (int t = 0; t < 50; ++t)
        b.step();
    EXPECT_EQ(a.state_hash(), b.state_hash());
    sim::Simulation wrong_size(noisy(41, 2));
    EXPECT_FALSE(wrong_size.restore(keyframe));
}

TEST(Simulation, SpawnIsInsideTheBoxAndClearOfWalls) {
    const auto scenario = sim::load_scenario("zigzag");
    sim::Simulation simulation(scenario);
    for (const auto& r : simulation.robots()) {
        EXPECT_TRUE(scenario.swarm.spawn.contains(r.position));
        EXPECT_TRUE(simulation.world().is_free(r.position, scenario.swarm.robot_radius));
        EXPECT_NEAR(r.heading, sim::deg_to_rad(90), 1e-15);
    }
}

TEST(Simulation, TurningIsLimitedByTheTurningRate) {
    // Two robots side by side heading apart: attraction wants 90 degrees, they get theta a tick.
    auto scenario = sim::parse_scenario(R"({"name": "t", "world": {"bounds": [0, 0, 20, 20]},
        "swarm": {"count": 2, "spawn": {"box": [10, 5, 10.001, 15]}, "heading_deg": 0,
                  "turn_rate_deg_s": 30, "zones": {"zor": 0.2, "zoo": 0.3, "zoa": 8}},
        "sim": {"dt": 0.1}})");
    sim::Simulation simulation(scenario);
    simulation.step();
    for (const auto& d : simulation.decisions()) {
        EXPECT_NEAR(std::abs(d.alpha_s), sim::deg_to_rad(3.0), 1e-12);
    }
}

TEST(Simulation, ContactsAreCountedWhenTheyBegin) {
    // One robot driven into the wall: one contact however long it stays pressed against it.
    auto scenario = sim::parse_scenario(R"({"name": "t", "world": {"bounds": [0, 0, 10, 10]},
        "swarm": {"count": 1, "spawn": {"box": [8, 5, 8.01, 5.01]}, "heading_deg": 0,
                  "speed": 1, "zones": {"zor": 0.01, "zoo": 0.02, "zoa": 0.03}}})");
    sim::Simulation simulation(scenario);
    for (int t = 0; t < 200; ++t)
        simulation.step();
    EXPECT_EQ(simulation.contacts().wall, 1u);
    EXPECT_TRUE(simulation.robots()[0].touching_wall);
    EXPECT_NEAR(simulation.robots()[0].position.x(), 10 - 0.15, 1e-6);
}
