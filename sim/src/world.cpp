#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sim {
namespace {

constexpr double kSkin = 1e-9;  // m: how far a stopped disc is kept off the wall it hit
constexpr int kMaxSlides = 4;   // hits resolved in one move; later motion is dropped

std::vector<Segment> collect_segments(const WorldDef& def) {
    const Box& b = def.bounds;
    std::vector<Segment> out = {{{b.x0, b.y0}, {b.x1, b.y0}},
                                {{b.x1, b.y0}, {b.x1, b.y1}},
                                {{b.x1, b.y1}, {b.x0, b.y1}},
                                {{b.x0, b.y1}, {b.x0, b.y0}}};
    out.insert(out.end(), def.walls.begin(), def.walls.end());
    for (const Polygon& polygon : def.obstacles) {
        const auto& p = polygon.points;
        for (std::size_t k = 0; k < p.size(); ++k) {
            out.push_back({p[k], p[(k + 1) % p.size()]});
        }
    }
    return out;
}

struct Hit {
    double t = std::numeric_limits<double>::infinity();  // fraction of the motion
    Vec2 normal = Vec2::Zero();                          // away from the wall
};

// Earliest contact of the centre p + t d (t in [0, 1]) with the disc of `radius` around c.
void cast_against_point(const Vec2& p, const Vec2& d, const Vec2& c, double radius, Hit& hit) {
    const Vec2 m = p - c;
    const double b = m.dot(d);
    if (b >= 0.0) {
        return;  // not approaching
    }
    const double cc = m.squaredNorm() - radius * radius;
    if (cc <= 0.0) {
        hit = {0.0, m.norm() > 0.0 ? Vec2(m.normalized()) : Vec2(-d.normalized())};
        return;
    }
    const double a = d.squaredNorm();
    const double disc = b * b - a * cc;
    if (disc < 0.0) {
        return;
    }
    const double t = (-b - std::sqrt(disc)) / a;
    if (t >= 0.0 && t <= 1.0 && t < hit.t) {
        hit = {t, (m + t * d).normalized()};
    }
}

// Earliest contact of the centre p + t d with the capsule of `radius` around segment s.
void cast_against_segment(const Vec2& p, const Vec2& d, const Segment& s, double radius, Hit& hit) {
    const Vec2 ab = s.b - s.a;
    const double length = ab.norm();
    if (length > 0.0) {
        const Vec2 tangent = ab / length;
        Vec2 normal(-tangent.y(), tangent.x());
        double h = (p - s.a).dot(normal);
        if (h < 0.0) {
            normal = -normal;
            h = -h;
        }
        const double approach = d.dot(normal);
        if (approach < 0.0) {
            // Already within the slab (rounding): a hit now if over the segment's extent.
            const double t = h <= radius ? 0.0 : (h - radius) / -approach;
            const double along = (p + t * d - s.a).dot(tangent);
            if (t <= 1.0 && along >= 0.0 && along <= length && t < hit.t) {
                hit = {t, normal};
            }
        }
    }
    cast_against_point(p, d, s.a, radius, hit);
    cast_against_point(p, d, s.b, radius, hit);
}

// Even-odd rule.
bool contains(const Polygon& polygon, const Vec2& p) {
    bool inside = false;
    const auto& v = polygon.points;
    for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
        if ((v[i].y() > p.y()) != (v[j].y() > p.y()) &&
            p.x() < (v[j].x() - v[i].x()) * (p.y() - v[i].y()) / (v[j].y() - v[i].y()) + v[i].x()) {
            inside = !inside;
        }
    }
    return inside;
}

}  // namespace

World::World(WorldDef def, double cell_size_m) : def_(std::move(def)) {
    segments_ = collect_segments(def_);
    const Box& b = def_.bounds;
    cell_ = cell_size_m > 0.0 ? cell_size_m : std::max(1.0, std::max(b.width(), b.height()) / 64.0);
    // Keep the grid to at most ~1M cells whatever the caller asked.
    cell_ = std::max(cell_, std::sqrt(b.width() * b.height() / 1.0e6));
    nx_ = std::max(1, static_cast<int>(std::ceil(b.width() / cell_)));
    ny_ = std::max(1, static_cast<int>(std::ceil(b.height() / cell_)));

    std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx_) * ny_);
    for (std::uint32_t k = 0; k < segments_.size(); ++k) {
        const Segment& s = segments_[k];
        const int x0 = cell_x(std::min(s.a.x(), s.b.x())), x1 = cell_x(std::max(s.a.x(), s.b.x()));
        const int y0 = cell_y(std::min(s.a.y(), s.b.y())), y1 = cell_y(std::max(s.a.y(), s.b.y()));
        for (int y = y0; y <= y1; ++y) {
            for (int x = x0; x <= x1; ++x) {
                // Only the cells the segment passes near (its bounding box may be much larger).
                const Vec2 centre(b.x0 + (x + 0.5) * cell_, b.y0 + (y + 0.5) * cell_);
                if ((closest_point_on_segment(s, centre) - centre).norm() <= cell_ * 0.7072) {
                    cells[static_cast<std::size_t>(y) * nx_ + x].push_back(k);
                }
            }
        }
    }
    cell_start_.assign(cells.size() + 1, 0);
    for (std::size_t c = 0; c < cells.size(); ++c) {
        cell_start_[c + 1] = cell_start_[c] + static_cast<std::uint32_t>(cells[c].size());
        cell_items_.insert(cell_items_.end(), cells[c].begin(), cells[c].end());
    }
}

