#pragma once
// 2-D geometry shared by the simulation. Units: metres and radians.
#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

namespace sim {

using Vec2 = Eigen::Vector2d;

// An axis-aligned rectangle [x0, x1] x [y0, y1] in metres.
struct Box {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool contains(const Vec2& p) const {
        return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1;
    }
    double width() const { return x1 - x0; }
    double height() const { return y1 - y0; }
};

// A wall: the straight segment from a to b.
struct Segment {
    Vec2 a;
    Vec2 b;
};

inline double deg_to_rad(double deg) {
    return deg * (std::numbers::pi / 180.0);
}
inline double rad_to_deg(double rad) {
    return rad * (180.0 / std::numbers::pi);
}

// z-component of the 2-D cross product: > 0 when b is counter-clockwise of a.
inline double cross(const Vec2& a, const Vec2& b) {
    return a.x() * b.y() - a.y() * b.x();
}

// The angle in (-pi, pi] equal to `angle` modulo 2 pi.
double wrap_angle(double angle);

// The signed angle (radians, counter-clockwise positive) that turns direction `from` onto
// direction `to`; 0 when either is the zero vector.
double signed_angle(const Vec2& from, const Vec2& to);

// The unit vector at `heading` radians from the +x axis.
inline Vec2 unit_from_heading(double heading) {
    return {std::cos(heading), std::sin(heading)};
}

// The smallest box holding every point (a zero box at the origin when there are none).
Box bounding_box(std::span<const Vec2> points);

// The point of segment `s` closest to `p`.
Vec2 closest_point_on_segment(const Segment& s, const Vec2& p);

// The distance from `p` to the polyline through `points` (the distance to the single point when
// there is one, infinity when there is none).
double distance_to_polyline(const std::vector<Vec2>& points, const Vec2& p);

// How far along the polyline through `points` (m from its first point) lies the point of the
// polyline nearest `p`; the earliest such point on a tie; 0 with fewer than two points.
double progress_along_polyline(const std::vector<Vec2>& points, const Vec2& p);

}  // namespace sim
