#include "sim/behavior.hpp"

#include <algorithm>

namespace sim {

ZoneSums::ZoneSums(const Vec2& direction, const ZoneRadii& radii, double cos_half_fov,
                   bool blind_in_zor)
    : direction_(direction),
      radii_(radii),
      zoa2_(radii.zoa * radii.zoa),
      cos_half_fov_(cos_half_fov),
      blind_in_zor_(blind_in_zor) {
    nearest_.fill(radii.zoa);
}

void ZoneSums::add_perceived(const Vec2& offset, const Vec2& other_direction, double d2) {
    const double d = std::sqrt(d2);
    const Vec2 unit = offset / d;
    if (cos_half_fov_ > -1.0 && (blind_in_zor_ || d >= radii_.zor) &&
        unit.dot(direction_) < cos_half_fov_) {
        return;  // in the blind angle behind
    }
    if (d < radii_.zor) {
        sum_r_ += unit;
        ++n_r_;
    } else if (d < radii_.zoo) {
        sum_o_ += other_direction;  // already unit length: v_j / |v_j|
        ++n_o_;
    } else {
        sum_a_ += unit;
        ++n_a_;
    }
    if (d < nearest_[3]) {
        std::size_t k = 3;
        for (; k > 0 && nearest_[k - 1] > d; --k)
            nearest_[k] = nearest_[k - 1];
        nearest_[k] = d;
    }
}

Vec2 ZoneSums::repulsion() const {
    return n_r_ == 0 ? direction_ : Vec2(-sum_r_ / n_r_);
}
Vec2 ZoneSums::attraction() const {
    return n_a_ == 0 ? direction_ : Vec2(sum_a_ / n_a_);
}
Vec2 ZoneSums::orientation() const {
    return n_o_ == 0 ? direction_ : Vec2(sum_o_ / n_o_);
}

double ZoneSums::separation() const {
    return (nearest_[0] + nearest_[1] + nearest_[2] + nearest_[3]) / 4.0;
}

Combined combine_directions(const ZoneSums& sums, const Vec2& direction,
                            const std::optional<Vec2>& away_from_obstacle,
                            Combination combination) {
    if (away_from_obstacle)
        return {*away_from_obstacle, SteeringRule::obstacle};
    if (sums.count_r() > 0)
        return {sums.repulsion(), SteeringRule::repulsion};
    const bool o = sums.count_o() > 0, a = sums.count_a() > 0;
    // Couzin's d_o counts the robot itself among those it aligns with.
    const Vec2 d_o = sums.orientation_sum() + direction;
    if (o && a) {
        switch (combination) {
            case Combination::couzin_unit_terms: {
                const Vec2 o_mean = sums.orientation(), a_mean = sums.attraction();
                const Vec2 o_unit = o_mean.norm() > 0 ? Vec2(o_mean.normalized()) : o_mean;
                const Vec2 a_unit = a_mean.norm() > 0 ? Vec2(a_mean.normalized()) : a_mean;
                return {0.5 * (o_unit + a_unit), SteeringRule::orientation_attraction};
            }
            case Combination::couzin_sums:
                return {0.5 * (d_o + sums.attraction_sum()), SteeringRule::orientation_attraction};
            case Combination::paper:
                break;
        }
        return {0.5 * (sums.orientation() + sums.attraction()),
                SteeringRule::orientation_attraction};
    }
    if (o)
        return {combination == Combination::couzin_sums ? d_o : sums.orientation(),
                SteeringRule::orientation};
    if (a)
        return {sums.attraction(), SteeringRule::attraction};
    return {direction, SteeringRule::none};
}

double steering_angle(const Vec2& direction, const Vec2& v_c, double max_turn, double noise) {
    if (v_c.squaredNorm() == 0.0) {
        return 0.0;  // opposite pulls cancelled: no preferred direction this tick
    }
    return std::clamp(signed_angle(direction, v_c) + noise, -max_turn, max_turn);
}

}  // namespace sim
