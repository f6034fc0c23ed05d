#include "proto/messages.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "json_text.hpp"
#include "sim/json_fields.hpp"
#include "sim/scenario.hpp"

namespace proto {

std::string role_name(Role role) {
    return nlohmann::json(role).get<std::string>();
}

namespace {

using nlohmann::json;

struct Failure {
    ParseError error;
};

[[noreturn]] void fail(ErrorCode code, std::string message,
                       std::optional<std::int64_t> ref_seq = std::nullopt) {
    throw Failure{{code, std::move(message), ref_seq}};
}

}  // namespace

int json_nesting_depth(std::string_view text) {
    int depth = 0, deepest = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\')
                ++i;
            else if (c == '"')
                in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '{' || c == '[') {
            deepest = std::max(deepest, ++depth);
            if (deepest > kMaxJsonDepth)
                return deepest;
        } else if (c == '}' || c == ']') {
            --depth;
        }
    }
    return deepest;
}

namespace {

// One message's fields: the strict reader with the protocol's words ("unknown field"), the
// choices among the enums' wire names, and the seq of a command once read (an error about a
// command carries it).
class Fields : public sim::JsonFields {
public:
    Fields(const json& j, const std::string& type) : JsonFields(j, type, "field") { get("type"); }

    // Required; true (and read) when it is JSON null.
    bool is_null(const std::string& key) { return get(key).is_null(); }

    // One of `options`, by its name on the wire (NLOHMANN_JSON_SERIALIZE_ENUM above).
    template <class Enum>
    Enum choice(const std::string& key, std::initializer_list<Enum> options) {
        const std::string s = string(key, 32);
        std::string list;
        for (const Enum option : options) {
            const std::string name = json(option).get<std::string>();
            if (s == name)
                return option;
            list += (list.empty() ? "" : ", ") + name;
        }
        JsonFields::fail(key, "must be one of " + list);
    }

