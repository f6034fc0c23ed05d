#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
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

// Where robot i, the k-th of `group`, starts: at its spawn point, or uniformly in its spawn box
// clear of walls and of every robot placed before (robots are solid). The random keys are the
// robot's index, so a swarm without groups spawns as it always did. `path` names the spawn in
// errors.
Vec2 spawn_spot(const World& world, const Scenario& scenario, std::uint32_t i,
                const GroupDef& group, int k, const std::string& path, SpawnOccupancy& occupancy) {
    const double radius = scenario.swarm.robot_radius;
    if (!group.spawn_points.empty()) {
        const Vec2& p = group.spawn_points[static_cast<std::size_t>(k)];
        if (!world.is_free(p, radius) || occupancy.overlaps(p)) {
            throw ScenarioError(path + ".points[" + std::to_string(k) + "]: robot " +
                                std::to_string(i) + " would touch a wall or another robot there");
        }
        occupancy.add(p);
        return p;
    }
    const Box& box = group.spawn;
    // The attempt number takes the tick's place in the key: spawning precedes tick 0.
    for (std::uint64_t attempt = 0; attempt < kSpawnAttempts; ++attempt) {
        const RandomKey kx{scenario.seed, attempt, i, RandomPurpose::spawn_x};
        const RandomKey ky{scenario.seed, attempt, i, RandomPurpose::spawn_y};
        const Vec2 p(box.x0 + random_uniform(kx) * box.width(),
                     box.y0 + random_uniform(ky) * box.height());
        if (world.is_free(p, radius) && !occupancy.overlaps(p)) {
            occupancy.add(p);
            return p;
        }
    }
    throw ScenarioError(path + ".box: no room for robot " + std::to_string(i) +
                        " clear of walls and of the other robots (" +
                        std::to_string(scenario.swarm.count) + " robots of radius " +
                        std::to_string(radius) + " m)");
}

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

void fail_links_from_seed(Scenario& scenario, int k) {
    if (k < 0 || k > scenario.swarm.count) {
        throw std::invalid_argument("cannot cut " + std::to_string(k) + " links: the swarm has " +
                                    std::to_string(scenario.swarm.count) + " robots");
    }
    auto& failed = scenario.control.failed_links;
    for (int robot : pick_robots(scenario.seed, scenario.swarm.count, k)) {
        if (std::find(failed.begin(), failed.end(), robot) == failed.end())
            failed.push_back(robot);
    }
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
    moved_to_.resize(n);
    wall_touch_.resize(n);
    began_wall_.resize(n);
    sent_.resize(static_cast<std::size_t>(group_count(swarm)));
    fixed_grids_ = !swarm.groups.empty();
    if (fixed_grids_)
        contacts_.fix_grid(scenario_.world.bounds);
    unheard_.resize(sent_.size());
    if (scenario_.control.link) {
        link_.emplace(*scenario_.control.link, scenario_.dt, scenario_.seed);
        state_.link = RadioLink::initial_state(n);
    }
    spawn();
    update_reach();
}

void Simulation::update_reach() {
    if (!link_)
        return;
    const std::size_t n = state_.robots.size();
    link_flags_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        positions_[i] = state_.robots[i].position;
        link_flags_[i] = state_.robots[i].link_up;
    }
    link_->update_reach(world_, positions_, link_flags_);
}

void Simulation::transmit() {
    const ControlDef& control = scenario_.control;
    for (std::size_t g = 0; g < sent_.size(); ++g) {
        unheard_[g] = {control.lost_speed ? 0.0 : sent_[g].d_speed,
                       control.lost_zones ? 0.0 : sent_[g].d_zones, 0.0};
    }
    if (!link_)
        return;
    link_->transmit(
        state_.tick, sent_, [&](std::uint32_t i) { return group_of(i); }, state_.link, missed_);
    link_->deliver(state_.tick, state_.link, heard_, arrived_);
    for (std::size_t i = 0; i < heard_.size(); ++i) {
        const ManualCommand& unheard = unheard_[group_of(i)];
        if (missed_[i] && (unheard.d_speed != 0.0 || unheard.d_zones != 0.0))
            heard_[i] = arrived_[i] ? merge_commands(heard_[i], unheard) : unheard;
    }
}

