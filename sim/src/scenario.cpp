#include "sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "scenario_fields.hpp"
#include "sim/json_fields.hpp"

namespace sim {
using namespace scenario_fields;
namespace {

using nlohmann::json;

WorldDef read_world(JsonFields world) {
    WorldDef def;
    def.bounds = read_box(world.get("bounds"), world.path_of("bounds"));
    if (world.has("walls")) {
        const json& walls = world.array("walls");
        for (std::size_t i = 0; i < walls.size(); ++i) {
            const auto path = index_path("world.walls", i);
            const auto n = numbers(walls[i], path, 4);
            const Segment s{{n[0], n[1]}, {n[2], n[3]}};
            if ((s.b - s.a).norm() <= 0.0)
                fail(path, "a wall needs two distinct end points");
            def.walls.push_back(s);
        }
    }
    if (world.has("obstacles")) {
        const json& obstacles = world.array("obstacles");
        for (std::size_t i = 0; i < obstacles.size(); ++i) {
            const auto path = index_path("world.obstacles", i);
            JsonFields obstacle(obstacles[i], path);
            Polygon polygon;
            if (obstacle.has("box") == obstacle.has("polygon")) {
                fail(path, "must have exactly one of \"box\" or \"polygon\"");
            }
            if (obstacle.has("box")) {
                const auto n = numbers(obstacle.get("box"), path + ".box", 4);
                if (!(n[2] > 0 && n[3] > 0))
                    fail(path + ".box", "must be [cx, cy, w, h] with w, h > 0");
                const double hx = n[2] / 2, hy = n[3] / 2;
                polygon.points = {{n[0] - hx, n[1] - hy},
                                  {n[0] + hx, n[1] - hy},
                                  {n[0] + hx, n[1] + hy},
                                  {n[0] - hx, n[1] + hy}};
            } else {
                const json& points = obstacle.array("polygon");
                if (points.size() < 3)
                    fail(path + ".polygon", "needs at least 3 points");
                for (std::size_t k = 0; k < points.size(); ++k) {
                    const auto n = numbers(points[k], index_path(path + ".polygon", k), 2);
                    polygon.points.emplace_back(n[0], n[1]);
                }
            }
            obstacle.finish();
            def.obstacles.push_back(std::move(polygon));
        }
    }
    world.finish();
    return def;
}

int term_index(const std::vector<FuzzyTerm>& terms, const json& name, const std::string& path) {
    if (!name.is_string())
        fail(path, "must be a term name");
    for (std::size_t i = 0; i < terms.size(); ++i) {
        if (terms[i].name == name.get<std::string>())
            return static_cast<int>(i);
    }
    fail(path, "no term named \"" + name.get<std::string>() + "\"");
}

std::vector<FuzzyTerm> read_terms(JsonFields node) {
    std::vector<FuzzyTerm> terms;
    // A json object iterates in key order, so term order does not depend on the file's layout.
    for (const auto& key : node.keys()) {
        const auto n = numbers(node.get(key), node.path_of(key), 3);
        terms.push_back({key, {n[0], n[1], n[2]}});
    }
    return terms;
}

FuzzyDef read_fuzzy(JsonFields fuzzy) {
    FuzzyDef def = default_fuzzy();
    if (fuzzy.has("distance"))
        def.distance = read_terms(fuzzy.object("distance"));
    if (fuzzy.has("separation"))
        def.separation = read_terms(fuzzy.object("separation"));
    if (fuzzy.has("integrity"))
        def.integrity = read_terms(fuzzy.object("integrity"));
    if (fuzzy.has("rules")) {
        def.rules.clear();
        const json& rules = fuzzy.array("rules");
        for (std::size_t r = 0; r < rules.size(); ++r) {
            const auto path = index_path("fuzzy.rules", r);
            JsonFields rule(rules[r], path);
            JsonFields condition = rule.object("if");
            FuzzyRule out;
            if (condition.has("distance")) {
                out.distance =
                    term_index(def.distance, condition.get("distance"), path + ".if.distance");
            }
            if (condition.has("separation")) {
                out.separation = term_index(def.separation, condition.get("separation"),
                                            path + ".if.separation");
            }
            condition.finish();
            out.integrity = term_index(def.integrity, rule.get("then"), path + ".then");
            rule.finish();
            def.rules.push_back(out);
        }
    }
    def.mu_max = fuzzy.number_or("mu_max", def.mu_max, 0, 100);
    fuzzy.finish();
    if (auto problem = validate_fuzzy(def); !problem.empty())
        throw ScenarioError(problem);
    return def;
}

LinkDef read_link(JsonFields link, const Box& bounds) {
    LinkDef def;
    const auto base = numbers(link.get("base"), link.path_of("base"), 2);
    def.base = {base[0], base[1]};
    if (!bounds.contains(def.base))
        link.fail("base", "must lie inside world.bounds");
    if (link.has("range_m"))
        def.range_m = link.number("range_m", 1e-3, 1e9);
    def.wall_loss = link.number_or("wall_loss", 1, 0, 1);
    if (link.has("loss"))
        def.loss = read_packet_loss(link.object("loss"));
    if (link.has("uplink"))
        def.uplink = read_link_delay(link.object("uplink"));
    if (link.has("downlink"))
        def.downlink = read_link_delay(link.object("downlink"));
    if (link.has("relay")) {
        JsonFields relay = link.object("relay");
        def.relay = RelayDef{relay.number("range_m", 1e-3, 1e6),
                             relay.number_or("hop_latency_ms", 0, 0, 60000)};
        relay.finish();
    }
    link.finish();
    return def;
}

ControlDef read_control(JsonFields control, int robot_count, const Box& bounds) {
    ControlDef def;
    if (control.has("lost_channels")) {
        const json& channels = control.array("lost_channels");
        def.lost_speed = def.lost_zones = false;  // only what the list names
        bool angle = false;
        for (std::size_t i = 0; i < channels.size(); ++i) {
            const auto path = index_path("control.lost_channels", i);
            const std::string c = channels[i].is_string() ? channels[i].get<std::string>() : "";
            if (c == "angle")
                angle = true;
            else if (c == "speed")
                def.lost_speed = true;
            else if (c == "zones")
                def.lost_zones = true;
            else
                fail(path, "must be \"angle\", \"speed\" or \"zones\"");
        }
        if (!angle)
            fail("control.lost_channels", "must include \"angle\" (a failed link never steers)");
    }
    if (control.has("failed_links")) {
        const json& links = control.array("failed_links");
        std::set<int> seen;
        for (std::size_t i = 0; i < links.size(); ++i) {
            const auto path = index_path("control.failed_links", i);
            if (!links[i].is_number_integer())
                fail(path, "must be a robot index");
            const auto robot = links[i].get<long long>();
            if (robot < 0 || robot >= robot_count) {
                fail(path, "robot " + std::to_string(robot) + " does not exist (swarm.count is " +
                               std::to_string(robot_count) + ")");
            }
            if (!seen.insert(static_cast<int>(robot)).second)
                fail(path, "listed twice");
            def.failed_links.push_back(static_cast<int>(robot));
        }
    }
    if (control.has("link"))
        def.link = read_link(control.object("link"), bounds);
    control.finish();
    return def;
}

// A waypoint's position and zone scale, checked against the world and the swarm's limits.
Waypoint checked_waypoint(const std::vector<double>& at, double zone_scale, const Scenario& s,
                          const std::string& at_path, const std::string& scale_path) {
    if (!s.world.bounds.contains({at[0], at[1]}))
        fail(at_path, "must lie inside world.bounds");
    if (zone_scale < s.swarm.zone_scale_min || zone_scale > s.swarm.zone_scale_max)
        fail(scale_path, "zone scale must be within swarm.zone_scale");
    Waypoint w;
    w.position = {at[0], at[1]};
    w.zone_scale = zone_scale;
    return w;
}

// {"at": [x, y], "zone_scale"?, "speed"?, "passage"?}
Waypoint read_waypoint_object(const json& v, const std::string& path, const Scenario& s) {
    JsonFields fields(v, path);
    const auto at = numbers(fields.get("at"), fields.path_of("at"), 2);
    Waypoint w = checked_waypoint(at, fields.number_or("zone_scale", 1.0, 0, 1e6), s,
                                  fields.path_of("at"), fields.path_of("zone_scale"));
    if (fields.has("speed")) {
        w.speed = fields.number("speed", s.swarm.min_speed, s.swarm.max_speed);
    }
    if (fields.has("passage")) {
        const json& passage = fields.get("passage");
        if (!passage.is_boolean())
            fields.fail("passage", "must be true or false");
        w.passage = passage.get<bool>();
    }
    fields.finish();
    return w;
}

std::vector<Waypoint> read_route(const json& route, const Scenario& s) {
    if (!route.is_array())
        fail("route", "must be an array of waypoints");
    std::vector<Waypoint> out;
    for (std::size_t i = 0; i < route.size(); ++i) {
        const auto path = index_path("route", i);
        if (route[i].is_object()) {
            out.push_back(read_waypoint_object(route[i], path, s));
            continue;
        }
        if (!route[i].is_array())
            fail(path, "must be [x, y, zone_scale] or {\"at\": [x, y], ...}");
        const auto n = numbers(route[i], path, 3);
        out.push_back(checked_waypoint(n, n[2], s, path, index_path(path, 2)));
    }
    if (!out.empty() && out.front().passage)
        fail("route[0].passage", "the first waypoint has no way to it; the swarm starts there");
    return out;
}

}  // namespace

Scenario parse_scenario(std::string_view json_text, std::string_view source) {
    try {
        json root;
        try {
            root = json::parse(json_text);
        } catch (const json::parse_error& e) {
            throw ScenarioError(std::string("not valid JSON: ") + e.what());
        }
        Scenario s;
        JsonFields top(root, "");
        s.name = top.string("name");
        if (s.name.empty() || s.name.size() > 64)
            fail("name", "must be 1 to 64 characters");
        s.world = read_world(top.object("world"));
        s.swarm = read_swarm(top.object("swarm"), s.world.bounds);
        s.fuzzy = top.has("fuzzy") ? read_fuzzy(top.object("fuzzy")) : default_fuzzy();
        s.control = top.has("control")
                        ? read_control(top.object("control"), s.swarm.count, s.world.bounds)
                        : ControlDef{};
        if (top.has("sim")) {
            JsonFields simulation = top.object("sim");
            s.dt = simulation.number_or("dt", s.dt, 1e-4, 1.0);
            const double seed = simulation.number_or("seed", 1, 0, 9007199254740991.0);
            if (seed != std::floor(seed))
                fail("sim.seed", "must be a whole number");
            s.seed = static_cast<std::uint64_t>(seed);
            simulation.finish();
        }
        if (top.has("route"))
            s.route = read_route(top.get("route"), s);
        if (top.has("goal")) {
            JsonFields goal = top.object("goal");
            s.goal = read_box(goal.get("box"), "goal.box");
            if (!box_inside(*s.goal, s.world.bounds))
                fail("goal.box", "must lie inside world.bounds");
            if (goal.has("time_limit_s"))
                s.goal_time_limit_s = goal.number("time_limit_s", 1e-3, 86400);
            goal.finish();
        }
        top.finish();
        s.source_json = std::string(json_text);
        return s;
    } catch (const ScenarioError& e) {
        throw ScenarioError(std::string(source) + ": " + e.what());
    } catch (const JsonFieldError& e) {
        throw ScenarioError(std::string(source) + ": " + e.text());
    } catch (const json::exception& e) {
        throw ScenarioError(std::string(source) + ": " + e.what());
    }
}

std::filesystem::path scenario_dir() {
    if (const char* env = std::getenv("SWARMPILOT_SCENARIOS"))
        return env;
    return SWARM_SCENARIO_DIR;
}

namespace {

std::filesystem::path shipped_path(const std::string& name) {
    std::filesystem::path path = scenario_dir() / name;
    if (path.extension() != ".json")
        path += ".json";
    return path;
}

Scenario load_file(const std::filesystem::path& path, const std::string& asked) {
    std::ifstream in(path, std::ios::binary);
    if (!in || !std::filesystem::is_regular_file(path)) {
        throw ScenarioError(asked + ": no such scenario file (nor a shipped scenario in " +
                            scenario_dir().string() + ")");
    }
    std::ostringstream text;
    text << in.rdbuf();
    if (text.str().size() > 4 * 1024 * 1024)
        throw ScenarioError(path.string() + ": larger than 4 MiB");
    return parse_scenario(text.str(), path.string());
}

}  // namespace

Scenario load_scenario(const std::string& path_or_name) {
    const std::filesystem::path path(path_or_name);
    return load_file(std::filesystem::is_regular_file(path) ? path : shipped_path(path_or_name),
                     path_or_name);
}

Scenario load_shipped_scenario(const std::string& name) {
    if (name.empty() || name.find_first_of("/\\") != std::string::npos || name.starts_with(".")) {
        throw ScenarioError("'" + name + "' is not a shipped scenario name");
    }
    return load_file(shipped_path(name), name);
}

}  // namespace sim
