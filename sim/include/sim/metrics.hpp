#pragma once
// Group measures of ARCHITECTURE.md section 3 and Couzin et al. (2002).
#include <cstdint>
#include <span>
#include <vector>

#include "sim/simulation.hpp"

namespace sim {

Vec2 centroid(std::span<const RobotState> robots);

// Mean heading as a unit vector (zero when the headings cancel).
Vec2 mean_direction(std::span<const RobotState> robots);

// p = |sum v_i| / N for the unit directions v_i: 1 when all move alike, ~0 when disordered.
double polarization(std::span<const RobotState> robots);

// m = |sum r_ic x v_i| / N, r_ic the unit vector from the centroid to robot i: ~1 in a torus.
double angular_momentum(std::span<const RobotState> robots);

// The share of robots in the largest group, robots i and j being linked when either lies within
// the other's current r_ZOA (connected components, union-find). 1 means one cohesive swarm.
double largest_group_fraction(std::span<const RobotState> robots, const ZoneRadii& zones);

// The area of free space visited: the world cut into square cells of `cell_m`, a cell counted
// once a robot's centre has been in it.
class CoverageMap {
public:
    explicit CoverageMap(const Box& bounds, double cell_m = 0.5);
    void mark(std::span<const RobotState> robots);
    double covered_m2() const { return static_cast<double>(covered_) * cell_ * cell_; }
    // The covered area of the cells whose centres lie in `region`.
    double covered_m2_in(const Box& region) const;

private:
    Box bounds_;
    double cell_;
    int nx_, ny_;
    std::vector<std::uint8_t> visited_;
    std::uint64_t covered_ = 0;
};

}  // namespace sim
