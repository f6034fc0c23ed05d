#pragma once
// The metrics of a run (ARCHITECTURE.md section 3), measured tick by tick from a simulation that
// someone else steps: run_headless() drives one with a pilot, a recorded session's measures
// (review/session_measures.hpp) drive one with the replay, and both report the same numbers for
// the same ticks. Show it the simulation at tick 0 and after every step, in order.
#include <cstdint>
#include <optional>
#include <vector>

#include "sim/contact_causes.hpp"
#include "sim/metrics.hpp"
#include "sim/simulation.hpp"

namespace sim {

struct RunReport;

class RunMeter {
public:
    // `every_tick_groups`: measure the largest group at every tick (least_group_fraction,
    // mean_group_fraction), a search over the swarm each tick; else only at the end, in report().
    explicit RunMeter(const Scenario& scenario, bool every_tick_groups = false);

    void observe(const Simulation& simulation);
    // The report at the simulation's current tick (the last one observed).
    RunReport report(const Simulation& simulation) const;

    // The first tick with every robot in the goal box, on or before the last tick on which
    // reaching it counts (the scenario's goal.time_limit_s); nullopt until then, or without a goal.
    std::optional<std::uint64_t> goal_tick() const { return goal_tick_; }
    // The last tick on which reaching the goal still counts (max of uint64 without a time limit).
    std::uint64_t last_goal_tick() const { return last_goal_tick_; }

    // Beyond RunReport, for a trial's measures: the largest group's share (least and mean over
    // the observed ticks), the length of the centroid's path (m), and the seconds during which
    // at least one robot's link was down (a step counts dt). The group figures are 0 without
    // every_tick_groups.
    double least_group_fraction() const { return least_group_; }
    double mean_group_fraction() const;
    double centroid_path_m() const { return centroid_path_m_; }
    double links_down_s() const { return links_down_s_; }
    // s during which the radio (control.link) lost packets on average (PacketLoss::mean() > 0).
    double under_loss_s() const { return under_loss_s_; }

private:
    const Scenario& scenario_;
    bool every_tick_groups_;
    std::vector<Vec2> route_;
    CoverageMap coverage_;
    ContactLog contact_log_;
    std::vector<std::pair<double, double>> order_;  // (p, m) per tick
    double mu_sum_ = 0, deviation_sum_ = 0;
    std::uint64_t samples_ = 0;
    std::uint64_t last_goal_tick_;
    std::optional<std::uint64_t> goal_tick_;
    double least_group_ = 0, group_sum_ = 0;
    std::uint64_t group_samples_ = 0;
    std::optional<Vec2> last_centroid_;
    double centroid_path_m_ = 0;
    double links_down_s_ = 0;
    double under_loss_s_ = 0;
};

}  // namespace sim
