#pragma once
// The fuzzy controller of the paper's section III-B (ARCHITECTURE.md section 2): from a robot's
// normalised distance to the nearest obstacle and its normalised separation from the swarm, the
// integrity of the swarm, and from that mu, the weight of the operator's d_angle in eq. 10.
//
// Mamdani inference: a rule's conditions are joined by min (AND), implication is min,
// aggregation max, and the output is the centroid of the aggregated set over [0, 1], computed
// exactly from its breakpoints (no sampling).
#include <optional>
#include <string>
#include <vector>

namespace sim {

// A triangular membership function on [0, 1]: left foot a, peak b, right foot c, a <= b <= c.
// a == b is a left shoulder (membership 1 at a), b == c a right shoulder.
struct Triangle {
    double a = 0, b = 0, c = 0;
    double membership(double x) const;
};

struct FuzzyTerm {
    std::string name;
    Triangle shape;
};

// IF distance IS d AND separation IS s THEN integrity IS out. A rule may leave out one input.
struct FuzzyRule {
    std::optional<int> distance;    // index into FuzzyDef::distance
    std::optional<int> separation;  // index into FuzzyDef::separation
    int integrity = 0;              // index into FuzzyDef::integrity
};

struct FuzzyDef {
    std::vector<FuzzyTerm> distance;    // input: distance to the nearest obstacle / r_ZOA, 0..1
    std::vector<FuzzyTerm> separation;  // input: mean distance to 4 nearest / r_ZOA, 0..1
    std::vector<FuzzyTerm> integrity;   // output: 0 (manual control off) .. 1 (fully on)
    std::vector<FuzzyRule> rules;
    double mu_max = 1.0;  // mu = mu_max * integrity; 0 is the pure swarm model
};

// The shipped rule base; sim/scenarios/README.md says why each breakpoint is where it is.
FuzzyDef default_fuzzy();

// Why a FuzzyDef is unusable ("" when it is fine): a foot outside [0, 1], unordered feet, a rule
// naming no input, or an input pair at which no rule fires.
std::string validate_fuzzy(const FuzzyDef& def);

// What one evaluation saw, for tests and for tuning.
struct FuzzyTrace {
    std::vector<double> rule_strength;  // per rule, after AND
    std::vector<double> term_strength;  // per integrity term, after max over its rules
    double integrity = 0;
};

class FuzzyController {
public:
    explicit FuzzyController(FuzzyDef def);

    // Both inputs are clamped to [0, 1]. Returns the centroid of the aggregated output; 0 when no
    // rule fires (a validated rule base always fires).
    double integrity(double distance, double separation, FuzzyTrace* trace = nullptr) const;
    double mu(double distance, double separation) const {
        return def_.mu_max * integrity(distance, separation);
    }

private:
    FuzzyDef def_;
};

}  // namespace sim
