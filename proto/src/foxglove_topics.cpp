#include "proto/foxglove_topics.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "proto/little_endian.hpp"
#include "proto/messages.hpp"
#include "sim/json_fields.hpp"
#include "sim/metrics.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"

namespace proto::foxglove {
namespace {

using nlohmann::json;

// JSON Schemas (draft 2020-12) of the messages, written for swarmpilot from the field lists of
// the Foxglove schemas. Foxglove reads `contentEncoding: base64` to turn a string into bytes.
constexpr std::string_view kTimeSchema =
    R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},)"
    R"("nsec":{"type":"integer","minimum":0,"maximum":999999999}},"required":["sec","nsec"]})";
constexpr std::string_view kVector3Schema =
    R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},)"
    R"("z":{"type":"number"}},"required":["x","y","z"]})";
constexpr std::string_view kQuaternionSchema =
    R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},)"
    R"("z":{"type":"number"},"w":{"type":"number"}},"required":["x","y","z","w"]})";
constexpr std::string_view kColorSchema =
    R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},)"
    R"("b":{"type":"number"},"a":{"type":"number"}},"required":["r","g","b","a"]})";

std::string pose_schema() {
    return R"({"type":"object","properties":{"position":)" + std::string(kVector3Schema) +
           R"(,"orientation":)" + std::string(kQuaternionSchema) +
           R"(},"required":["position","orientation"]})";
}

std::string point_cloud_schema() {
    return R"({"title":"foxglove.PointCloud","description":"The swarm's robots, one point each",)"
           R"("type":"object","properties":{"timestamp":)" +
           std::string(kTimeSchema) + R"(,"frame_id":{"type":"string"},"pose":)" + pose_schema() +
           R"(,"point_stride":{"type":"integer","minimum":0},"fields":{"type":"array","items":)"
           R"({"type":"object","properties":{"name":{"type":"string"},)"
           R"("offset":{"type":"integer","minimum":0},"type":{"type":"integer","minimum":0,)"
           R"("maximum":8}},"required":["name","offset","type"]}},)"
           R"("data":{"type":"string","contentEncoding":"base64"}},)"
           R"("required":["timestamp","frame_id","pose","point_stride","fields","data"]})";
}

std::string scene_update_schema() {
    const std::string line =
        R"({"type":"object","properties":{"type":{"type":"integer","minimum":0,"maximum":2},)"
        R"("pose":)" +
        pose_schema() +
        R"(,"thickness":{"type":"number"},"scale_invariant":{"type":"boolean"},)"
        R"("points":{"type":"array","items":)" +
        std::string(kVector3Schema) + R"(},"color":)" + std::string(kColorSchema) +
        R"(,"colors":{"type":"array","items":)" + std::string(kColorSchema) +
        R"(},"indices":{"type":"array","items":{"type":"integer","minimum":0}}},)"
        R"("required":["type","pose","thickness","scale_invariant","points","color","colors",)"
        R"("indices"]})";
    const std::string empty_list = R"({"type":"array","maxItems":0})";
    std::string entity = R"({"type":"object","properties":{"timestamp":)" +
                         std::string(kTimeSchema) +
                         R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" +
                         std::string(kTimeSchema) +
                         R"(,"frame_locked":{"type":"boolean"},"metadata":{"type":"array",)"
                         R"("items":{"type":"object","properties":{"key":{"type":"string"},)"
                         R"("value":{"type":"string"}},"required":["key","value"]}},)"
                         R"("lines":{"type":"array","items":)" +
                         line + "}";
    for (const char* other :
         {"arrows", "cubes", "spheres", "cylinders", "triangles", "texts", "models"})
        entity += ",\"" + std::string(other) + "\":" + empty_list;
    entity += R"(},"required":["timestamp","frame_id","id","lifetime","frame_locked","metadata",)"
              R"("lines"]})";
    return R"({"title":"foxglove.SceneUpdate","description":"The world: walls, obstacles, goal, )"
           R"(route","type":"object","properties":{"deletions":{"type":"array","items":)"
           R"({"type":"object","properties":{"timestamp":)" +
           std::string(kTimeSchema) +
           R"(,"type":{"type":"integer","minimum":0,"maximum":1},"id":{"type":"string"}},)"
           R"("required":["timestamp","type","id"]}},"entities":{"type":"array","items":)" +
           entity + R"(}},"required":["deletions","entities"]})";
}

