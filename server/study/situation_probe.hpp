#pragma once
// Situation-awareness probes (studies/README.md): what a frozen trial's state says the answers
// should be, and how a participant's answers are scored against it. A probe's answers are stored
// as the questionnaire "sa_probe_N" (N from 1) of the trial, item by item, truth and error beside
// each answer, so the export needs no replay to read them.
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "study/study_protocol.hpp"

namespace server {

// The state a probe is scored against: the tick the trial froze at.
struct ProbeTruth {
    std::uint64_t tick = 0;
    int robots = 0;
    int cut_off = 0;         // robots outside the largest group (sim/metrics.hpp's measure)
    sim::Vec2 centre{0, 0};  // m, the mean position of every robot
    sim::Box bounds;         // m, the arena: where a click may fall
};

ProbeTruth probe_truth(std::span<const sim::RobotState> robots, const sim::Scenario& scenario,
                       std::uint64_t tick);

// What the participant answered; an item the probe asks is required.
struct ProbeAnswer {
    std::optional<double> cut_off;    // robots, a whole number from 0 to the swarm's size
    std::optional<sim::Vec2> centre;  // m, inside the arena
};

// What `probe` asks, as the event `probe` says it: "cut_off", "centre" or both, in that order.
std::vector<std::string> asked_by(const SituationProbe& probe);

// "sa_probe_1" for the first probe (`index` 0).
std::string probe_questionnaire(int index);

// The items stored: tick; cut_off, cut_off_truth, cut_off_error (|answer - truth|, robots);
// centre_x, centre_y, centre_truth_x, centre_truth_y, centre_error_m (the distance, m), for what
// the probe asks. Throws StudyError naming the item ("sa_probe_1.cut_off: must be answered").
std::map<std::string, double> score_probe(int index, const SituationProbe& probe,
                                          const ProbeTruth& truth, const ProbeAnswer& answer);

}  // namespace server
