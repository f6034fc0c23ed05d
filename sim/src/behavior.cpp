#include "sim/behavior.hpp"

#include <algorithm>
#include <cmath>

namespace sim {

ZoneSums::ZoneSums(const Vec2& direction, const ZoneRadii& radii, double cos_half_fov,
                   bool blind_in_zor)
    : direction_(direction),
      radii_(radii),
      zoa2_(radii.zoa * radii.zoa),
      cos_half_fov_(cos_half_fov),
      blind_in_zor_(blind_in_zor) {
    sum_.fill(Vec2::Zero());
    nearest_.fill(radii.zoa);
}

void ZoneSums::add_in_range(std::span<const Vec2> offsets, std::span<const Vec2> other_directions) {
    // In chunks: first every distance and unit offset (independent of each other), then the sums
    // in the given order, so each zone's sum is added up exactly as one add() after another.
    constexpr std::size_t kChunk = 16;
    std::array<double, kChunk> d;
    std::array<Vec2, kChunk> unit;
    for (std::size_t first = 0; first < offsets.size(); first += kChunk) {
        const std::size_t n = std::min(kChunk, offsets.size() - first);
        for (std::size_t k = 0; k < n; ++k) {
            d[k] = std::sqrt(offsets[first + k].squaredNorm());
            unit[k] = offsets[first + k] / d[k];
        }
        for (std::size_t k = 0; k < n; ++k)
            add_one(other_directions[first + k], d[k], unit[k]);
    }
}

void ZoneSums::add_one(const Vec2& other_direction, double d, const Vec2& unit) {
    const bool blind = cos_half_fov_ > -1.0 && (blind_in_zor_ || d >= radii_.zor) &&
                       unit.dot(direction_) < cos_half_fov_;  // in the blind angle behind
    const int zone = blind ? kUnseen : (d >= radii_.zor) + (d >= radii_.zoo);
    // Orientation sums the neighbour's direction (already unit length: v_j / |v_j|), the other
    // zones the unit offset.
    sum_[zone] += zone == kOrientation ? other_direction : unit;
    ++count_[zone];
    // Insert d into the ascending four nearest (unchanged when d is not below the largest); the
    // blind do not count.
    const double seen = blind ? radii_.zoa : d;
    const auto& n = nearest_;
    nearest_ = {std::min(n[0], seen), std::min(n[1], std::max(n[0], seen)),
                std::min(n[2], std::max(n[1], seen)), std::min(n[3], std::max(n[2], seen))};
}

Vec2 ZoneSums::repulsion() const {
    return count_r() == 0 ? direction_ : Vec2(-sum_[kRepulsion] / count_r());
}
Vec2 ZoneSums::attraction() const {
    return count_a() == 0 ? direction_ : Vec2(sum_[kAttraction] / count_a());
}
Vec2 ZoneSums::orientation() const {
    return count_o() == 0 ? direction_ : Vec2(sum_[kOrientation] / count_o());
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
