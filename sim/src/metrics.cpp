#include "sim/metrics.hpp"

#include <algorithm>

#include "union_find.hpp"

namespace sim {

Vec2 centroid(std::span<const RobotState> robots) {
    Vec2 sum = Vec2::Zero();
    for (const RobotState& r : robots)
        sum += r.position;
    return robots.empty() ? sum : Vec2(sum / static_cast<double>(robots.size()));
}

Vec2 mean_direction(std::span<const RobotState> robots) {
    Vec2 sum = Vec2::Zero();
    for (const RobotState& r : robots)
        sum += unit_from_heading(r.heading);
    const double n = sum.norm();
    return n > 1e-12 ? Vec2(sum / n) : Vec2::Zero();
}

double polarization(std::span<const RobotState> robots) {
    if (robots.empty())
        return 0.0;
    Vec2 sum = Vec2::Zero();
    for (const RobotState& r : robots)
        sum += unit_from_heading(r.heading);
    return sum.norm() / static_cast<double>(robots.size());
}

double angular_momentum(std::span<const RobotState> robots) {
    if (robots.empty())
        return 0.0;
    const Vec2 c = centroid(robots);
    double sum = 0.0;
    for (const RobotState& r : robots) {
        const Vec2 offset = r.position - c;
        const double d = offset.norm();
        if (d > 0.0)
            sum += cross(offset / d, unit_from_heading(r.heading));
    }
    return std::abs(sum) / static_cast<double>(robots.size());
}

double largest_group_fraction(std::span<const RobotState> robots, const ZoneRadii& zones) {
    if (robots.empty())
        return 0.0;
    std::vector<Vec2> positions;
    std::vector<double> zoa;
    positions.reserve(robots.size());
    zoa.reserve(robots.size());
    double cell = 0.0;
    for (const RobotState& r : robots) {
        positions.push_back(r.position);
        zoa.push_back(zones.zoa * r.zone_scale);
        cell = std::max(cell, zoa.back());
    }
    Box bounds = bounding_box(positions);
    bounds.x1 = std::max(bounds.x1, bounds.x0 + cell);
    bounds.y1 = std::max(bounds.y1, bounds.y0 + cell);
    NeighborGrid grid;
    grid.rebuild(positions, bounds, cell);
    UnionFind groups(robots.size());
    // Linked when either lies within the other's r_ZOA: closer than the larger of the two, a
    // relation of the pair, so each pair is looked at once (j > i).
    for (std::uint32_t i = 0; i < robots.size(); ++i) {
        const Vec2 p = positions[i];
        grid.for_each_candidate(p, [&](std::uint32_t j) {
            if (j <= i)
                return;
            const double reach = std::max(zoa[i], zoa[j]);
            if ((positions[j] - p).squaredNorm() < reach * reach)
                groups.unite(i, j);
        });
    }
    return static_cast<double>(groups.largest()) / static_cast<double>(robots.size());
}

CoverageMap::CoverageMap(const Box& bounds, double cell_m)
    : bounds_(bounds),
      cell_(cell_m),
      nx_(std::max(1, static_cast<int>(std::ceil(bounds.width() / cell_m)))),
      ny_(std::max(1, static_cast<int>(std::ceil(bounds.height() / cell_m)))),
      visited_(static_cast<std::size_t>(nx_) * ny_, 0) {}

void CoverageMap::mark(std::span<const RobotState> robots) {
    for (const RobotState& r : robots) {
        const int x =
            std::clamp(static_cast<int>((r.position.x() - bounds_.x0) / cell_), 0, nx_ - 1);
        const int y =
            std::clamp(static_cast<int>((r.position.y() - bounds_.y0) / cell_), 0, ny_ - 1);
        std::uint8_t& v = visited_[static_cast<std::size_t>(y) * nx_ + x];
        covered_ += v == 0;
        v = 1;
    }
}

}  // namespace sim

namespace sim {

double CoverageMap::covered_m2_in(const Box& region) const {
    std::uint64_t cells = 0;
    for (int y = 0; y < ny_; ++y) {
        for (int x = 0; x < nx_; ++x) {
            const Vec2 centre(bounds_.x0 + (x + 0.5) * cell_, bounds_.y0 + (y + 0.5) * cell_);
            cells += visited_[static_cast<std::size_t>(y) * nx_ + x] && region.contains(centre);
        }
    }
    return static_cast<double>(cells) * cell_ * cell_;
}

}  // namespace sim