    std::optional<std::int64_t> ref_seq;
};

Hello parse_hello(Fields& f) {
    Hello h;
    if (f.has("name"))
        h.name = f.string("name", kMaxNameBytes);
    if (f.has("node"))
        h.node = f.string("node", kMaxNameBytes);
    if (f.has("replay")) {
        h.replay = f.integer("replay", 1);
        h.role = Role::replay;
        if (f.has("token"))  // a study trial's session opens with the operator token alone
            h.token = f.string("token", kMaxTokenBytes);
        f.finish();
        return h;
    }
    if (f.has("role"))
        h.role = f.choice("role", {Role::observer, Role::operator_});
    if (f.has("token"))
        h.token = f.string("token", kMaxTokenBytes);
    if (f.has("mission"))
        h.mission = f.integer("mission", 1);
    f.finish();
    if (h.role == Role::operator_ && !h.token) {
        fail(ErrorCode::bad_value, "hello.token: is required for the operator role");
    }
    return h;
}

Command parse_command(Fields& f) {
    Command c;
    c.seq = f.integer("seq", 0);
    f.ref_seq = c.seq;
    if (f.has("d_speed"))
        c.command.d_speed = f.number("d_speed");
    if (f.has("d_zones"))
        c.command.d_zones = f.number("d_zones");
    if (f.has("d_angle_deg"))
        c.command.d_angle_deg = f.number("d_angle_deg");
    if (f.has("group")) {
        c.group = f.string("group", 64);
        if (!sim::valid_group_name(*c.group))
            fail(ErrorCode::bad_value, "command.group: must be 1-32 of a-z, 0-9, '_' and '-'",
                 c.seq);
    }
    f.finish();
    if (auto problem = sim::validate_command(c.command); !problem.empty()) {
        fail(ErrorCode::bad_value, "command." + problem, c.seq);
    }
    return c;
}

SetLinks parse_set_links(Fields& f) {
    SetLinks s;
    const json& robots = f.get("robots");
    if (!robots.is_array())
        fail(ErrorCode::bad_value, "set_links.robots: must be an array");
    if (robots.size() > kMaxLinkRobots) {
        fail(ErrorCode::bad_value, "set_links.robots: at most 10000 robots");
    }
    for (std::size_t i = 0; i < robots.size(); ++i) {
        if (!robots[i].is_number_integer() || robots[i].get<double>() < 0 ||
            robots[i].get<double>() > kMaxSafeInteger) {
            fail(ErrorCode::bad_value,
                 "set_links.robots[" + std::to_string(i) + "]: must be a robot index");
        }
        s.robots.push_back(robots[i].get<std::int64_t>());
    }
    const json& up = f.get("up");
    if (!up.is_boolean())
        fail(ErrorCode::bad_value, "set_links.up: must be true or false");
    s.up = up.get<bool>();
    f.finish();
    return s;
}

SetLinkConditions parse_set_link_conditions(Fields& f) {
    SetLinkConditions s;
    if (f.has("loss"))
        s.loss = sim::read_packet_loss(f.object("loss"));
    if (f.has("uplink"))
        s.uplink = sim::read_link_delay(f.object("uplink"));
    if (f.has("downlink"))
        s.downlink = sim::read_link_delay(f.object("downlink"));
    f.finish();
    if (!s.loss && !s.uplink && !s.downlink)
        fail(ErrorCode::bad_value, "set_link_conditions: name loss, uplink or downlink");
    return s;
}

GoTo parse_go_to(Fields& f) {
    GoTo g;
    const json& target = f.get("target");
    if (!target.is_null()) {
        if (!target.is_array() || target.size() != 2 || !target[0].is_number() ||
            !target[1].is_number() || !std::isfinite(target[0].get<double>()) ||
            !std::isfinite(target[1].get<double>()))
            fail(ErrorCode::bad_value, "go_to.target: must be [x, y] in m, or null");
        g.target = std::array<double, 2>{target[0].get<double>(), target[1].get<double>()};
    }
    if (f.has("reason")) {
        const std::string reason = f.string("reason", 16);
        if (reason != "arrived" && reason != "cancelled")
            fail(ErrorCode::bad_value, "go_to.reason: must be \"arrived\" or \"cancelled\"");
        if (g.target)
            fail(ErrorCode::bad_value, "go_to.reason: only when the target is null");
        g.reason = reason;
    }
    f.finish();
    return g;
}

ReplayControl parse_replay(Fields& f) {
    ReplayControl r;
    r.action = f.choice("action", {ReplayVerb::play, ReplayVerb::pause, ReplayVerb::seek,
                                   ReplayVerb::speed, ReplayVerb::step});
    if (r.action == ReplayVerb::seek)
        r.tick = f.integer("tick", 0);
    if (r.action == ReplayVerb::speed) {
        r.speed = f.number("speed");
        if (*r.speed < 0.25 || *r.speed > 16) {
            fail(ErrorCode::bad_value, "replay.speed: must be within [0.25, 16]");
        }
    }
    if (r.action == ReplayVerb::step) {
        r.ticks = f.has("ticks") ? f.integer("ticks", -kMaxReplayStep) : 1;
        if (*r.ticks > kMaxReplayStep || *r.ticks == 0) {
            fail(ErrorCode::bad_value, "replay.ticks: must be a non-zero integer within [-" +
                                           std::to_string(kMaxReplayStep) + ", " +
                                           std::to_string(kMaxReplayStep) + "]");
        }
    }
    f.finish();
    return r;
}

Focus parse_focus(Fields& f) {
    Focus focus;
    if (!f.is_null("robot"))
        focus.robot = f.integer("robot", 0);
    f.finish();
    return focus;
}

View parse_view(Fields& f) {
    View v;
    if (f.is_null("rect")) {
        f.finish();
        return v;
    }
    const json& rect = f.array("rect");
    if (rect.size() != 4 || !std::all_of(rect.begin(), rect.end(), [](const json& x) {
            return x.is_number() && std::abs(x.get<double>()) <= kMaxViewCoordinate;
        })) {
        fail(ErrorCode::bad_value, "view.rect: must be [x0, y0, x1, y1], numbers within +-1e7 m");
    }
    ViewRequest r;
    r.x0 = rect[0].get<double>();
    r.y0 = rect[1].get<double>();
    r.x1 = rect[2].get<double>();
    r.y1 = rect[3].get<double>();
    if (!(r.x0 < r.x1 && r.y0 < r.y1))
        fail(ErrorCode::bad_value, "view.rect: must have x0 < x1 and y0 < y1");
    const json& pixels = f.array("pixels");
    const auto in_range = [](const json& x) {
        return x.is_number_integer() && x.get<double>() >= kMinViewPixels &&
               x.get<double>() <= kMaxViewPixels;
    };
    if (pixels.size() != 2 || !in_range(pixels[0]) || !in_range(pixels[1])) {
        fail(ErrorCode::bad_value, "view.pixels: must be [width, height], integers within [" +
                                       std::to_string(kMinViewPixels) + ", " +
                                       std::to_string(kMaxViewPixels) + "]");
    }
    r.width_px = pixels[0].get<int>();
    r.height_px = pixels[1].get<int>();
    f.finish();
    v.view = r;
    return v;
}

ClientMessage parse_fields(Fields& f, const std::string& type) {
    if (type == "hello")
        return parse_hello(f);
    if (type == "command")
        return parse_command(f);
    if (type == "take_control" || type == "release_control") {
        f.finish();
        if (type == "take_control")
            return TakeControl{};
        return ReleaseControl{};
    }
    if (type == "set_links")
        return parse_set_links(f);
    if (type == "set_link_conditions")
        return parse_set_link_conditions(f);
    if (type == "go_to")
        return parse_go_to(f);
    if (type == "mission") {
        const auto verb =
            f.choice("action", {MissionVerb::pause, MissionVerb::resume, MissionVerb::reset});
        f.finish();
        return MissionAction{verb};
    }
    if (type == "replay")
        return parse_replay(f);
    if (type == "ping") {
        Ping p{f.number("t")};
        f.finish();
        return p;
    }
    if (type == "focus")
        return parse_focus(f);
    if (type == "view")
        return parse_view(f);
    fail(ErrorCode::unknown_type, "unknown type \"" + type.substr(0, 32) + "\"");
}

ClientMessage parse_object(const json& j) {
    if (!j.contains("type"))
        fail(ErrorCode::unknown_type, "type: is required");
    if (!j["type"].is_string())
        fail(ErrorCode::unknown_type, "type: must be a string");
    const std::string type = j["type"].get<std::string>();
    Fields f(j, type);
    try {
        return parse_fields(f, type);
    } catch (const sim::JsonFieldError& e) {
        fail(ErrorCode::bad_value, e.text(), f.ref_seq);
    }
}

}  // namespace

