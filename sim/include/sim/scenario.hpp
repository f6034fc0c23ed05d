#pragma once
// Scenario files (ARCHITECTURE.md section 2): the world, the swarm, the controller, the route and
// the goal of one mission, as JSON. Loading is strict: an unknown key, a wrong type or a value out
// of range is a ScenarioError whose message names the key path and the problem, e.g.
// "swarm.zones.zoa: must be >= zoo (1.5), got 1".
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/behavior.hpp"
#include "sim/fuzzy.hpp"
#include "sim/radio_link.hpp"
#include "sim/world.hpp"

namespace sim {

class ScenarioError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A group of the swarm (swarm.groups, sim/scenarios/README.md): robots that a command addresses
// together. Robots are numbered group by group, in the order listed; the model is the same inside
// and across groups (they see, repel and align with one another), only commands tell them apart.
struct GroupDef {
    std::string name;                        // 1-32 of a-z, 0-9, '_', '-'
    int count = 0;                           // robots, >= 1
    Box spawn;                               // robots start uniformly at random in this box
    std::vector<Vec2> spawn_points;          // or here, one a robot, when not empty
    std::optional<double> heading_deg = 90;  // start heading; nullopt: uniformly random
};

inline constexpr int kMaxGroups = 32;

struct SwarmDef {
    int count = 10;  // robots, 1 .. 1,000,000
    Box spawn;       // robots start uniformly at random in this box
    // When not empty, robot i starts at spawn_points[i] instead (m; one a robot, and `spawn` is
    // their bounding box).
    std::vector<Vec2> spawn_points;
    std::optional<double> heading_deg = 90;  // start heading; nullopt: uniformly random
    double speed = 0.5;                      // m/s at the start, within [min_speed, max_speed]
    double min_speed = 0.0;                  // m/s, the lower limit of eq. 6
    double max_speed = 2.0;                  // m/s, the upper limit of eq. 6
    double robot_radius = 0.15;              // m, robots are discs
    ZoneRadii zones;                         // at zone scale 1
    double zone_scale_min = 0.25;            // limits of the zone scale that eq. 7-9 change, and
    double zone_scale_max = 4.0;             // zone_scale_min <= 1 <= zone_scale_max
    double turn_rate_deg_s = 120;            // theta of eq. 5 is turn_rate * dt, > 0
    double fov_deg = 360;                    // field of view, (0, 360]; the rest is blind, behind
    double noise_rad = 0.0;                  // s.d. of the rotational noise per tick, radians, >= 0
    Combination combine = Combination::paper;  // "paper" (eq. 4) or "couzin" (validation)
    // The groups, when the scenario has them (1 .. kMaxGroups; their counts add up to `count`);
    // empty: one group, "all", of every robot, spawned as above.
    std::vector<GroupDef> groups;
};

// How many groups the swarm has (>= 1), and the name of group `index` ("all" without groups).
int group_count(const SwarmDef& swarm);
std::string group_name(const SwarmDef& swarm, int index);
std::vector<std::string> group_names(const SwarmDef& swarm);  // by index
// Whether `name` may name a group: 1-32 of a-z, 0-9, '_' and '-'.
bool valid_group_name(const std::string& name);
// The index of the group called `name`, or -1.
int group_index(const SwarmDef& swarm, const std::string& name);

// Which manual channels a robot with its link down loses: by default all three (a dead radio
// loses everything); `control.lost_channels: ["angle"]` is the paper's literal reading, where a
// failed robot still obeys speed and zone commands. The angle is always lost.
struct ControlDef {
    bool lost_speed = true;
    bool lost_zones = true;
    std::vector<int> failed_links;  // robots whose link is down from the start
    // nullopt: every robot whose link is up hears every command on the tick it is sent.
    std::optional<LinkDef> link;
};

// A point of the operator's route and what the operator wants on the way to it.
struct Waypoint {
    Vec2 position;            // m, inside world.bounds
    double zone_scale = 1.0;  // within swarm.zone_scale
    // m/s, within [min_speed, max_speed]; nullopt: the swarm's starting speed.
    std::optional<double> speed;
    // The way to this point is a narrow passage: the route pilot gathers the swarm, whole and
    // compact, at the point before it, and on the way waits for robots left behind rather than
    // turning back for them.
    bool passage = false;
};

struct Scenario {
    std::string name;
    WorldDef world;
    SwarmDef swarm;
    FuzzyDef fuzzy;
    ControlDef control;
    double dt = 1.0 / 30.0;  // s, (0, 1]
    std::uint64_t seed = 1;
    std::vector<Waypoint> route;
    std::optional<Box> goal;  // the mission is accomplished when every robot is inside
    // s: ... within this much simulated time (nullopt: any time). A budget that an unsteered
    // swarm, wandering, does not meet keeps the manoeuvre a test of the operator.
    std::optional<double> goal_time_limit_s;
    std::string source_json;  // the text it was loaded from (recorded with every session)
};

// Parses scenario JSON. `source` names it in error messages (a file name, say).
Scenario parse_scenario(std::string_view json_text, std::string_view source = "scenario");

// Loads a scenario from a file path, or by name from the shipped scenarios (sim/scenarios, or
// the folder in $SWARMPILOT_SCENARIOS): "zigzag" and "zigzag.json" both find zigzag.json.
Scenario load_scenario(const std::string& path_or_name);

// Loads a shipped scenario by name only (no folders, no paths): for names that come from the
// network.
Scenario load_shipped_scenario(const std::string& name);

// The folder of shipped scenarios.
std::filesystem::path scenario_dir();

}  // namespace sim
