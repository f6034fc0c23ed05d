#include "sim/experiments.hpp"

#include <cmath>

#include "sim/metrics.hpp"
#include "sim/route_pilot.hpp"

namespace sim {
namespace {

// A 10-robot swarm heading north from the middle of a 300 m field (no wall within reach in the
// experiments' time), zones as in zigzag, no pilot.
Scenario fig7_field(std::uint64_t seed, bool with_obstacle) {
    Scenario s = parse_scenario(R"({"name": "fig7", "world": {"bounds": [0, 0, 300, 300]},
      "swarm": {"count": 10, "spawn": {"box": [146, 146, 154, 154]}, "heading_deg": 90,
                "speed": 0.5, "min_speed": 0.1, "max_speed": 2.0,
                "zones": {"zor": 1.0, "zoo": 2.0, "zoa": 6.0}}})");
    s.seed = seed;
    if (with_obstacle) {
        s.world.obstacles.push_back({{{141, 160}, {145, 160}, {145, 164}, {141, 164}}});
    }
    return s;
}

// Drives robot 0 by editing the state: heading `heading`, speed `speed`.
void drive_robot_zero(Simulation& simulation, double heading, double speed) {
    SimulationState state = simulation.state();
    state.robots[0].heading = wrap_angle(heading);
    state.robots[0].speed = speed;
    simulation.restore(state);
}

FuzzyTracePoint sample(const Simulation& simulation, bool forced) {
    const RobotDecision& d = simulation.decisions()[0];
    return {simulation.time(), d.mu, d.separation, d.obstacle_distance, forced};
}

double mean_mu(const std::vector<FuzzyTracePoint>& trace, double t0, double t1) {
    double sum = 0;
    int n = 0;
    for (const auto& p : trace) {
        if (p.t >= t0 && p.t < t1) {
            sum += p.mu;
            ++n;
        }
    }
    return n ? sum / n : 0.0;
}

double heading_of(const Vec2& v) {
    return std::atan2(v.y(), v.x());
}

}  // namespace

ManoeuvreRun run_manoeuvre(Scenario scenario, std::uint64_t seed, int failed_links,
                           std::uint64_t max_ticks, int sample_every,
                           const std::vector<Box>& rooms) {
    scenario.seed = seed;
    fail_links_from_seed(scenario, failed_links);
    SimulationOptions options;
    options.explain_contacts = true;
    Simulation simulation(scenario, options);
    RoutePilot pilot(scenario);
    CoverageMap coverage(scenario.world.bounds);
    ManoeuvreRun run;
    run.seed = seed;
    run.failed_links = failed_links;
    run.paths.resize(static_cast<std::size_t>(scenario.swarm.count));
    run.report = run_headless(simulation, {0, true, max_ticks}, &pilot, [&](const Simulation& s) {
        coverage.mark(s.robots());
        if (s.tick() % static_cast<std::uint64_t>(sample_every) != 0)
            return;
        for (std::size_t i = 0; i < s.robots().size(); ++i)
            run.paths[i].push_back(s.robots()[i].position);
    });
    for (std::size_t i = 0; i < simulation.robots().size(); ++i) {
        run.paths[i].push_back(simulation.robots()[i].position);
    }
    run.lost = pilot.lost();
    run.time_to_goal_s =
        run.report.goal_tick ? static_cast<double>(*run.report.goal_tick) * scenario.dt : 0;
    for (const Box& room : rooms)
        run.rooms_covered_m2 += coverage.covered_m2_in(room);
    return run;
}

Fig7Result fig7_separation(std::uint64_t seed) {
    Simulation simulation(fig7_field(seed, false));
    const double speed = simulation.scenario().swarm.speed;
    // 4 s at twice the speed takes it about 4 m out: past its neighbours, within the 6 m ZOA, so
    // that attraction can bring it back (6 s took it out of everyone's ZOA for good).
    const auto forced_at = [](double t) { return (t >= 20 && t < 24) || (t >= 60 && t < 64); };
    Fig7Result result;
    while (simulation.time() < 100.0) {
        const bool forced = forced_at(simulation.time());
        if (forced) {
            const Vec2 away = simulation.robots()[0].position - centroid(simulation.robots());
            drive_robot_zero(simulation, heading_of(away), 2.0 * speed);
        } else if (simulation.robots()[0].speed != speed) {
            drive_robot_zero(simulation, simulation.robots()[0].heading, speed);
        }
        simulation.step();
        result.trace.push_back(sample(simulation, forced));
    }
    result.mu_before = mean_mu(result.trace, 15, 20);
    result.mu_during = 0.5 * (mean_mu(result.trace, 22, 24) + mean_mu(result.trace, 62, 64));
    return result;
}