void Simulation::spawn() {
    const SwarmDef& swarm = scenario_.swarm;
    // Without groups, one of every robot spawned as the swarm says.
    const std::vector<GroupDef> groups =
        swarm.groups.empty() ? std::vector<GroupDef>{{"all", swarm.count, swarm.spawn,
                                                      swarm.spawn_points, swarm.heading_deg}}
                             : swarm.groups;
    SpawnOccupancy occupancy(swarm.robot_radius);
    state_.robots.resize(static_cast<std::size_t>(swarm.count));
    std::uint32_t i = 0;
    for (std::size_t g = 0; g < groups.size(); ++g) {
        const std::string path =
            swarm.groups.empty() ? "swarm.spawn" : "swarm.groups[" + std::to_string(g) + "].spawn";
        for (int k = 0; k < groups[g].count; ++k, ++i) {
            RobotState& robot = state_.robots[i];
            robot.position = spawn_spot(world_, scenario_, i, groups[g], k, path, occupancy);
            robot.heading = groups[g].heading_deg
                                ? wrap_angle(deg_to_rad(*groups[g].heading_deg))
                                : wrap_angle(2.0 * std::numbers::pi *
                                             random_uniform({scenario_.seed, 0, i,
                                                             RandomPurpose::spawn_heading}));
            robot.speed = swarm.speed;
            robot.zone_scale = 1.0;
            robot.group = static_cast<std::uint16_t>(g);
        }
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

void Simulation::Slots::gather(std::span<const RobotState> robots,
                               std::span<const Vec2> robot_directions,
                               const ParallelFor& parallel_for) {
    const std::size_t n = robot.size();
    positions.resize(n);
    directions.resize(n);
    zone_scale.resize(n);
    link_up.resize(n);
    run_ranges(parallel_for, n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t q = begin; q < end; ++q) {
            const RobotState& r = robots[robot[q]];
            positions[q] = r.position;
            directions[q] = robot_directions[robot[q]];
            zone_scale[q] = r.zone_scale;
            link_up[q] = r.link_up;
        }
    });
}

void Simulation::sense(std::size_t q, ZoneSums& sums, Perceived& perceived) const {
    const Vec2& p = slots_.positions[q];
    if (options_.search == NeighborSearch::all_pairs) {
        for (std::uint32_t j = 0; j < positions_.size(); ++j)
            sums.add(positions_[j] - p, directions_[j]);
        return;
    }
    // The distance test over every candidate without a branch to mispredict (most candidates are
    // out of range): each is written, and kept by advancing past it only when in range.
    const double zoa2 = sums.zoa_squared();
    std::size_t n = 0;
    grid_.for_each_candidate_row(p, [&](std::uint32_t first, std::uint32_t last) {
        if (perceived.offsets.size() < n + (last - first)) {  // grows to the densest crowd
            perceived.offsets.resize(n + (last - first));
            perceived.directions.resize(n + (last - first));
        }
        for (std::uint32_t k = first; k < last; ++k) {
            const Vec2 offset = slots_.positions[k] - p;
            const double d2 = offset.squaredNorm();
            perceived.offsets[n] = offset;
            perceived.directions[n] = slots_.directions[k];
            n += (d2 < zoa2) & (d2 != 0.0);
        }
    });
    sums.add_in_range({perceived.offsets.data(), n}, {perceived.directions.data(), n});
}

