#include "sim/route_pilot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sim {
namespace {

std::uint64_t ticks_of(double seconds, double dt) {
    return static_cast<std::uint64_t>(std::llround(seconds / dt));
}

// A bounded step of a command channel toward a wanted relative change (eq. 6-9's fractions):
// nothing below 0.1 %, as a person lets go of a key once the value is there.
double bounded_step(double wanted, double max_step) {
    const double step = std::clamp(wanted, -max_step, max_step);
    return std::abs(step) < 1e-3 ? 0.0 : step;
}

}  // namespace

const char* pilot_mode_name(PilotMode mode) {
    switch (mode) {
        case PilotMode::travel:
            return "travel";
        case PilotMode::gather:
            return "gather";
        case PilotMode::fetch:
            return "fetch";
        case PilotMode::wait:
            return "wait";
    }
    return "";
}

RoutePilot::RoutePilot(const Scenario& scenario) : RoutePilot(scenario, Params{}) {}

RoutePilot::RoutePilot(const Scenario& scenario, Params params)
    : scenario_(scenario),
      world_(scenario.world),
      params_(params),
      period_ticks_(std::max<std::uint64_t>(
          1, static_cast<std::uint64_t>(std::llround(1.0 / (params.command_hz * scenario.dt))))),
      closest_(std::numeric_limits<double>::infinity()),
      speed_(scenario.swarm.speed) {
    for (const Waypoint& w : scenario_.route) {
        walked_.push_back(
            polyline_.empty() ? 0.0 : walked_.back() + (w.position - polyline_.back()).norm());
        polyline_.push_back(w.position);
    }
}

double RoutePilot::route_progress(const Vec2& p) const {
    return progress_along_polyline(polyline_, p);
}

Vec2 RoutePilot::ahead_on_route(double progress) const {
    double walked = 0;
    for (std::size_t k = 1; k < polyline_.size(); ++k) {
        const double length = (polyline_[k] - polyline_[k - 1]).norm();
        if (walked + length >= progress && length > 0.0) {
            const double f = std::clamp((progress - walked) / length, 0.0, 1.0);
            return polyline_[k - 1] + f * (polyline_[k] - polyline_[k - 1]);
        }
        walked += length;
    }
    return polyline_.back();
}

void RoutePilot::give_up_on(std::uint32_t robot) {
    is_lost_[robot] = 1;
    lost_.push_back(robot);
}

std::vector<std::uint32_t> RoutePilot::left_behind(const SwarmView& view, const MainGroup& group) {
    const std::size_t n = view.positions.size();
    outside_since_.resize(n);
    behind_since_.resize(n);
    is_lost_.resize(n, 0);
    const std::uint64_t patience = ticks_of(params_.left_behind_s, scenario_.dt);
    const std::uint64_t give_up = ticks_of(params_.give_up_s, scenario_.dt);
    const double group_progress = route_progress(group.centroid);
    std::vector<std::uint32_t> behind;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (group.contains(i)) {  // back in the group: no longer anyone's worry
            outside_since_[i].reset();
            behind_since_[i].reset();
            if (is_lost_[i]) {
                is_lost_[i] = 0;
                lost_.erase(std::find(lost_.begin(), lost_.end(), i));
            }
            continue;
        }
        if (!outside_since_[i])
            outside_since_[i] = view.tick;
        // Ahead of the group along the route, it waits for the group, not the group for it.
        const bool is_behind = gathering_ || route_progress(view.positions[i]) < group_progress;
        if (is_lost_[i] || view.tick - *outside_since_[i] < patience || !is_behind) {
            behind_since_[i].reset();
            continue;
        }
        if (!behind_since_[i])
            behind_since_[i] = view.tick;
        if (view.tick - *behind_since_[i] >= give_up)
            give_up_on(i);
        else
            behind.push_back(i);
    }
    return behind;
}

bool RoutePilot::reached(std::size_t k, const MainGroup& group) {
    const Vec2& here = polyline_[k];
    const double distance = (here - group.centroid).norm();
    closest_ = std::min(closest_, distance);
    if (distance <= params_.arrive_m || (closest_ <= params_.pass_m && distance >= closest_ + 0.2))
        return true;
    // Cut the corner: nearer the next waypoint than this one is, with nothing in between.
    const Vec2& next = polyline_[k + 1];
    return (next - group.centroid).norm() < (next - here).norm() &&
           !world_.blocks_sight(group.centroid, next);
}

bool RoutePilot::whole(const SwarmView& view, const MainGroup& group) const {
    for (std::uint32_t i = 0; i < view.positions.size(); ++i) {
        if (!is_lost_[i] && !group.contains(i))
            return false;
    }
    return true;
}