Fig7Result fig7_obstacle(std::uint64_t seed) {
    Simulation simulation(fig7_field(seed, true));
    const Vec2 obstacle_centre(143, 162);
    bool forcing = false, done = false;
    Fig7Result result;
    double near_sum = 0;
    int near_n = 0;
    while (simulation.time() < 60.0) {
        const double t = simulation.time();
        if (!done && t >= 15.0)
            forcing = true;
        if (forcing) {
            const auto wall =
                simulation.world().nearest_wall_point(simulation.robots()[0].position, 0.4);
            if (wall) {
                forcing = false;
                done = true;
            } else {
                drive_robot_zero(simulation,
                                 heading_of(obstacle_centre - simulation.robots()[0].position),
                                 simulation.scenario().swarm.speed);
            }
        }
        simulation.step();
        result.trace.push_back(sample(simulation, forcing));
        if (t >= 15.0 && result.trace.back().d_o < 1.0) {
            near_sum += result.trace.back().mu;
            ++near_n;
        }
    }
    result.mu_before = mean_mu(result.trace, 10, 15);
    result.mu_during = near_n ? near_sum / near_n : result.mu_before;
    return result;
}

CollectiveState collective_state(double p, double m) {
    if (p < 0.5)
        return m > 0.5 ? CollectiveState::torus : CollectiveState::swarm;
    return p > 0.9 ? CollectiveState::highly_parallel : CollectiveState::dynamic_parallel;
}

const char* collective_state_name(CollectiveState state) {
    switch (state) {
        case CollectiveState::swarm:
            return "swarm";
        case CollectiveState::torus:
            return "torus";
        case CollectiveState::dynamic_parallel:
            return "dynamic parallel";
        case CollectiveState::highly_parallel:
            return "highly parallel";
    }
    return "";
}

namespace {

// Couzin et al. (2002)'s setting (see couzin_cell) at d_ro, d_ra.
Scenario couzin_scenario(double d_ro, double d_ra, Combination combination) {
    Scenario s = parse_scenario(R"({"name": "couzin", "world": {"bounds": [0, 0, 6000, 6000]},
      "swarm": {"count": 100, "spawn": {"box": [2985, 2985, 3015, 3015]}, "heading_deg": "random",
                "speed": 3, "min_speed": 3, "max_speed": 3, "robot_radius": 0.05,
                "turn_rate_deg_s": 40, "fov_deg": 270, "noise_rad": 0.05, "combine": "couzin"},
      "fuzzy": {"mu_max": 0}, "sim": {"dt": 0.1}})");
    s.swarm.zones = {1.0, 1.0 + d_ro, 1.0 + d_ro + d_ra};
    s.swarm.combine = combination;
    return s;
}

}  // namespace

std::vector<HysteresisStep> couzin_hysteresis(double d_ra, double d_ro_max, double step, int seeds,
                                              std::uint64_t ticks_per_step, Combination combination,
                                              std::uint64_t first_seed) {
    std::vector<HysteresisStep> steps;
    const int top = static_cast<int>(std::floor(d_ro_max / step + 1e-9));
    for (int k = 0; k <= top; ++k)
        steps.push_back({k * step, true});
    for (int k = top - 1; k >= 0; --k)
        steps.push_back({k * step, false});
    for (int seed = 0; seed < seeds; ++seed) {
        Scenario s = couzin_scenario(0.0, d_ra, combination);
        s.seed = first_seed + static_cast<std::uint64_t>(seed);
        SimulationState state = Simulation(s).state();
        for (HysteresisStep& h : steps) {
            // A new zone of orientation is a new scenario; the robots carry on where they were.
            s.swarm.zones = couzin_scenario(h.d_ro, d_ra, combination).swarm.zones;
            Simulation simulation(s);
            simulation.restore(state);
            double p = 0, m = 0, samples = 0;
            for (std::uint64_t t = 0; t < ticks_per_step; ++t) {
                simulation.step();
                if (2 * t >= ticks_per_step) {
                    p += polarization(simulation.robots());
                    m += angular_momentum(simulation.robots());
                    ++samples;
                }
            }
            h.polarization += p / samples / seeds;
            h.angular_momentum += m / samples / seeds;
            state = simulation.state();
        }
    }
    for (HysteresisStep& h : steps)
        h.state = collective_state(h.polarization, h.angular_momentum);
    return steps;
}

CouzinCell couzin_cell(double d_ro, double d_ra, int seeds, std::uint64_t ticks,
                       Combination combination, std::uint64_t first_seed) {
    Scenario s = couzin_scenario(d_ro, d_ra, combination);
    CouzinCell cell{d_ro, d_ra, 0, 0, CollectiveState::swarm};
    for (int k = 0; k < seeds; ++k) {
        s.seed = first_seed + static_cast<std::uint64_t>(k);
        Simulation simulation(s);
        const RunReport report = run_headless(simulation, {ticks, false, 0});
        cell.polarization += report.polarization / seeds;
        cell.angular_momentum += report.angular_momentum / seeds;
    }
    cell.state = collective_state(cell.polarization, cell.angular_momentum);
    return cell;
}

}  // namespace sim