void Simulation::decide(std::size_t begin, std::size_t end) {
    const SwarmDef& swarm = scenario_.swarm;
    Perceived perceived;
    // In slot order, reading the slot copies, so that consecutive robots read the same
    // neighbouring cells from cache; each robot's decision depends on the previous state only,
    // so the order cannot change it.
    for (std::size_t q = begin; q < end; ++q) {
        const std::uint32_t i = slots_.robot[q];
        const Vec2& p = slots_.positions[q];
        const Vec2& dir = slots_.directions[q];
        const ZoneRadii radii = scaled(swarm.zones, slots_.zone_scale[q]);
        ZoneSums sums(dir, radii, cos_half_fov_, blind_in_zor(swarm.combine));
        sense(q, sums, perceived);
        const auto wall = world_.nearest_wall_point(p, radii.zoa);
        const double obstacle_distance = wall ? (p - *wall).norm() : radii.zoa;
        std::optional<Vec2> away;
        if (wall && obstacle_distance < radii.zor && obstacle_distance > 0.0) {
            away = (p - *wall) / obstacle_distance;
        }
        const Combined combined = combine_directions(sums, dir, away, swarm.combine);
        double noise = 0.0;
        if (swarm.noise_rad > 0.0) {
            const RandomKey key{scenario_.seed, state_.tick, i, RandomPurpose::turn_noise_u1};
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
        // Eq. 10 weighs the operator's wish against the swarm's, so it acts only on a tick with
        // an angle command that reaches the robot; otherwise the swarm steers alone (eq. 5). The
        // turning rate bounds the result too: no command turns a robot faster than it can.
        const ManualCommand& command = sent_[group_of(i)];
        const double d_angle = link_               ? deg_to_rad(heard_[i].d_angle_deg)
                               : slots_.link_up[q] ? deg_to_rad(command.d_angle_deg)
                                                   : 0.0;
        const bool hears_angle = d_angle != 0.0;
        decision.commanded = hears_angle;
        decision.alpha = hears_angle
                             ? std::clamp(final_angle(decision.alpha_s, decision.mu, d_angle),
                                          -max_turn_, max_turn_)
                             : decision.alpha_s;
    }
}

void Simulation::act(std::size_t begin, std::size_t end) {
    const SwarmDef& swarm = scenario_.swarm;
    for (std::size_t i = begin; i < end; ++i) {
        RobotState& robot = state_.robots[i];
        robot.heading = wrap_angle(robot.heading + decisions_[i].alpha);
        const ManualCommand& heard = link_           ? heard_[i]
                                     : robot.link_up ? sent_[robot.group]
                                                     : unheard_[robot.group];
        if (heard.d_speed != 0.0) {
            robot.speed = std::clamp(robot.speed * (1.0 + heard.d_speed), swarm.min_speed,
                                     swarm.max_speed);  // eq. 6
        }
        if (heard.d_zones != 0.0) {
            robot.zone_scale = std::clamp(robot.zone_scale * (1.0 + heard.d_zones),
                                          swarm.zone_scale_min, swarm.zone_scale_max);  // eq. 7-9
        }
        // Phase 1 is over: nobody reads the old direction any more.
        directions_[i] = unit_from_heading(robot.heading);
        const Vec2 delta = directions_[i] * (robot.speed * scenario_.dt);
        const Motion motion = world_.move_disc(robot.position, delta, swarm.robot_radius);
        moved_to_[i] = motion.end;
        wall_touch_[i] = motion.touching;
    }
}

void Simulation::settle(std::size_t begin, std::size_t end) {
    const double radius = scenario_.swarm.robot_radius;
    const bool solid = options_.solid_robots;
    for (std::size_t i = begin; i < end; ++i) {
        RobotState& robot = state_.robots[i];
        robot.position = moved_to_[i];
        const bool pushed = solid && contacts_.moved()[i];
        const bool wall = pushed ? world_.touches_wall(robot.position, radius) : wall_touch_[i];
        began_wall_[i] = wall && !robot.touching_wall;
        robot.touching_wall = wall;
        robot.touching_robot = solid && contacts_.touching()[i];
    }
}

void Simulation::step(const ManualCommand& command) {
    const AddressedCommand everyone{command, std::nullopt};
    step(std::span(&everyone, 1));
}

void Simulation::step(std::span<const AddressedCommand> commands) {
    // A group's first command is taken as it is: merging it with nothing would round it.
    std::fill(sent_.begin(), sent_.end(), ManualCommand{});
    given_.assign(sent_.size(), 0);
    for (const AddressedCommand& c : commands) {
        const auto take = [&](std::size_t g) {
            sent_[g] = given_[g] ? merge_commands(sent_[g], c.command) : c.command;
            given_[g] = 1;
        };
        if (c.group) {
            take(static_cast<std::size_t>(*c.group));
            continue;
        }
        for (std::size_t g = 0; g < sent_.size(); ++g)
            take(g);
    }
    const std::size_t n = state_.robots.size();
    double scale = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        positions_[i] = state_.robots[i].position;
        scale = std::max(scale, state_.robots[i].zone_scale);
    }
    if (options_.search == NeighborSearch::grid) {
        // Over the swarm's extent, not the world's: a small swarm in a huge world stays cheap.
        // With groups, over the world with the largest cell the zones can need: the order in
        // which a robot's neighbours are summed then depends on its neighbourhood alone, so a
        // command to one group never changes another group's bits from afar.
        const double cell =
            (fixed_grids_ ? scenario_.swarm.zone_scale_max : scale) * scenario_.swarm.zones.zoa;
        Box extent = fixed_grids_ ? scenario_.world.bounds : bounding_box(positions_);
        extent.x1 = std::max(extent.x1, extent.x0 + cell);
        extent.y1 = std::max(extent.y1, extent.y0 + cell);
        grid_.rebuild(positions_, extent, cell, options_.parallel_for);
        const auto items = grid_.items();
        slots_.robot.assign(items.begin(), items.end());
    } else {
        slots_.robot.resize(n);
        std::iota(slots_.robot.begin(), slots_.robot.end(), 0u);
    }
    slots_.gather(state_.robots, directions_, options_.parallel_for);
    transmit();
    const ParallelFor& parallel = options_.parallel_for;
    run_ranges(parallel, n, [&](std::size_t b, std::size_t e) { decide(b, e); });
    run_ranges(parallel, n, [&](std::size_t b, std::size_t e) { act(b, e); });
    if (options_.solid_robots) {
        state_.contacts.robot += contacts_.resolve(world_, scenario_.swarm.robot_radius, positions_,
                                                   moved_to_, parallel);
        if (options_.explain_contacts)
            record_contacts_begun();
    }
    run_ranges(parallel, n, [&](std::size_t b, std::size_t e) { settle(b, e); });
    for (std::size_t i = 0; i < n; ++i)
        state_.contacts.wall += began_wall_[i];
    ++state_.tick;
    update_reach();
}

