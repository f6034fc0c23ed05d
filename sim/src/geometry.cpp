#include "sim/geometry.hpp"

#include <algorithm>
#include <limits>

namespace sim {

double wrap_angle(double angle) {
    angle = std::remainder(angle, 2.0 * std::numbers::pi);  // [-pi, pi]
    return angle <= -std::numbers::pi ? angle + 2.0 * std::numbers::pi : angle;
}

double signed_angle(const Vec2& from, const Vec2& to) {
    const double c = cross(from, to);
    const double d = from.dot(to);
    if (c == 0.0 && d == 0.0) {
        return 0.0;
    }
    return std::atan2(c, d);
}

Box bounding_box(std::span<const Vec2> points) {
    if (points.empty())
        return {};
    Box box{points[0].x(), points[0].y(), points[0].x(), points[0].y()};
    for (const Vec2& p : points) {
        box = {std::min(box.x0, p.x()), std::min(box.y0, p.y()), std::max(box.x1, p.x()),
               std::max(box.y1, p.y())};
    }
    return box;
}

Vec2 closest_point_on_segment(const Segment& s, const Vec2& p) {
    const Vec2 ab = s.b - s.a;
    const double length2 = ab.squaredNorm();
    if (length2 == 0.0) {
        return s.a;
    }
    const double t = std::clamp((p - s.a).dot(ab) / length2, 0.0, 1.0);
    return s.a + t * ab;
}

double distance_to_polyline(const std::vector<Vec2>& points, const Vec2& p) {
    if (points.size() == 1) {
        return (points.front() - p).norm();
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < points.size(); ++k) {
        best = std::min(best, (closest_point_on_segment({points[k - 1], points[k]}, p) - p).norm());
    }
    return best;
}

double progress_along_polyline(const std::vector<Vec2>& points, const Vec2& p) {
    double best = std::numeric_limits<double>::infinity(), progress = 0.0, walked = 0.0;
    for (std::size_t k = 1; k < points.size(); ++k) {
        const Vec2 nearest = closest_point_on_segment({points[k - 1], points[k]}, p);
        const double d = (nearest - p).norm();
        if (d < best) {
            best = d;
            progress = walked + (nearest - points[k - 1]).norm();
        }
        walked += (points[k] - points[k - 1]).norm();
    }
    return progress;
}

}  // namespace sim
