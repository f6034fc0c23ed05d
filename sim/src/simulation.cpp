#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "sim/random.hpp"

namespace sim {
namespace {

constexpr int kSpawnAttempts = 200;

class Fnv1a {
public:
    template <class T>
    void add(const T& value) {
        unsigned char bytes[sizeof(T)];
        std::memcpy(bytes, &value, sizeof(T));
        for (unsigned char b : bytes) {
            hash_ = (hash_ ^ b) * 0x100000001b3ULL;
        }
    }
    std::uint64_t value() const { return hash_; }

private:
    std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

// Cells of side 2r over the spawn box: whether a new robot would overlap one already placed.
class SpawnOccupancy {
public:
    explicit SpawnOccupancy(double radius) : radius_(radius) {}
    bool overlaps(const Vec2& p) const {
        const auto [cx, cy] = cell(p);
        for (long long y = cy - 1; y <= cy + 1; ++y) {
            for (long long x = cx - 1; x <= cx + 1; ++x) {
                const auto it = cells_.find(key(x, y));
                if (it == cells_.end())
                    continue;
                for (const Vec2& q : it->second) {
                    if ((q - p).squaredNorm() < 4.0 * radius_ * radius_)
                        return true;
                }
            }
        }
        return false;
    }
    void add(const Vec2& p) {
        const auto [cx, cy] = cell(p);
        cells_[key(cx, cy)].push_back(p);
    }

private:
    std::pair<long long, long long> cell(const Vec2& p) const {
        return {static_cast<long long>(std::floor(p.x() / (2 * radius_))),
                static_cast<long long>(std::floor(p.y() / (2 * radius_)))};
    }
    static long long key(long long x, long long y) { return x * 73856093LL ^ y * 19349663LL; }
    double radius_;
    // Only looked up, never iterated: its order cannot affect results.
    std::unordered_map<long long, std::vector<Vec2>> cells_;
};

}  // namespace

std::vector<int> pick_robots(std::uint64_t seed, int count, int k) {
    std::vector<std::pair<std::uint64_t, int>> order;
    for (int i = 0; i < count; ++i) {
        order.emplace_back(
            random_bits({seed, 0, static_cast<std::uint32_t>(i), RandomPurpose::link_choice}), i);
    }
    std::sort(order.begin(), order.end());
    std::vector<int> picked;
    for (int i = 0; i < std::clamp(k, 0, count); ++i)
        picked.push_back(order[i].second);
    std::sort(picked.begin(), picked.end());
    return picked;
}

Simulation::Simulation(Scenario scenario, SimulationOptions options)
    : scenario_(std::move(scenario)),
      options_(std::move(options)),
      world_(scenario_.world, std::max(1.0, scenario_.swarm.zones.zoa)),
      fuzzy_(scenario_.fuzzy) {
    const SwarmDef& swarm = scenario_.swarm;
    max_turn_ = deg_to_rad(swarm.turn_rate_deg_s) * scenario_.dt;
    cos_half_fov_ = swarm.fov_deg >= 360.0 ? -1.0 : std::cos(deg_to_rad(swarm.fov_deg) / 2.0);
    const auto n = static_cast<std::size_t>(swarm.count);
    decisions_.resize(n);
    positions_.resize(n);
    directions_.resize(n);
    began_wall_.resize(n);
    began_robot_.resize(n);
    spawn();
}

void Simulation::spawn() {
    const SwarmDef& swarm = scenario_.swarm;
    const Box& box = swarm.spawn;
    SpawnOccupancy occupancy(swarm.robot_radius);
    state_.robots.resize(static_cast<std::size_t>(swarm.count));
    for (std::uint32_t i = 0; i < state_.robots.size(); ++i) {
        // The attempt number takes the tick's place in the key: spawning precedes tick 0.
        std::optional<Vec2> free_spot;
        for (std::uint64_t attempt = 0; attempt < kSpawnAttempts; ++attempt) {
            const RandomKey kx{scenario_.seed, attempt, i, RandomPurpose::spawn_x};
            const RandomKey ky{scenario_.seed, attempt, i, RandomPurpose::spawn_y};
            const Vec2 p(box.x0 + random_uniform(kx) * box.width(),
                         box.y0 + random_uniform(ky) * box.height());
            if (!world_.is_free(p, swarm.robot_radius))
                continue;
            if (!free_spot)
                free_spot = p;
            if (!occupancy.overlaps(p)) {
                free_spot = p;
                break;
            }
        }
        if (!free_spot) {
            throw ScenarioError("swarm.spawn.box: no room clear of walls for robot " +
                                std::to_string(i));
        }
        occupancy.add(*free_spot);
        RobotState& robot = state_.robots[i];
        robot.position = *free_spot;
        robot.heading =
            swarm.heading_deg
                ? wrap_angle(deg_to_rad(*swarm.heading_deg))
                : wrap_angle(2.0 * std::numbers::pi *
                             random_uniform({scenario_.seed, 0, i, RandomPurpose::spawn_heading}));
        robot.speed = swarm.speed;
        robot.zone_scale = 1.0;
    }
    for (int robot : scenario_.control.failed_links) {
        state_.robots[static_cast<std::size_t>(robot)].link_up = false;
    }
    refresh_directions();
}

void Simulation::refresh_directions() {
    for (std::size_t i = 0; i < state_.robots.size(); ++i) {
        directions_[i] = unit_from_heading(state_.robots[i].heading);
    }
}

// visit(p_j, v_j) for the candidate neighbours j of robot i, robot i itself included (its
// offset is zero, which ZoneSums ignores).
template <class Visit>
void Simulation::for_each_candidate(std::size_t i, Visit&& visit) const {
    if (options_.search == NeighborSearch::grid) {
        grid_.for_each_candidate_slot(positions_[i], [&](std::uint32_t k) {
            visit(slot_positions_[k], slot_directions_[k]);
        });
    } else {
        for (std::uint32_t j = 0; j < positions_.size(); ++j)
            visit(positions_[j], directions_[j]);
    }
}

void Simulation::run_parallel(std::size_t count,
                              const std::function<void(std::size_t, std::size_t)>& body) {
    if (options_.parallel_for) {
        options_.parallel_for(count, body);
    } else {
        body(0, count);
    }
}

void Simulation::decide(std::size_t begin, std::size_t end, const ManualCommand& command) {
    const SwarmDef& swarm = scenario_.swarm;
    const double touch2 = 4.0 * swarm.robot_radius * swarm.robot_radius;
    const double d_angle = deg_to_rad(command.d_angle_deg);
    for (std::size_t i = begin; i < end; ++i) {
        const RobotState& robot = state_.robots[i];
        const Vec2& p = positions_[i];
        const Vec2& dir = directions_[i];
        const ZoneRadii radii = scaled(swarm.zones, robot.zone_scale);
        ZoneSums sums(dir, radii, cos_half_fov_);
        bool touching = false;
        for_each_candidate(i, [&](const Vec2& pj, const Vec2& vj) {
            const Vec2 offset = pj - p;
            const double d2 = offset.squaredNorm();
            touching = touching || (d2 < touch2 && d2 > 0.0);
            sums.add(offset, vj);
        });
        const auto wall = world_.nearest_wall_point(p, radii.zoa);
        const double obstacle_distance = wall ? (p - *wall).norm() : radii.zoa;
        std::optional<Vec2> away;
        if (wall && obstacle_distance < radii.zor && obstacle_distance > 0.0) {
            away = (p - *wall) / obstacle_distance;
        }
        const Combined combined = combine_directions(sums, dir, away, swarm.combine);
        double noise = 0.0;
        if (swarm.noise_rad > 0.0) {
            const RandomKey key{scenario_.seed, state_.tick, static_cast<std::uint32_t>(i),
                                RandomPurpose::turn_noise_u1};
            noise = swarm.noise_rad * random_normal(key, RandomPurpose::turn_noise_u2);
        }
        RobotDecision& decision = decisions_[i];
        decision.alpha_s = steering_angle(dir, combined.v_c, max_turn_, noise);
        decision.rule = combined.rule;
        decision.obstacle_distance = obstacle_distance;
        decision.separation = sums.separation();
        decision.mu = scenario_.fuzzy.mu_max > 0.0 ? fuzzy_.mu(obstacle_distance / radii.zoa,
                                                               decision.separation / radii.zoa)
                                                   : 0.0;
        // A robot whose link is down hears nothing and steers by the swarm alone (eq. 5).
        decision.alpha =
            robot.link_up ? final_angle(decision.alpha_s, decision.mu, d_angle) : decision.alpha_s;
        began_robot_[i] = touching;  // turned into "began" by act()
    }
}

void Simulation::act(std::size_t begin, std::size_t end, const ManualCommand& command) {
    const SwarmDef& swarm = scenario_.swarm;
    const ControlDef& control = scenario_.control;
    for (std::size_t i = begin; i < end; ++i) {
        RobotState& robot = state_.robots[i];
        robot.heading = wrap_angle(robot.heading + decisions_[i].alpha);
        if (command.d_speed != 0.0 && (robot.link_up || !control.lost_speed)) {
            robot.speed = std::clamp(robot.speed * (1.0 + command.d_speed), swarm.min_speed,
                                     swarm.max_speed);  // eq. 6
        }
        if (command.d_zones != 0.0 && (robot.link_up || !control.lost_zones)) {
            robot.zone_scale = std::clamp(robot.zone_scale * (1.0 + command.d_zones),
                                          swarm.zone_scale_min, swarm.zone_scale_max);  // eq. 7-9
        }
        // Phase 1 is over: nobody reads the old direction any more.
        directions_[i] = unit_from_heading(robot.heading);
        const Vec2 delta = directions_[i] * (robot.speed * scenario_.dt);
        const Motion motion = world_.move_disc(robot.position, delta, swarm.robot_radius);
        robot.position = motion.end;
        began_wall_[i] = motion.touching && !robot.touching_wall;
        robot.touching_wall = motion.touching;
        const bool touching_robot = began_robot_[i] != 0;
        began_robot_[i] = touching_robot && !robot.touching_robot;
        robot.touching_robot = touching_robot;
    }
}

void Simulation::step(const ManualCommand& command) {
    const std::size_t n = state_.robots.size();
    double scale = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        positions_[i] = state_.robots[i].position;
        scale = std::max(scale, state_.robots[i].zone_scale);
    }
    if (options_.search == NeighborSearch::grid) {
        // Over the swarm's extent, not the world's: a small swarm in a huge world stays cheap.
        const double cell = scale * scenario_.swarm.zones.zoa;
        Box extent = bounding_box(positions_);
        extent.x1 = std::max(extent.x1, extent.x0 + cell);
        extent.y1 = std::max(extent.y1, extent.y0 + cell);
        grid_.rebuild(positions_, extent, cell);
        const auto items = grid_.items();
        slot_positions_.resize(n);
        slot_directions_.resize(n);
        for (std::size_t k = 0; k < n; ++k) {
            slot_positions_[k] = positions_[items[k]];
            slot_directions_[k] = directions_[items[k]];
        }
    }
    run_parallel(n, [&](std::size_t b, std::size_t e) { decide(b, e, command); });
    run_parallel(n, [&](std::size_t b, std::size_t e) { act(b, e, command); });
    for (std::size_t i = 0; i < n; ++i) {
        state_.contacts.wall += began_wall_[i];
        state_.contacts.robot += began_robot_[i];
    }
    ++state_.tick;
}

bool Simulation::set_link(int robot, bool up) {
    if (robot < 0 || static_cast<std::size_t>(robot) >= state_.robots.size())
        return false;
    state_.robots[static_cast<std::size_t>(robot)].link_up = up;
    return true;
}

bool Simulation::restore(const SimulationState& state) {
    if (state.robots.size() != state_.robots.size())
        return false;
    state_ = state;
    refresh_directions();
    return true;
}

std::uint64_t Simulation::state_hash() const {
    Fnv1a h;
    h.add(state_.tick);
    for (const RobotState& r : state_.robots) {
        h.add(r.position.x());
        h.add(r.position.y());
        h.add(r.heading);
        h.add(r.speed);
        h.add(r.zone_scale);
        h.add(static_cast<std::uint8_t>(r.link_up | r.touching_wall << 1 | r.touching_robot << 2));
    }
    h.add(state_.contacts.wall);
    h.add(state_.contacts.robot);
    return h.value();
}

}  // namespace sim