constexpr std::string_view kMetricsSchema =
    R"({"title":"swarmpilot.SwarmMetrics","description":"The swarm's figures of one tick",)"
    R"("type":"object","properties":{"tick":{"type":"integer","minimum":0},)"
    R"("time":{"type":"number","description":"s of simulated time"},)"
    R"("mean_mu":{"type":"number","minimum":0},"min_mu":{"type":"number","minimum":0},)"
    R"("polarization":{"type":"number","minimum":0,"maximum":1},)"
    R"("largest_group_fraction":{"type":"number","minimum":0,"maximum":1},)"
    R"("largest_group_tick":{"type":"integer","minimum":0,"description":"the tick )"
    R"(largest_group_fraction is of: live, recomputed every 10 ticks"},)"
    R"("robot_contacts":{"type":"integer","minimum":0,"description":"pairs that began touching, )"
    R"(since the start"},"wall_contacts":{"type":"integer","minimum":0,"description":)"
    R"("robots that began touching a wall, since the start"},)"
    R"("pilot":{"type":["integer","null"],"description":"client id of the pilot"},)"
    R"("paused":{"type":"boolean"}},"required":["tick","time","mean_mu","min_mu",)"
    R"("polarization","largest_group_fraction","largest_group_tick","robot_contacts",)"
    R"("wall_contacts","pilot",)"
    R"("paused"]})";

constexpr std::string_view kEventSchema =
    R"({"title":"swarmpilot.Event","description":"Something that happened in the mission )"
    R"((PROTOCOL.md, event kinds); its fields beside tick and kind","type":"object",)"
    R"("properties":{"tick":{"type":"integer","minimum":0},"kind":{"type":"string"}},)"
    R"("required":["tick","kind"]})";

constexpr std::string_view kCommandsSchema =
    R"({"title":"swarmpilot.Command","description":"A pilot command as recorded: it acts on )"
    R"(`tick`","type":"object","properties":{"tick":{"type":"integer","minimum":0},)"
    R"("seq":{"type":"integer"},"client":{"type":"string"},"d_angle_deg":{"type":"number",)"
    R"("minimum":-45,"maximum":45},"d_speed":{"type":"number","exclusiveMinimum":-1,)"
    R"("exclusiveMaximum":1},"d_zones":{"type":"number","exclusiveMinimum":-1,)"
    R"("exclusiveMaximum":1}},"required":["tick","seq","client","d_angle_deg","d_speed",)"
    R"("d_zones"]})";

// The constant part of every robots message, after its timestamp: the pose (identity, in the
// world frame) and the five float32 fields (foxglove.NumericType FLOAT32 = 7).
constexpr std::string_view kRobotsTail =
    R"(,"frame_id":"world","pose":{"position":{"x":0,"y":0,"z":0},)"
    R"("orientation":{"x":0,"y":0,"z":0,"w":1}},"point_stride":20,"fields":[)"
    R"({"name":"x","offset":0,"type":7},{"name":"y","offset":4,"type":7},)"
    R"({"name":"heading","offset":8,"type":7},{"name":"mu","offset":12,"type":7},)"
    R"({"name":"link","offset":16,"type":7}],"data":")";

json time_json(std::uint64_t ns) {
    return {{"sec", ns / 1000000000u}, {"nsec", ns % 1000000000u}};
}

