#pragma once
// The group an operator steers: the largest set of robots linked to one another, two robots being
// linked when they are closer than a link distance (chains included). The console's "largest
// group" figure counts the same set with the link distance r_ZOA at the mean zone scale; a pilot
// that steers this group's centroid and heading is never pulled toward the middle of a split
// swarm, where no robot is.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "sim/geometry.hpp"

namespace sim {

struct MainGroup {
    std::vector<std::uint32_t> members;  // robot indices, ascending; empty without robots
    Vec2 centroid = Vec2::Zero();        // m, of the members
    Vec2 mean_direction = Vec2::Zero();  // unit mean of the members' headings, zero if they cancel
    double radius_m = 0;                 // m, the farthest member from the centroid

    std::size_t size() const { return members.size(); }
    bool contains(std::uint32_t robot) const;
};

// `positions` (m) and `headings` (rad) by robot index, the same length; `link_m` > 0. Of groups
// of equal size the one whose centroid is nearest `prefer` wins (the group steered before, so
// that a tie does not make the pilot jump), else the one with the lowest robot index.
MainGroup main_group(std::span<const Vec2> positions, std::span<const double> headings,
                     double link_m, std::optional<Vec2> prefer = std::nullopt);

}  // namespace sim
