#include <algorithm>

#include "scenario_fields.hpp"

namespace sim {
namespace scenario_fields {
namespace {

// A spawn (`path`: "swarm.spawn" or a group's): {"box": [x0, y0, x1, y1]} or
// {"points": [[x, y], ...]}, one point a robot of `count`.
void read_spawn(JsonFields spawn, const std::string& path, int count, const Box& bounds, Box& box,
                std::vector<Vec2>& points_out) {
    if (spawn.has("box") == spawn.has("points"))
        fail(path, "must have exactly one of \"box\" or \"points\"");
    if (spawn.has("box")) {
        box = read_box(spawn.get("box"), path + ".box");
        if (!box_inside(box, bounds))
            fail(path + ".box", "must lie inside world.bounds");
    } else {
        const json& points = spawn.array("points");
        if (points.size() != static_cast<std::size_t>(count)) {
            fail(path + ".points", "must have one point a robot (" + std::to_string(count) +
                                       "), got " + std::to_string(points.size()));
        }
        for (std::size_t i = 0; i < points.size(); ++i) {
            const auto point_path = index_path(path + ".points", i);
            const auto n = numbers(points[i], point_path, 2);
            if (!bounds.contains({n[0], n[1]}))
                fail(point_path, "must lie inside world.bounds");
            points_out.emplace_back(n[0], n[1]);
        }
        box = bounding_box(points_out);
    }
    spawn.finish();
}

std::optional<double> read_heading(JsonFields& f, const std::string& key,
                                   std::optional<double> fallback) {
    if (!f.has(key))
        return fallback;
    const json& h = f.get(key);
    if (h.is_string() && h.get<std::string>() == "random")
        return std::nullopt;
    return f.number(key, -360, 360);
}

// swarm.groups: [{"name", "count", "spawn", "heading_deg"?}, ...], their counts adding up to the
// swarm's; the swarm's spawn is then their spawns' bounding box.
void read_groups(JsonFields& swarm, const Box& bounds, SwarmDef& def) {
    const json& list = swarm.array("groups");
    if (list.empty() || list.size() > static_cast<std::size_t>(kMaxGroups))
        fail("swarm.groups", "must hold 1 to " + std::to_string(kMaxGroups) + " groups");
    int total = 0;
    for (std::size_t k = 0; k < list.size(); ++k) {
        const std::string path = index_path("swarm.groups", k);
        JsonFields g(list[k], path);
        GroupDef group;
        group.name = g.string("name");
        if (!valid_group_name(group.name))
            fail(path + ".name",
                 "must be 1-32 of a-z, 0-9, '_' and '-', got \"" + group.name.substr(0, 40) + "\"");
        if (std::any_of(def.groups.begin(), def.groups.end(),
                        [&](const GroupDef& other) { return other.name == group.name; }))
            fail(path + ".name", "names another group too: \"" + group.name + "\"");
        group.count = static_cast<int>(g.integer("count", 1));
        read_spawn(g.object("spawn"), path + ".spawn", group.count, bounds, group.spawn,
                   group.spawn_points);
        group.heading_deg = read_heading(g, "heading_deg", def.heading_deg);
        g.finish();
        total += group.count;
        def.groups.push_back(std::move(group));
    }
    if (total != def.count)
        fail("swarm.groups", "the groups' counts add up to " + std::to_string(total) +
                                 ", not swarm.count (" + std::to_string(def.count) + ")");
    def.spawn = def.groups.front().spawn;
    for (const GroupDef& g : def.groups) {
        def.spawn.x0 = std::min(def.spawn.x0, g.spawn.x0);
        def.spawn.y0 = std::min(def.spawn.y0, g.spawn.y0);
        def.spawn.x1 = std::max(def.spawn.x1, g.spawn.x1);
        def.spawn.y1 = std::max(def.spawn.y1, g.spawn.y1);
    }
}

}  // namespace

SwarmDef read_swarm(JsonFields swarm, const Box& bounds) {
    SwarmDef def;
    const double count = swarm.number("count", 1, 1'000'000);
    if (count != std::floor(count))
        fail("swarm.count", "must be a whole number");
    def.count = static_cast<int>(count);
    def.heading_deg = read_heading(swarm, "heading_deg", def.heading_deg);
    if (swarm.has("groups")) {
        if (swarm.has("spawn"))
            fail("swarm.spawn", "must not be given with swarm.groups: each group has its spawn");
        read_groups(swarm, bounds, def);
    } else {
        read_spawn(swarm.object("spawn"), "swarm.spawn", def.count, bounds, def.spawn,
                   def.spawn_points);
    }
    def.min_speed = swarm.number_or("min_speed", def.min_speed, 0, 100);
    def.max_speed = swarm.number_or("max_speed", def.max_speed, 0, 100);
    if (def.max_speed < def.min_speed)
        fail("swarm.max_speed", "must be >= min_speed");
    def.speed = swarm.number_or("speed", def.speed, 0, 100);
    if (def.speed < def.min_speed || def.speed > def.max_speed) {
        fail("swarm.speed", "must be within [min_speed, max_speed], got " + number_text(def.speed));
    }
    def.robot_radius = swarm.number_or("robot_radius", def.robot_radius, 1e-3, 10);
    if (swarm.has("zones")) {
        JsonFields zones = swarm.object("zones");
        def.zones.zor = zones.number("zor", 1e-3, 1000);
        def.zones.zoo = zones.number("zoo", 1e-3, 1000);
        def.zones.zoa = zones.number("zoa", 1e-3, 1000);
        if (def.zones.zoo < def.zones.zor) {
            fail("swarm.zones.zoo", "must be >= zor (" + number_text(def.zones.zor) + "), got " +
                                        number_text(def.zones.zoo));
        }
        if (def.zones.zoa < def.zones.zoo) {
            fail("swarm.zones.zoa", "must be >= zoo (" + number_text(def.zones.zoo) + "), got " +
                                        number_text(def.zones.zoa));
        }
        zones.finish();
    }
    if (swarm.has("zone_scale")) {
        const auto n = numbers(swarm.get("zone_scale"), "swarm.zone_scale", 2);
        if (!(n[0] > 0 && n[0] <= 1 && n[1] >= 1 && n[1] <= 100)) {
            fail("swarm.zone_scale", "must be [min, max] with 0 < min <= 1 <= max <= 100");
        }
        def.zone_scale_min = n[0];
        def.zone_scale_max = n[1];
    }
    def.turn_rate_deg_s = swarm.number_or("turn_rate_deg_s", def.turn_rate_deg_s, 1e-3, 36000);
    def.fov_deg = swarm.number_or("fov_deg", def.fov_deg, 1e-3, 360);
    def.noise_rad = swarm.number_or("noise_rad", def.noise_rad, 0, 10);
    if (swarm.has("combine")) {
        const std::string combine = swarm.string("combine");
        if (combine == "couzin" || combine == "couzin_sums") {
            def.combine = Combination::couzin_sums;
        } else if (combine == "couzin_unit_terms") {
            def.combine = Combination::couzin_unit_terms;
        } else if (combine != "paper") {
            fail("swarm.combine",
                 "must be \"paper\", \"couzin\" (= \"couzin_sums\") or \"couzin_unit_terms\"");
        }
    }
    swarm.finish();
    return def;
}

}  // namespace scenario_fields

bool valid_group_name(const std::string& s) {
    return !s.empty() && s.size() <= 32 && std::all_of(s.begin(), s.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
}

int group_count(const SwarmDef& swarm) {
    return swarm.groups.empty() ? 1 : static_cast<int>(swarm.groups.size());
}

std::string group_name(const SwarmDef& swarm, int index) {
    return swarm.groups.empty() ? "all" : swarm.groups.at(static_cast<std::size_t>(index)).name;
}

std::vector<std::string> group_names(const SwarmDef& swarm) {
    std::vector<std::string> names;
    for (int g = 0; g < group_count(swarm); ++g)
        names.push_back(group_name(swarm, g));
    return names;
}

int group_index(const SwarmDef& swarm, const std::string& name) {
    if (swarm.groups.empty())
        return name == "all" ? 0 : -1;
    for (std::size_t k = 0; k < swarm.groups.size(); ++k) {
        if (swarm.groups[k].name == name)
            return static_cast<int>(k);
    }
    return -1;
}

}  // namespace sim