void append_base64(std::string& out, std::string_view bytes) {
    static constexpr char kDigits[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto byte = [&](std::size_t i) { return static_cast<std::uint8_t>(bytes[i]); };
    std::size_t i = 0;
    out.reserve(out.size() + (bytes.size() + 2) / 3 * 4);
    for (; i + 3 <= bytes.size(); i += 3) {
        const std::uint32_t v = byte(i) << 16 | byte(i + 1) << 8 | byte(i + 2);
        out += kDigits[v >> 18];
        out += kDigits[v >> 12 & 63];
        out += kDigits[v >> 6 & 63];
        out += kDigits[v & 63];
    }
    if (const std::size_t left = bytes.size() - i; left > 0) {
        const std::uint32_t v = byte(i) << 16 | (left == 2 ? byte(i + 1) << 8 : 0);
        out += kDigits[v >> 18];
        out += kDigits[v >> 12 & 63];
        out += left == 2 ? kDigits[v >> 6 & 63] : '=';
        out += '=';
    }
}

json point(double x, double y) {
    return {{"x", x}, {"y", y}, {"z", 0}};
}

json color(double r, double g, double b, double a = 1) {
    return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}

// A SceneEntity of line primitives; `lines` holds (type, points, thickness, color) each.
struct Line {
    int type = 0;  // foxglove.LineType: 0 strip, 1 loop, 2 list
    json points;
    double thickness = 0.1;  // m
    json color;
};

json entity(std::uint64_t ns, const std::string& id, const std::vector<Line>& lines) {
    json list = json::array();
    for (const auto& l : lines) {
        list.push_back({{"type", l.type},
                        {"pose",
                         {{"position", point(0, 0)},
                          {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}}},
                        {"thickness", l.thickness},
                        {"scale_invariant", false},
                        {"points", l.points},
                        {"color", l.color},
                        {"colors", json::array()},
                        {"indices", json::array()}});
    }
    json e = {{"timestamp", time_json(ns)}, {"frame_id", kFrameId},      {"id", id},
              {"lifetime", time_json(0)},  // 0: until replaced
              {"frame_locked", true},       {"metadata", json::array()}, {"lines", list}};
    for (const char* other :
         {"arrows", "cubes", "spheres", "cylinders", "triangles", "texts", "models"})
        e[other] = json::array();
    return e;
}

json box_points(const sim::Box& b) {
    return json::array(
        {point(b.x0, b.y0), point(b.x1, b.y0), point(b.x1, b.y1), point(b.x0, b.y1)});
}

Channel channel(ChannelId id, std::string topic, std::string schema_name, std::string schema) {
    return {id, std::move(topic), "json", std::move(schema_name), std::move(schema), "jsonschema"};
}

}  // namespace

std::vector<Channel> live_channels() {
    return {
        channel(robots, "/swarm/robots", "foxglove.PointCloud", point_cloud_schema()),
        channel(world, "/world", "foxglove.SceneUpdate", scene_update_schema()),
        channel(metrics, "/swarm/metrics", "swarmpilot.SwarmMetrics", std::string(kMetricsSchema)),
        channel(events, "/swarm/events", "swarmpilot.Event", std::string(kEventSchema))};
}

std::vector<Channel> file_channels() {
    auto channels = live_channels();
    channels.push_back(
        channel(commands, "/swarm/commands", "swarmpilot.Command", std::string(kCommandsSchema)));
    return channels;
}

std::uint64_t time_ns(std::uint64_t tick, double dt) {
    return static_cast<std::uint64_t>(std::llround(static_cast<double>(tick) * dt * 1e9));
}

void pack_robot_points(const sim::Simulation& simulation, std::string& out) {
    const auto robots = simulation.robots();
    const auto decisions = simulation.decisions();
    out.resize(robots.size() * kPointStride);
    char* at = out.data();
    for (std::size_t i = 0; i < robots.size(); ++i, at += kPointStride) {
        const float mu = i < decisions.size() ? static_cast<float>(decisions[i].mu) : 0.0f;
        store_le(at, static_cast<float>(robots[i].position.x()));
        store_le(at + 4, static_cast<float>(robots[i].position.y()));
        store_le(at + 8, static_cast<float>(robots[i].heading));
        store_le(at + 12, mu);
        store_le(at + 16, robots[i].link_up ? 1.0f : 0.0f);
    }
}

std::string robots_message(std::string_view points, std::uint64_t ns) {
    std::string out = R"({"timestamp":{"sec":)" + std::to_string(ns / 1000000000u) + R"(,"nsec":)" +
                      std::to_string(ns % 1000000000u) + "}";
    out.reserve(out.size() + kRobotsTail.size() + (points.size() + 2) / 3 * 4 + 2);
    out += kRobotsTail;
    append_base64(out, points);
    out += "\"}";
    return out;
}

std::string world_message(const sim::Scenario& scenario, std::uint64_t ns) {
    const auto& w = scenario.world;
    const json grey = color(0.55, 0.58, 0.62);
    json entities = json::array();
    std::vector<Line> walls = {{1, box_points(w.bounds), 0.1, grey}};
    if (!w.walls.empty()) {
        json points = json::array();
        for (const auto& s : w.walls) {
            points.push_back(point(s.a.x(), s.a.y()));
            points.push_back(point(s.b.x(), s.b.y()));
        }
        walls.push_back({2, points, 0.1, grey});
    }
    entities.push_back(entity(ns, "walls", walls));
    std::vector<Line> obstacles;
    for (const auto& o : w.obstacles) {
        json points = json::array();
        for (const auto& p : o.points)
            points.push_back(point(p.x(), p.y()));
        obstacles.push_back({1, points, 0.1, color(0.85, 0.45, 0.2)});
    }
    entities.push_back(entity(ns, "obstacles", obstacles));
    std::vector<Line> goal;
    if (scenario.goal)
        goal.push_back({1, box_points(*scenario.goal), 0.08, color(0.2, 0.8, 0.35)});
    entities.push_back(entity(ns, "goal", goal));
    std::vector<Line> route;
    if (!scenario.route.empty()) {
        json points = json::array();
        for (const auto& p : scenario.route)
            points.push_back(point(p.position.x(), p.position.y()));
        route.push_back({0, points, 0.05, color(0.3, 0.55, 0.95, 0.8)});
    }
    entities.push_back(entity(ns, "route", route));
    return json{{"deletions", json::array()}, {"entities", entities}}.dump();
}