void Simulation::record_contacts_begun() {
    contacts_.began_pairs(scenario_.swarm.robot_radius, positions_, moved_to_, contacts_begun_);
}

bool Simulation::set_link(int robot, bool up) {
    if (robot < 0 || static_cast<std::size_t>(robot) >= state_.robots.size())
        return false;
    state_.robots[static_cast<std::size_t>(robot)].link_up = up;
    update_reach();
    return true;
}

bool Simulation::set_link_conditions(const LinkConditions& conditions) {
    if (!link_)
        return false;
    link_->set_conditions(conditions);
    return true;
}

bool Simulation::restore(const SimulationState& state) {
    if (state.robots.size() != state_.robots.size() ||
        state.link.bursting.size() != state_.link.bursting.size() ||
        std::any_of(state.robots.begin(), state.robots.end(),
                    [&](const RobotState& r) { return r.group >= sent_.size(); }))
        return false;
    state_ = state;
    refresh_directions();
    update_reach();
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
        if (r.group != 0)
            h.add(r.group);
    }
    h.add(state_.contacts.wall);
    h.add(state_.contacts.robot);
    if (link_) {  // only with a link model, so that the hashes of runs without one stay as they
                  // were
        const LinkState& link = state_.link;
        h.add(link.commands_sent);
        for (std::size_t i = 0; i < link.bursting.size(); ++i) {
            h.add(link.bursting[i]);
            h.add(link.recent_losses[i]);
        }
        for (const Packet& p : link.in_flight) {
            h.add(p.arrives);
            h.add(p.robot);
            h.add(p.command.d_speed);
            h.add(p.command.d_zones);
            h.add(p.command.d_angle_deg);
        }
    }
    return h.value();
}

}  // namespace sim