bool RoutePilot::in_passage(const Vec2& p) const {
    const auto& route = scenario_.route;
    for (std::size_t k = 1; k < route.size(); ++k) {
        if (route[k].passage &&
            (closest_point_on_segment({polyline_[k - 1], polyline_[k]}, p) - p).norm() <=
                params_.arrive_m)
            return true;
    }
    return false;
}

bool RoutePilot::none_in_passage(const SwarmView& view) const {
    for (std::uint32_t i = 0; i < view.positions.size(); ++i) {
        if (!is_lost_[i] && in_passage(view.positions[i]))
            return false;
    }
    return true;
}

bool RoutePilot::gathered(const SwarmView& view, const MainGroup& group) const {
    if (!whole(view, group))
        return false;
    const double passage_scale = scenario_.route[next_ + 1].zone_scale;
    const double compact = params_.compact_zoa * scenario_.swarm.zones.zoa * passage_scale;
    return group.radius_m <= compact && std::abs(scale_ / passage_scale - 1.0) < 0.01;
}

void RoutePilot::follow_route(const SwarmView& view, const MainGroup& group,
                              const std::vector<std::uint32_t>& behind) {
    const auto& route = scenario_.route;
    if (gathering_) {
        const bool out_of_time =
            view.tick - gather_since_ >= ticks_of(params_.gather_limit_s, scenario_.dt);
        if (!gathered(view, group) && !out_of_time)
            return;
        for (std::uint32_t i : behind)  // the gather's time is up: go on without them
            give_up_on(i);
        gathering_ = false;
        ++next_;
        closest_ = std::numeric_limits<double>::infinity();
        return;
    }
    while (next_ + 1 < route.size() && reached(next_, group)) {
        if (route[next_ + 1].passage && !route[next_].passage) {
            gathering_ = true;
            gather_since_ = view.tick;
            return;
        }
        ++next_;
        closest_ = std::numeric_limits<double>::infinity();
    }
}

std::optional<Vec2> RoutePilot::way_back_to(const MainGroup& group, const Vec2& straggler) const {
    if (!world_.blocks_sight(group.centroid, straggler))
        return straggler;
    // Back along the route: the last waypoint behind the group, when the group can see it.
    const double progress = route_progress(group.centroid);
    for (std::size_t k = polyline_.size(); k-- > 0;) {
        if (walked_[k] < progress - params_.arrive_m)
            return world_.blocks_sight(group.centroid, polyline_[k])
                       ? std::nullopt
                       : std::optional<Vec2>(polyline_[k]);
    }
    return std::nullopt;
}

void RoutePilot::rejoin_route(const MainGroup& group) {
    const double progress = route_progress(group.centroid);
    std::size_t k = 0;
    while (k + 1 < polyline_.size() && walked_[k] <= progress)
        ++k;
    if (k < next_ || (gathering_ && k <= next_)) {
        next_ = k;
        gathering_ = false;
        closest_ = std::numeric_limits<double>::infinity();
    }
}

void RoutePilot::watch_responses(const SwarmView& view) {
    if (recent_headings_.empty() || recent_headings_.back().first != view.picture_tick)
        recent_headings_.emplace_back(view.picture_tick, view.headings);
    while (recent_headings_.size() > 4)
        recent_headings_.pop_front();
    const std::size_t n = view.headings.size();
    response_sum_.resize(n, 0.0);
    command_sum_.resize(n, 0.0);
    const auto picture = [&](std::uint64_t tick) -> const std::vector<double>* {
        for (const auto& [t, headings] : recent_headings_) {
            if (t == tick && headings.size() == n)
                return &headings;
        }
        return nullptr;
    };
    while (!unjudged_.empty() && unjudged_.front().first + 2 <= view.picture_tick) {
        const auto [sent, d_angle] = unjudged_.front();
        unjudged_.pop_front();
        const auto* h0 = picture(sent);
        const auto* h1 = picture(sent + 1);
        const auto* h2 = picture(sent + 2);
        if (!h0 || !h1 || !h2)
            continue;  // a picture was skipped (a delayed downlink): no judgement
        for (std::size_t i = 0; i < n; ++i) {
            const double acted = wrap_angle((*h1)[i] - (*h0)[i]);
            const double after = wrap_angle((*h2)[i] - (*h1)[i]);
            response_sum_[i] =
                params_.response_memory * response_sum_[i] + d_angle * (acted - after);
            command_sum_[i] = params_.response_memory * command_sum_[i] + d_angle * d_angle;
        }
    }
}

bool RoutePilot::deaf(std::uint32_t robot) const {
    // Judged only after enough commands: 20 of a key's full step.
    const double enough =
        20.0 * deg_to_rad(params_.max_angle_deg) * deg_to_rad(params_.max_angle_deg);
    return robot < command_sum_.size() && command_sum_[robot] >= enough &&
           response_sum_[robot] < params_.deaf_response * command_sum_[robot];
}

