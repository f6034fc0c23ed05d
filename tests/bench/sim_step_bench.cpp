// Step time against swarm size at the open field's spawn density (30 robots in 100 m^2), the
// grid neighbour search against the all-pairs reference, and with and without resolving the
// contacts of solid robots, and with the radio link model. Run with `make bench` (build/bench).
#include <benchmark/benchmark.h>

#include <cmath>

#include "sim/simulation.hpp"
#include "sim/worker_pool.hpp"

namespace {

constexpr double kDensity = 0.3;  // robots per m^2, as open_field.json spawns them

sim::Scenario field_of(int count) {
    sim::Scenario s = sim::load_scenario("open_field");
    const double side = std::sqrt(count / kDensity) + 2.0;
    s.world.bounds = {0, 0, side, side};
    s.swarm.count = count;
    s.swarm.spawn = {1, 1, side - 1, side - 1};
    s.route.clear();
    s.goal.reset();
    return s;
}

// The link model at its busiest: a base in the middle reaching a third of the field, every
// other robot relaying (3 m, BFS over the grid every tick), bursty loss, 300 +- 100 ms, so that
// about 10 ticks of packets (one per robot and command) are in flight.
void add_radio(sim::Scenario& s) {
    sim::LinkDef link;
    link.base = {s.world.bounds.width() / 2, s.world.bounds.height() / 2};
    link.range_m = s.world.bounds.width() / 6;
    link.loss = {0.05, 0.8, 0.05, 0.25};
    link.uplink = {300, 100};
    link.relay = sim::RelayDef{3, 20};
    s.control.link = link;
}

void step_time(benchmark::State& state, sim::NeighborSearch search, int threads, bool solid = true,
               bool radio = false) {
    const int count = static_cast<int>(state.range(0));
    sim::WorkerPool pool(threads);
    sim::SimulationOptions options;
    options.search = search;
    options.solid_robots = solid;
    if (threads > 1)
        options.parallel_for = pool.parallel_for();
    sim::Scenario scenario = field_of(count);
    if (radio)
        add_radio(scenario);
    sim::Simulation simulation(scenario, options);
    for (int t = 0; t < 10; ++t)
        simulation.step();  // past the spawn transient
    sim::ManualCommand command;
    command.d_angle_deg = 2.0;
    for (auto _ : state) {
        simulation.step(command);
        benchmark::DoNotOptimize(simulation.state().tick);
    }
    // Shown with an SI prefix: "700n" is 700 ns of wall time per robot and tick.
    state.counters["per_robot_tick"] = benchmark::Counter(
        count, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_StepGrid(benchmark::State& state) {
    step_time(state, sim::NeighborSearch::grid, 1);
}
void BM_StepGrid2Threads(benchmark::State& state) {
    step_time(state, sim::NeighborSearch::grid, 2);
}
// Robots that pass through each other: the difference to BM_StepGrid is contact resolution.
void BM_StepGridNoContacts(benchmark::State& state) {
    step_time(state, sim::NeighborSearch::grid, 1, false);
}
void BM_StepGrid2ThreadsNoContacts(benchmark::State& state) {
    step_time(state, sim::NeighborSearch::grid, 2, false);
}
// The difference to BM_StepGrid is the link model: packets, loss, delays and relaying.
void BM_StepGridRadio(benchmark::State& state) {
    step_time(state, sim::NeighborSearch::grid, 1, true, true);
}
// Asking for more threads than the machine's cores: never slower than one (the pool holds at
// most the cores, and a swarm too small to split runs on the caller). range(1) is the count.
void BM_StepThreadsAsked(benchmark::State& state) {
    step_time(state, sim::NeighborSearch::grid, static_cast<int>(state.range(1)));
}
void BM_StepAllPairs(benchmark::State& state) {
    step_time(state, sim::NeighborSearch::all_pairs, 1);
}

}  // namespace

// The sizes of the performance goals: 1,000 to 1,000,000 robots, one and two threads, with and
// without contacts.
void swarm_sizes(benchmark::internal::Benchmark* b) {
    for (int count : {1000, 10000, 100000, 1000000})
        b->Arg(count);
    b->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_StepGrid)->Arg(100)->Apply(swarm_sizes);
BENCHMARK(BM_StepGrid2Threads)->Apply(swarm_sizes);
BENCHMARK(BM_StepGridNoContacts)->Apply(swarm_sizes);
BENCHMARK(BM_StepGrid2ThreadsNoContacts)->Apply(swarm_sizes);
BENCHMARK(BM_StepGridRadio)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepThreadsAsked)
    ->ArgsProduct({{10, 10000}, {1, 2, 4, 8}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepAllPairs)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