int World::cell_x(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - def_.bounds.x0) / cell_)), 0, nx_ - 1);
}

int World::cell_y(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - def_.bounds.y0) / cell_)), 0, ny_ - 1);
}

template <class Visit>
void World::for_each_segment_near(const Vec2& lo, const Vec2& hi, Visit&& visit) const {
    // A segment may be listed in several cells; visiting it twice is harmless for min/earliest.
    const int x0 = cell_x(lo.x()), x1 = cell_x(hi.x());
    const int y0 = cell_y(lo.y()), y1 = cell_y(hi.y());
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
            for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
                visit(segments_[cell_items_[k]]);
            }
        }
    }
}

std::optional<Vec2> World::nearest_wall_point(const Vec2& p, double radius) const {
    const Vec2 r(radius, radius);
    double best = radius * radius;
    std::optional<Vec2> nearest;
    for_each_segment_near(p - r, p + r, [&](const Segment& s) {
        const Vec2 q = closest_point_on_segment(s, p);
        const double d2 = (q - p).squaredNorm();
        if (d2 < best) {
            best = d2;
            nearest = q;
        }
    });
    return nearest;
}

Motion World::move_disc(const Vec2& from, const Vec2& delta, double radius) const {
    Motion motion{from, false};
    Vec2 remaining = delta;
    for (int slide = 0; slide <= kMaxSlides && remaining.squaredNorm() > 0.0; ++slide) {
        if (slide == kMaxSlides) {
            remaining.setZero();  // wedged in a corner: stay put rather than risk a crossing
            break;
        }
        const Vec2 end = motion.end + remaining;
        const Vec2 pad(radius, radius);
        Hit hit;
        for_each_segment_near(
            motion.end.cwiseMin(end) - pad, motion.end.cwiseMax(end) + pad,
            [&](const Segment& s) { cast_against_segment(motion.end, remaining, s, radius, hit); });
        if (hit.t > 1.0) {
            motion.end = end;
            break;
        }
        motion.touching = true;
        motion.end += hit.t * remaining + kSkin * hit.normal;
        remaining *= 1.0 - hit.t;
        const double into = remaining.dot(hit.normal);
        if (into < 0.0) {
            remaining -= into * hit.normal;  // slide along the wall
        }
    }
    if (!motion.touching) {
        motion.touching = touches_wall(motion.end, radius);
    }
    return motion;
}

bool World::touches_wall(const Vec2& p, double radius) const {
    return nearest_wall_point(p, radius + 2.0 * kSkin).has_value();
}

bool World::blocks_sight(const Vec2& a, const Vec2& b) const {
    bool blocked = false;
    const Vec2 ab = b - a;
    for_each_segment_near(a.cwiseMin(b), a.cwiseMax(b), [&](const Segment& s) {
        if (blocked)
            return;
        const Vec2 cd = s.b - s.a;
        const double denom = cross(ab, cd);
        if (denom == 0.0)
            return;  // parallel: a wall seen edge-on hides nothing
        const Vec2 ac = s.a - a;
        const double t = cross(ac, cd) / denom;  // along a -> b
        const double u = cross(ac, ab) / denom;  // along the wall
        blocked = t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0;
    });
    return blocked;
}

bool World::is_free(const Vec2& p, double radius) const {
    const Box& b = def_.bounds;
    if (p.x() - radius < b.x0 || p.x() + radius > b.x1 || p.y() - radius < b.y0 ||
        p.y() + radius > b.y1) {
        return false;
    }
    if (nearest_wall_point(p, radius)) {
        return false;
    }
    return std::none_of(def_.obstacles.begin(), def_.obstacles.end(),
                        [&](const Polygon& polygon) { return contains(polygon, p); });
}

}  // namespace sim