RoutePilot::Reference RoutePilot::steered_heading(const SwarmView& view,
                                                  const MainGroup& group) const {
    Vec2 sum = Vec2::Zero();
    bool any_deaf = false;
    for (std::uint32_t i : group.members) {
        if (deaf(i))
            any_deaf = true;
        else
            sum += unit_from_heading(view.headings[i]);
    }
    const double norm = sum.norm();
    if (any_deaf && norm > 1e-12)
        return {sum / norm, true};
    return {group.mean_direction, false};
}

ManualCommand RoutePilot::steer(std::uint64_t tick, const Reference& reference,
                                const Vec2& centroid, const Vec2& aim, double speed, double scale) {
    ManualCommand command;
    const Vec2 to_aim = aim - centroid;
    if (reference.heading.squaredNorm() > 0.0 && to_aim.norm() > 1e-9) {
        const double error_deg = rad_to_deg(signed_angle(reference.heading, to_aim));
        const double gain = reference.leaders_only ? params_.deaf_gain : params_.gain;
        command.d_angle_deg = bounded_step(gain * error_deg, params_.max_angle_deg);
    }
    command.d_speed = bounded_step(speed / speed_ - 1.0, params_.max_speed_step);
    command.d_zones = bounded_step(scale / scale_ - 1.0, params_.max_zone_step);
    const SwarmDef& swarm = scenario_.swarm;
    speed_ = std::clamp(speed_ * (1.0 + command.d_speed), swarm.min_speed, swarm.max_speed);
    scale_ =
        std::clamp(scale_ * (1.0 + command.d_zones), swarm.zone_scale_min, swarm.zone_scale_max);
    if (command.d_angle_deg != 0.0)
        unjudged_.emplace_back(tick, deg_to_rad(command.d_angle_deg));
    return command;
}

std::optional<ManualCommand> RoutePilot::command(const SwarmView& view) {
    const auto& route = scenario_.route;
    if (route.empty() || view.positions.empty())
        return std::nullopt;
    watch_responses(view);
    if (view.tick % period_ticks_ != 0)
        return std::nullopt;
    // Linked within r_ZOA, at the zone scale of the waypoint ahead when that is smaller than the
    // present one: a robot that widened zones alone reach would fall out again as they shrink.
    const double link_m = scenario_.swarm.zones.zoa * std::min(scale_, route[next_].zone_scale);
    const MainGroup group = main_group(view.positions, view.headings, link_m, last_centroid_);
    last_centroid_ = group.centroid;
    const std::vector<std::uint32_t> behind = left_behind(view, group);
    if (mode_ == PilotMode::fetch && behind.empty())
        rejoin_route(group);
    if (behind.empty() || gathering_)
        follow_route(view, group, behind);

    const Waypoint& w = route[next_];
    const double travel_speed = w.speed.value_or(scenario_.swarm.speed);
    double speed = travel_speed, scale = w.zone_scale;
    Vec2 aim = w.position;
    if (!w.passage && !gathering_)
        aim = ahead_on_route(route_progress(group.centroid) + params_.aim_ahead_m);
    mode_ = PilotMode::travel;
    if (gathering_) {
        mode_ = PilotMode::gather;
        speed = scenario_.swarm.min_speed;
        scale = route[next_ + 1].zone_scale;
    }
    if (!behind.empty()) {
        // The nearest robot left behind: fetched (straight to it, or back along the route)
        // where the map shows the way, else waited for.
        const auto nearest = *std::min_element(behind.begin(), behind.end(), [&](auto a, auto b) {
            return (view.positions[a] - group.centroid).squaredNorm() <
                   (view.positions[b] - group.centroid).squaredNorm();
        });
        const Vec2& straggler = view.positions[nearest];
        const std::optional<Vec2> way_back = way_back_to(group, straggler);
        if (way_back) {
            mode_ = PilotMode::fetch;
            aim = *way_back;
            speed = travel_speed;
            // At the same broadcast speed a group does not catch up with a robot: the widest zones
            // let attraction reach it from the farthest.
            scale = scenario_.swarm.zone_scale_max;
        } else if (!gathering_) {
            mode_ = PilotMode::wait;
            speed = scenario_.swarm.min_speed;
        }
    }
    // The zones grow only while no robot is in a passage: there it would find the walls inside
    // a larger zone of repulsion and never leave.
    if (scale > scale_ && !none_in_passage(view))
        scale = scale_;
    const ManualCommand command =
        steer(view.tick, steered_heading(view, group), group.centroid, aim, speed, scale);
    steps_.push_back({view.tick, mode_, next_, link_m, group.size(), group.centroid, group.radius_m,
                      aim, behind.size(), command});
    if (command.d_angle_deg == 0.0 && command.d_speed == 0.0 && command.d_zones == 0.0)
        return std::nullopt;
    return command;
}

}  // namespace sim