SwarmSample swarm_sample(const sim::Simulation& simulation,
                         std::optional<double> largest_group_fraction) {
    SwarmSample s;
    s.tick = simulation.tick();
    s.time_ns = time_ns(s.tick, simulation.scenario().dt);
    const auto decisions = simulation.decisions();
    if (simulation.tick() > 0 && !decisions.empty()) {
        double sum = 0, least = decisions[0].mu;
        for (const auto& d : decisions) {
            sum += d.mu;
            least = std::min(least, d.mu);
        }
        s.mean_mu = sum / static_cast<double>(decisions.size());
        s.min_mu = least;
    }
    s.polarization = sim::polarization(simulation.robots());
    s.largest_group_fraction =
        largest_group_fraction
            ? *largest_group_fraction
            : sim::largest_group_fraction(simulation.robots(), simulation.scenario().swarm.zones);
    s.largest_group_tick = s.tick;  // a caller that passed an older value says which tick
    s.robot_contacts = simulation.contacts().robot;
    s.wall_contacts = simulation.contacts().wall;
    return s;
}

std::string metrics_message(const SwarmSample& s) {
    return json{{"tick", s.tick},
                {"time", static_cast<double>(s.time_ns) * 1e-9},
                {"mean_mu", s.mean_mu},
                {"min_mu", s.min_mu},
                {"polarization", s.polarization},
                {"largest_group_fraction", s.largest_group_fraction},
                {"largest_group_tick", s.largest_group_tick},
                {"robot_contacts", s.robot_contacts},
                {"wall_contacts", s.wall_contacts},
                {"pilot", s.pilot ? json(*s.pilot) : json(nullptr)},
                {"paused", s.paused}}
        .dump();
}

std::string event_message(std::uint64_t tick, std::string_view kind, std::string_view fields_json) {
    json fields = json::parse(fields_json, nullptr, false);
    json out = {{"tick", tick}, {"kind", kind}};
    if (fields.is_object()) {
        for (auto& [key, value] : fields.items()) {
            if (key != "tick" && key != "kind" && key != "type")
                out[key] = value;
        }
    }
    return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string command_message(std::uint64_t tick, std::int64_t seq, std::string_view client,
                            const sim::ManualCommand& c) {
    return json{{"tick", tick},         {"seq", seq},
                {"client", client},     {"d_angle_deg", c.d_angle_deg},
                {"d_speed", c.d_speed}, {"d_zones", c.d_zones}}
        .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::variant<Command, std::string> parse_command_payload(std::string_view payload) {
    if (payload.size() > kMaxTextMessageBytes) {
        return "/swarm/command: " + std::to_string(payload.size()) + " bytes, over the limit of " +
               std::to_string(kMaxTextMessageBytes);
    }
    if (json_nesting_depth(payload) > kMaxJsonDepth)
        return std::string("/swarm/command: nested too deeply");
    const json j = json::parse(payload, nullptr, false);
    if (j.is_discarded() || !j.is_object())
        return std::string("/swarm/command: must be a JSON object");
    try {
        sim::JsonFields f(j, "/swarm/command", "field");
        Command teleop;
        sim::ManualCommand& c = teleop.command;
        if (f.has("d_angle_deg"))
            c.d_angle_deg = f.number("d_angle_deg");
        if (f.has("d_speed"))
            c.d_speed = f.number("d_speed");
        if (f.has("d_zones"))
            c.d_zones = f.number("d_zones");
        if (f.has("group")) {
            teleop.group = f.string("group", 64);
            if (!sim::valid_group_name(*teleop.group))
                return std::string("/swarm/command.group: must be 1-32 of a-z, 0-9, '_' and '-'");
        }
        f.finish();
        if (auto problem = sim::validate_command(c); !problem.empty())
            return "/swarm/command." + problem;
        return teleop;
    } catch (const sim::JsonFieldError& e) {
        return e.text();
    }
}

}  // namespace proto::foxglove
