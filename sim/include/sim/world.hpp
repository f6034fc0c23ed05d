#pragma once
// The static world: bounds, walls and obstacles, all reduced to wall segments that robots (discs)
// can neither cross nor overlap. Queries go through a uniform grid over the segments, so their
// cost depends on the local clutter, not on the size of the world.
#include <cstdint>
#include <optional>
#include <vector>

#include "sim/geometry.hpp"

namespace sim {

// An obstacle as the closed polygon through `points` (a box is stored as its four corners).
struct Polygon {
    std::vector<Vec2> points;
};

struct WorldDef {
    Box bounds;                      // the outer walls
    std::vector<Segment> walls;      // free-standing walls
    std::vector<Polygon> obstacles;  // closed obstacles (their edges become walls)
};

// The outcome of moving a disc through the world for one tick.
struct Motion {
    Vec2 end;               // where the disc's centre ends
    bool touching = false;  // the disc was stopped by, or ends touching, a wall
};

class World {
public:
    // `cell_size_m` (> 0): the side of the grid cells over the segments. About the largest query
    // radius is a good choice; 0 picks one from the world's size.
    explicit World(WorldDef def, double cell_size_m = 0.0);

    const std::vector<Segment>& segments() const { return segments_; }

    // The point on any wall nearest to `p` if it lies strictly within `radius` of p.
    std::optional<Vec2> nearest_wall_point(const Vec2& p, double radius) const;

    // Moves a disc of `radius` from `from` by `delta`, stopping at walls and sliding along them.
    // Whatever the length of `delta`, the centre never crosses a wall and ends at least `radius`
    // from every wall (to within 1e-9 m) when it started so.
    Motion move_disc(const Vec2& from, const Vec2& delta, double radius) const;

    // Whether a disc of `radius` at `p` touches a wall, as Motion::touching says after a move.
    bool touches_wall(const Vec2& p, double radius) const;

    // Whether the straight line from `a` to `b` crosses a wall (touching an end counts): what
    // shadows a radio link.
    bool blocks_sight(const Vec2& a, const Vec2& b) const;

    // True when a disc of `radius` at `p` lies inside the bounds, overlaps no wall and is not
    // inside an obstacle.
    bool is_free(const Vec2& p, double radius) const;

private:
    template <class Visit>
    void for_each_segment_near(const Vec2& lo, const Vec2& hi, Visit&& visit) const;
    int cell_x(double x) const;
    int cell_y(double y) const;

    WorldDef def_;
    std::vector<Segment> segments_;
    double cell_ = 1.0;
    int nx_ = 1, ny_ = 1;
    std::vector<std::uint32_t> cell_start_;  // CSR: segments of cell c are
    std::vector<std::uint32_t> cell_items_;  // cell_items_[cell_start_[c] .. cell_start_[c+1])
};

}  // namespace sim
