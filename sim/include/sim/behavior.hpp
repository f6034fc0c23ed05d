#pragma once
// The swarm behaviour of the paper's section II, one robot at a time: the directional vectors of
// repulsion, orientation and attraction (eq. 1-3), their combination by priority with obstacle
// avoidance first (eq. 4), the steering angle limited by the turning rate (eq. 5), and the final
// angle that mixes in the operator's command through the fuzzy weight mu (eq. 10).
#include <array>
#include <optional>
#include <span>

#include "sim/geometry.hpp"

namespace sim {

// Zone radii in metres, 0 < zor <= zoo <= zoa (at zone scale 1 in a scenario; the current radii
// of one robot here).
struct ZoneRadii {
    double zor = 0.6;  // repulsion
    double zoo = 1.5;  // orientation
    double zoa = 4.0;  // attraction
};

inline ZoneRadii scaled(const ZoneRadii& z, double scale) {
    return {z.zor * scale, z.zoo * scale, z.zoa * scale};
}

// One robot's perceived neighbours, summed by zone. A neighbour at distance d lies in ZOR when
// d < zor, in ZOO when zor <= d < zoo, in ZOA when zoo <= d < zoa; it is not perceived at all
// when farther, when it sits exactly on the robot (d = 0), or when it is in the blind angle
// behind (the angle between the robot's direction and the offset exceeds half the field of view;
// unless `blind_in_zor` is false, this holds in the ZOR too).
class ZoneSums {
public:
    // `direction`: the robot's unit direction of movement; `cos_half_fov`: cos(fov / 2), -1 for a
    // full 360 degree view.
    ZoneSums(const Vec2& direction, const ZoneRadii& radii, double cos_half_fov,
             bool blind_in_zor = true);

    // `offset` = p_j - p_i; `other_direction`: robot j's unit direction of movement.
    // Inline: called for every candidate neighbour of every robot, and most are out of range.
    void add(const Vec2& offset, const Vec2& other_direction) {
        if (const double d2 = offset.squaredNorm(); d2 < zoa2_ && d2 != 0.0)
            add_in_range({&offset, 1}, {&other_direction, 1});
    }
    // add() for each neighbour in turn (offsets[k], other_directions[k]), for neighbours already
    // known to be in range (0 < |offset|^2 < zoa^2). Free of data-dependent branches, so that
    // the square roots and divisions of a robot's neighbours overlap instead of waiting on
    // mispredicted zone tests; the result is the same, bit for bit, as one add() after another.
    void add_in_range(std::span<const Vec2> offsets, std::span<const Vec2> other_directions);
    double zoa_squared() const { return zoa2_; }

    int count_r() const { return count_[kRepulsion]; }
    int count_o() const { return count_[kOrientation]; }
    int count_a() const { return count_[kAttraction]; }
    Vec2 repulsion() const;    // eq. 1: v_R
    Vec2 attraction() const;   // eq. 2: v_A
    Vec2 orientation() const;  // eq. 3: v_O
    // The unnormalised sums of unit vectors behind eq. 2 and 3 (zero when the zone is empty).
    const Vec2& attraction_sum() const { return sum_[kAttraction]; }
    const Vec2& orientation_sum() const { return sum_[kOrientation]; }

    // Mean distance to the 4 nearest perceived neighbours, each missing one counted as zoa.
    double separation() const;

private:
    // Indices into sum_ and count_; kUnseen collects the neighbours in the blind angle, unread.
    enum Zone { kRepulsion, kOrientation, kAttraction, kUnseen, kZones };
    // One neighbour at distance d (> 0) in direction `unit` from the robot.
    void add_one(const Vec2& other_direction, double d, const Vec2& unit);

    Vec2 direction_;
    ZoneRadii radii_;
    double zoa2_;
    double cos_half_fov_;
    bool blind_in_zor_;
    std::array<int, kZones> count_{};
    std::array<Vec2, kZones> sum_;
    std::array<double, 4> nearest_;  // ascending
};

// Which case of eq. 4 decided v_C.
enum class SteeringRule {
    obstacle,
    repulsion,
    orientation,
    attraction,
    orientation_attraction,
    none
};

struct Combined {
    Vec2 v_c;
    SteeringRule rule;
};

// How orientation and attraction combine when both zones are occupied: the paper's eq. 4, or
// one of two readings of Couzin et al. (2002) for validating the swarm model against its phases.
enum class Combination {
    paper,  // 1/2 (v_O + v_A) of the means, exactly as eq. 4 (the default)
    // 1/2 (v_O / |v_O| + v_A / |v_A|): each term normalised first; blind angle in every zone.
    couzin_unit_terms,
    // Couzin's printed form: d_o = the sum of the unit directions in the ZOO with the robot's
    // own included, d_a = the sum of the unit offsets in the ZOA, 1/2 (d_o + d_a) unnormalised
    // (so the fuller zone weighs more), and no blind angle inside the ZOR. Scenario "couzin".
    couzin_sums,
};

// Whether the reading sees neighbours in the ZOR behind it (Couzin's printed form does).
inline bool blind_in_zor(Combination c) {
    return c != Combination::couzin_sums;
}

// Eq. 4. `away_from_obstacle`: the unit vector from the nearest obstacle point in ZOR to the
// robot, when there is one. With nobody perceived and no obstacle, v_C = direction (rule none).
Combined combine_directions(const ZoneSums& sums, const Vec2& direction,
                            const std::optional<Vec2>& away_from_obstacle,
                            Combination combination = Combination::paper);

// Eq. 5: the signed angle from `direction` to `v_c` (plus `noise` radians, Couzin's rotational
// noise, before the limit) clamped to [-max_turn, max_turn]. A zero v_c keeps the heading.
double steering_angle(const Vec2& direction, const Vec2& v_c, double max_turn, double noise = 0.0);

// Eq. 10: alpha = (alpha_s + mu * d_angle) / (1 + mu), radians; mu >= 0.
inline double final_angle(double alpha_s, double mu, double d_angle) {
    return (alpha_s + mu * d_angle) / (1.0 + mu);
}

}  // namespace sim
