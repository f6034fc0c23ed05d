#include "sim/main_group.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/neighbor_grid.hpp"
#include "union_find.hpp"

namespace sim {
namespace {

// Each robot's component root, robots closer than link_m being linked.
std::vector<std::uint32_t> component_roots(std::span<const Vec2> positions, double link_m,
                                           UnionFind& groups) {
    Box bounds = bounding_box(positions);
    bounds.x1 = std::max(bounds.x1, bounds.x0 + link_m);
    bounds.y1 = std::max(bounds.y1, bounds.y0 + link_m);
    NeighborGrid grid;
    grid.rebuild(positions, bounds, link_m);
    const double link2 = link_m * link_m;
    for (std::uint32_t i = 0; i < positions.size(); ++i) {
        grid.for_each_candidate(positions[i], [&](std::uint32_t j) {
            if (j > i && (positions[j] - positions[i]).squaredNorm() < link2)
                groups.unite(i, j);
        });
    }
    std::vector<std::uint32_t> roots(positions.size());
    for (std::uint32_t i = 0; i < positions.size(); ++i)
        roots[i] = groups.find(i);
    return roots;
}

Vec2 centroid_of(std::span<const Vec2> positions, std::span<const std::uint32_t> members) {
    Vec2 sum = Vec2::Zero();
    for (std::uint32_t i : members)
        sum += positions[i];
    return sum / static_cast<double>(members.size());
}

}  // namespace

bool MainGroup::contains(std::uint32_t robot) const {
    return std::binary_search(members.begin(), members.end(), robot);
}

MainGroup main_group(std::span<const Vec2> positions, std::span<const double> headings,
                     double link_m, std::optional<Vec2> prefer) {
    MainGroup group;
    if (positions.empty())
        return group;
    UnionFind groups(positions.size());
    const std::vector<std::uint32_t> roots = component_roots(positions, link_m, groups);
    // Candidates in order of their lowest member, so that the first of equals is the lowest.
    std::uint32_t best = roots[0];
    double best_distance = std::numeric_limits<double>::infinity();
    std::vector<std::uint8_t> seen(positions.size(), 0);
    for (std::uint32_t i = 0; i < positions.size(); ++i) {
        const std::uint32_t root = roots[i];
        if (seen[root])
            continue;
        seen[root] = 1;
        std::vector<std::uint32_t> members;
        for (std::uint32_t j = i; j < positions.size(); ++j) {
            if (roots[j] == root)
                members.push_back(j);
        }
        const double distance = prefer ? (centroid_of(positions, members) - *prefer).norm() : 0.0;
        const std::uint32_t size = groups.size_of(root), best_size = groups.size_of(best);
        if (size > best_size || (size == best_size && distance < best_distance)) {
            best = root;
            best_distance = distance;
        }
    }
    for (std::uint32_t i = 0; i < positions.size(); ++i) {
        if (roots[i] == best)
            group.members.push_back(i);
    }
    group.centroid = centroid_of(positions, group.members);
    Vec2 heading_sum = Vec2::Zero();
    for (std::uint32_t i : group.members) {
        heading_sum += unit_from_heading(headings[i]);
        group.radius_m = std::max(group.radius_m, (positions[i] - group.centroid).norm());
    }
    const double n = heading_sum.norm();
    group.mean_direction = n > 1e-12 ? Vec2(heading_sum / n) : Vec2::Zero();
    return group;
}

}  // namespace sim
