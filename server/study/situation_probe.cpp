#include "study/situation_probe.hpp"

#include <cmath>

#include "sim/metrics.hpp"

namespace server {

ProbeTruth probe_truth(std::span<const sim::RobotState> robots, const sim::Scenario& scenario,
                       std::uint64_t tick) {
    ProbeTruth truth;
    truth.tick = tick;
    truth.robots = static_cast<int>(robots.size());
    const double share = sim::largest_group_fraction(robots, scenario.swarm.zones);
    truth.cut_off = truth.robots - static_cast<int>(std::lround(share * truth.robots));
    truth.centre = sim::centroid(robots);
    truth.bounds = scenario.world.bounds;
    return truth;
}

std::vector<std::string> asked_by(const SituationProbe& probe) {
    std::vector<std::string> out;
    if (probe.cut_off)
        out.push_back("cut_off");
    if (probe.centre)
        out.push_back("centre");
    return out;
}

std::string probe_questionnaire(int index) {
    return "sa_probe_" + std::to_string(index + 1);
}

std::map<std::string, double> score_probe(int index, const SituationProbe& probe,
                                          const ProbeTruth& truth, const ProbeAnswer& answer) {
    const std::string name = probe_questionnaire(index);
    const auto refuse = [&](const std::string& item, const std::string& why) {
        throw StudyError(name + "." + item + ": " + why);
    };
    std::map<std::string, double> items = {{"tick", static_cast<double>(truth.tick)}};
    if (probe.cut_off) {
        if (!answer.cut_off)
            refuse("cut_off", "must be answered");
        const double n = *answer.cut_off;
        if (n != std::floor(n) || n < 0 || n > truth.robots)
            refuse("cut_off",
                   "must be a whole number of robots from 0 to " + std::to_string(truth.robots));
        items["cut_off"] = n;
        items["cut_off_truth"] = truth.cut_off;
        items["cut_off_error"] = std::abs(n - truth.cut_off);
    }
    if (probe.centre) {
        if (!answer.centre)
            refuse("centre", "must be answered (a point in the arena)");
        const sim::Vec2 c = *answer.centre;
        if (!c.allFinite() || !truth.bounds.contains(c))
            refuse("centre", "must be a point in the arena");
        items["centre_x"] = c.x();
        items["centre_y"] = c.y();
        items["centre_truth_x"] = truth.centre.x();
        items["centre_truth_y"] = truth.centre.y();
        items["centre_error_m"] = (c - truth.centre).norm();
    }
    return items;
}

}  // namespace server