ParseResult parse_client_message(std::string_view text) noexcept {
    try {
        if (text.size() > kMaxTextMessageBytes) {
            return ParseError{ErrorCode::too_large,
                              "message is " + std::to_string(text.size()) +
                                  " bytes; the limit is " + std::to_string(kMaxTextMessageBytes),
                              std::nullopt};
        }
        if (json_nesting_depth(text) > kMaxJsonDepth) {
            return ParseError{ErrorCode::bad_json, "nested deeper than 8 levels", std::nullopt};
        }
        const json j = json::parse(text, nullptr, false);
        if (j.is_discarded())
            return ParseError{ErrorCode::bad_json, "not valid JSON", std::nullopt};
        if (!j.is_object())
            return ParseError{ErrorCode::bad_json, "must be a JSON object", std::nullopt};
        return parse_object(j);
    } catch (const Failure& f) {
        return f.error;
    } catch (const std::exception& e) {
        return ParseError{ErrorCode::bad_json, std::string("cannot parse: ") + e.what(),
                          std::nullopt};
    }
}

std::string encode_client_message(const ClientMessage& message) {
    json j;
    std::visit(
        [&](const auto& m) {
            using T = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<T, Hello>) {
                j["type"] = "hello";
                if (m.name)
                    j["name"] = *m.name;
                if (m.node)
                    j["node"] = *m.node;
                if (m.replay) {
                    j["replay"] = *m.replay;
                } else {
                    j["role"] = m.role;
                    if (m.token)
                        j["token"] = *m.token;
                    if (m.mission)
                        j["mission"] = *m.mission;
                }
            } else if constexpr (std::is_same_v<T, Command>) {
                j = {{"type", "command"},
                     {"seq", m.seq},
                     {"d_speed", number(m.command.d_speed)},
                     {"d_zones", number(m.command.d_zones)},
                     {"d_angle_deg", number(m.command.d_angle_deg)}};
                if (m.group)
                    j["group"] = *m.group;
            } else if constexpr (std::is_same_v<T, TakeControl>) {
                j["type"] = "take_control";
            } else if constexpr (std::is_same_v<T, ReleaseControl>) {
                j["type"] = "release_control";
            } else if constexpr (std::is_same_v<T, SetLinks>) {
                j = {{"type", "set_links"}, {"robots", m.robots}, {"up", m.up}};
            } else if constexpr (std::is_same_v<T, SetLinkConditions>) {
                const json all = json::parse(sim::link_conditions_json(
                    {m.loss.value_or(sim::PacketLoss{}), m.uplink.value_or(sim::LinkDelay{}),
                     m.downlink.value_or(sim::LinkDelay{})}));
                j["type"] = "set_link_conditions";
                if (m.loss)
                    j["loss"] = all["loss"];
                if (m.uplink)
                    j["uplink"] = all["uplink"];
                if (m.downlink)
                    j["downlink"] = all["downlink"];
            } else if constexpr (std::is_same_v<T, GoTo>) {
                j = {{"type", "go_to"},
                     {"target", m.target ? json{number((*m.target)[0]), number((*m.target)[1])}
                                         : json(nullptr)}};
                if (m.reason)
                    j["reason"] = *m.reason;
            } else if constexpr (std::is_same_v<T, MissionAction>) {
                j = {{"type", "mission"}, {"action", m.action}};
            } else if constexpr (std::is_same_v<T, ReplayControl>) {
                j = {{"type", "replay"}, {"action", m.action}};
                if (m.tick)
                    j["tick"] = *m.tick;
                if (m.speed)
                    j["speed"] = number(*m.speed);
                if (m.ticks)
                    j["ticks"] = *m.ticks;
            } else if constexpr (std::is_same_v<T, Focus>) {
                j = {{"type", "focus"}, {"robot", m.robot ? json(*m.robot) : json(nullptr)}};
            } else if constexpr (std::is_same_v<T, View>) {
                j = {{"type", "view"}, {"rect", nullptr}};
                if (m.view) {
                    const ViewRequest& r = *m.view;
                    j["rect"] = {number(r.x0), number(r.y0), number(r.x1), number(r.y1)};
                    j["pixels"] = {r.width_px, r.height_px};
                }
            } else {
                j = {{"type", "ping"}, {"t", number(m.t)}};
            }
        },
        message);
    return dump(j);
}

}  // namespace proto
