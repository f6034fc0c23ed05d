#include "sim/run_meter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/headless_run.hpp"

namespace sim {
namespace {

std::uint64_t last_tick_for_goal(const Scenario& scenario) {
    if (!scenario.goal_time_limit_s)
        return std::numeric_limits<std::uint64_t>::max();
    return static_cast<std::uint64_t>(std::floor(*scenario.goal_time_limit_s / scenario.dt + 1e-9));
}

}  // namespace

RunMeter::RunMeter(const Scenario& scenario, bool every_tick_groups)
    : scenario_(scenario),
      every_tick_groups_(every_tick_groups),
      coverage_(scenario.world.bounds),
      last_goal_tick_(last_tick_for_goal(scenario)) {
    for (const Waypoint& w : scenario.route)
        route_.push_back(w.position);
}

void RunMeter::observe(const Simulation& simulation) {
    if (simulation.explains_contacts())
        contact_log_.observe(simulation);
    const auto robots = simulation.robots();
    const bool stepped = samples_ > 0;  // tick 0 has decided nothing and reached nothing yet
    if (stepped) {
        for (const RobotDecision& d : simulation.decisions())
            mu_sum_ += d.mu;
        const bool any_down = std::any_of(robots.begin(), robots.end(),
                                          [](const RobotState& r) { return !r.link_up; });
        links_down_s_ += any_down ? scenario_.dt : 0.0;
        const RadioLink* radio = simulation.radio();
        under_loss_s_ += radio && radio->conditions().loss.mean() > 0 ? scenario_.dt : 0.0;
    }
    coverage_.mark(robots);
    order_.emplace_back(polarization(robots), angular_momentum(robots));
    const Vec2 middle = centroid(robots);
    if (!route_.empty())
        deviation_sum_ += distance_to_polyline(route_, middle);
    if (last_centroid_)
        centroid_path_m_ += (middle - *last_centroid_).norm();
    last_centroid_ = middle;
    if (every_tick_groups_) {
        const double share = largest_group_fraction(robots, scenario_.swarm.zones);
        least_group_ = group_samples_ == 0 ? share : std::min(least_group_, share);
        group_sum_ += share;
        ++group_samples_;
    }
    ++samples_;
    if (stepped && !goal_tick_ && scenario_.goal && simulation.tick() <= last_goal_tick_ &&
        robots_in_box(simulation, *scenario_.goal) == scenario_.swarm.count)
        goal_tick_ = simulation.tick();
}

double RunMeter::mean_group_fraction() const {
    return group_samples_ ? group_sum_ / static_cast<double>(group_samples_) : 0.0;
}

RunReport RunMeter::report(const Simulation& simulation) const {
    const int n = scenario_.swarm.count;
    RunReport report;
    report.ticks = simulation.tick();
    report.sim_time = simulation.time();
    report.robots = n;
    report.goal_tick = goal_tick_;
    report.goal_reached = goal_tick_.has_value();
    report.robots_in_goal = scenario_.goal ? robots_in_box(simulation, *scenario_.goal) : 0;
    report.wall_contacts = simulation.contacts().wall;
    report.robot_contacts = simulation.contacts().robot;
    if (!order_.empty()) {
        const std::size_t first = order_.size() - std::max<std::size_t>(1, order_.size() / 4);
        for (std::size_t k = first; k < order_.size(); ++k) {
            report.polarization += order_[k].first;
            report.angular_momentum += order_[k].second;
        }
        report.polarization /= static_cast<double>(order_.size() - first);
        report.angular_momentum /= static_cast<double>(order_.size() - first);
    }
    const double steps = samples_ > 0 ? static_cast<double>(samples_ - 1) : 0.0;
    report.mean_mu = steps > 0 ? mu_sum_ / (steps * n) : 0.0;
    report.largest_group_fraction =
        largest_group_fraction(simulation.robots(), scenario_.swarm.zones);
    report.coverage_m2 = coverage_.covered_m2();
    report.path_deviation_m =
        route_.empty() || samples_ == 0 ? 0.0 : deviation_sum_ / static_cast<double>(samples_);
    report.state_hash = simulation.state_hash();
    report.contacts_explained = simulation.explains_contacts();
    report.contact_records = contact_log_.records();
    report.contacts_by_cause = contact_log_.by_cause();
    return report;
}

}  // namespace sim
