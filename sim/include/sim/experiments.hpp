#pragma once
// The paper's experiments (section IV) and Couzin et al.'s collective states, as pure seeded
// computations: `swarmpilot lab` turns their results into CSV, SVG and tables.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/headless_run.hpp"

namespace sim {

// One route-piloted run of a scenario to its goal (Fig. 5 and Fig. 6).
struct ManoeuvreRun {
    std::uint64_t seed = 0;
    int failed_links = 0;
    RunReport report;
    double time_to_goal_s = 0;             // when reached
    double rooms_covered_m2 = 0;           // coverage inside `rooms` (Fig. 5)
    std::vector<std::vector<Vec2>> paths;  // per robot, every `sample_every` ticks
    std::vector<std::uint32_t> lost;       // robots the route pilot went on without
};

// Runs `scenario` with the route pilot and `failed_links` links cut (chosen from the seed),
// until every robot is in the goal or `max_ticks`; contacts explained (report.contact_records).
ManoeuvreRun run_manoeuvre(Scenario scenario, std::uint64_t seed, int failed_links,
                           std::uint64_t max_ticks, int sample_every,
                           const std::vector<Box>& rooms = {});

// Fig. 7: one robot (robot 0) of an open-field swarm, over time.
struct FuzzyTracePoint {
    double t = 0;         // s
    double mu = 0;        // robot 0's fuzzy weight
    double d_n = 0;       // m, its mean distance to the 4 nearest (missing: r_ZOA)
    double d_o = 0;       // m, its distance to the nearest obstacle point (r_ZOA when none)
    bool forced = false;  // the experimenter was driving it at this time
};

struct Fig7Result {
    std::vector<FuzzyTracePoint> trace;
    double mu_before = 0;  // mean mu over the 5 s before the first forcing
    double mu_during = 0;  // mean mu while forced away (second half of each forcing window)
};

// (a) Robot 0 is driven straight away from the swarm's centroid at twice its speed twice
// (at 20 s and at 60 s, for 4 s each), then released to rejoin.
Fig7Result fig7_separation(std::uint64_t seed);
// (b) Robot 0 is driven toward a square obstacle beside the swarm's path (from 15 s until it is
// within 0.4 m), then released.
Fig7Result fig7_obstacle(std::uint64_t seed);

// Couzin et al. (2002): N = 100, r_r = 1 m, field of view 270 degrees, 40 deg/s, 3 m/s,
// noise 0.05 rad, dt 0.1 s; zoo = r_r + d_ro, zoa = zoo + d_ra; orientation and attraction
// combined by `combination`: Couzin's printed form by default, the unit-terms reading or the
// paper's eq. 4 for comparison.
// Couzin's four collective states, told apart by polarization p and angular momentum m.
enum class CollectiveState { swarm, torus, dynamic_parallel, highly_parallel };

struct CouzinCell {
    double d_ro = 0, d_ra = 0;
    double polarization = 0;  // mean over the seeds of the mean after the transient
    double angular_momentum = 0;
    CollectiveState state = CollectiveState::swarm;
};

// Seeds first_seed .. first_seed + seeds - 1.
CouzinCell couzin_cell(double d_ro, double d_ra, int seeds, std::uint64_t ticks,
                       Combination combination = Combination::couzin_sums,
                       std::uint64_t first_seed = 1);

// Couzin et al. (2002)'s collective memory: d_ra fixed, d_ro raised from 0 to `d_ro_max` in steps
// of `step` and lowered back to 0, each step continuing from the state the previous one left (the
// same robots, the same clock: nothing restarts), `ticks_per_step` ticks a step; p and m are the
// means over the second half of each step, then over the seeds. rising is true on the way up,
// false on the way down (which begins after the top step).
struct HysteresisStep {
    double d_ro = 0;
    bool rising = true;
    double polarization = 0;
    double angular_momentum = 0;
    CollectiveState state = CollectiveState::swarm;
};

std::vector<HysteresisStep> couzin_hysteresis(double d_ra, double d_ro_max, double step, int seeds,
                                              std::uint64_t ticks_per_step, Combination combination,
                                              std::uint64_t first_seed = 1);

// p < 0.5: torus when m > 0.5, else swarm; p > 0.9: highly parallel; otherwise dynamic parallel.
CollectiveState collective_state(double polarization, double angular_momentum);
// "swarm", "torus", "dynamic parallel", "highly parallel".
const char* collective_state_name(CollectiveState state);

}  // namespace sim
