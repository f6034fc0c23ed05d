#include "sim/headless_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/metrics.hpp"

namespace sim {

SwarmView view_of(const Simulation& simulation) {
    const auto robots = simulation.robots();
    SwarmView view;
    view.tick = simulation.tick();
    view.time = simulation.time();
    view.picture_tick = view.tick;
    view.positions.reserve(robots.size());
    view.headings.reserve(robots.size());
    for (const RobotState& r : robots) {
        view.positions.push_back(r.position);
        view.headings.push_back(r.heading);
    }
    return view;
}

int robots_in_box(const Simulation& simulation, const Box& box) {
    int inside = 0;
    for (const RobotState& r : simulation.robots())
        inside += box.contains(r.position);
    return inside;
}

SwarmView OperatorPicture::next(const Simulation& simulation) {
    SwarmView now = view_of(simulation);
    const RadioLink* radio = simulation.radio();
    if (!radio)
        return now;
    recent_.push_back(now);
    const std::uint64_t seen = radio->seen_tick(now.tick);
    while (recent_.front().tick < seen)
        recent_.pop_front();
    SwarmView picture = recent_.front();
    picture.tick = now.tick;
    picture.time = now.time;
    return picture;
}

RunReport run_headless(Simulation& simulation, const RunLimits& limits, Pilot* pilot,
                       const TickObserver& observer) {
    const Scenario& scenario = simulation.scenario();
    const int n = scenario.swarm.count;
    std::vector<Vec2> route;
    for (const Waypoint& w : scenario.route)
        route.push_back(w.position);
    CoverageMap coverage(scenario.world.bounds);
    std::vector<std::pair<double, double>> order;  // (p, m) per tick
    double mu_sum = 0, deviation_sum = 0;
    std::uint64_t samples = 0;
    RunReport report;

    ContactLog contact_log;
    auto measure = [&] {
        if (simulation.explains_contacts())
            contact_log.observe(simulation);
        const auto robots = simulation.robots();
        coverage.mark(robots);
        order.emplace_back(polarization(robots), angular_momentum(robots));
        if (!route.empty())
            deviation_sum += distance_to_polyline(route, centroid(robots));
        ++samples;
        if (observer)
            observer(simulation);
    };
    // The last tick on which reaching the goal still counts (the scenario's time limit).
    const std::uint64_t last_goal_tick =
        scenario.goal_time_limit_s ? static_cast<std::uint64_t>(std::floor(
                                         *scenario.goal_time_limit_s / scenario.dt + 1e-9))
                                   : std::numeric_limits<std::uint64_t>::max();
    auto goal_now = [&] {
        return scenario.goal && simulation.tick() <= last_goal_tick &&
               robots_in_box(simulation, *scenario.goal) == n;
    };

    measure();
    const std::uint64_t end =
        limits.until_goal ? std::min(limits.max_ticks, last_goal_tick) : limits.ticks;
    std::optional<ManualCommand> command;
    OperatorPicture picture;
    while (simulation.tick() < end && !(limits.until_goal && report.goal_tick)) {
        if (pilot)
            command = pilot->command(picture.next(simulation));
        simulation.step(command.value_or(ManualCommand{}));
        for (const RobotDecision& d : simulation.decisions())
            mu_sum += d.mu;
        measure();
        if (!report.goal_tick && goal_now())
            report.goal_tick = simulation.tick();
    }

    report.ticks = simulation.tick();
    report.sim_time = simulation.time();
    report.robots = n;
    report.goal_reached = report.goal_tick.has_value();
    report.robots_in_goal = scenario.goal ? robots_in_box(simulation, *scenario.goal) : 0;
    report.wall_contacts = simulation.contacts().wall;
    report.robot_contacts = simulation.contacts().robot;
    const std::size_t first = order.size() - std::max<std::size_t>(1, order.size() / 4);
    for (std::size_t k = first; k < order.size(); ++k) {
        report.polarization += order[k].first;
        report.angular_momentum += order[k].second;
    }
    report.polarization /= static_cast<double>(order.size() - first);
    report.angular_momentum /= static_cast<double>(order.size() - first);
    const double steps = static_cast<double>(samples - 1);
    report.mean_mu = steps > 0 ? mu_sum / (steps * n) : 0.0;
    report.largest_group_fraction =
        largest_group_fraction(simulation.robots(), scenario.swarm.zones);
    report.coverage_m2 = coverage.covered_m2();
    report.path_deviation_m = route.empty() ? 0.0 : deviation_sum / static_cast<double>(samples);
    report.state_hash = simulation.state_hash();
    report.contacts_explained = simulation.explains_contacts();
    report.contact_records = contact_log.records();
    report.contacts_by_cause = contact_log.by_cause();
    return report;
}

}  // namespace sim
