#include "api_routes.hpp"

#include <nlohmann/json.hpp>

#include "operator_token.hpp"

namespace server {
namespace {

using json = nlohmann::json;

ApiReply json_reply(int status, const json& body) {
    return {status, "application/json", body.dump() + "\n", ""};
}

ApiReply error_reply(int status, const std::string& message) {
    return json_reply(status, {{"error", message}});
}

ApiReply method_not_allowed(const std::string& allow) {
    ApiReply reply = error_reply(405, "method not allowed; use " + allow);
    reply.allow = allow;
    return reply;
}

json status_json(const MissionStatus& s) {
    return {{"id", s.info.id},
            {"name", s.info.name},
            {"scenario", s.info.scenario},
            {"tick_hz", s.info.tick_hz},
            {"seed", s.seed},
            {"tick", s.tick},
            {"time", s.time},
            {"paused", s.paused},
            {"robots", s.robots},
            {"clients", s.clients},
            {"pilot", s.pilot ? json(*s.pilot) : json(nullptr)}};
}

std::string path_of(const std::string& target) {
    return target.substr(0, target.find('?'));
}

bool is_operator(const ApiRequest& request, const Hub& hub) {
    static constexpr std::string_view kBearer = "Bearer ";
    if (!request.authorization.starts_with(kBearer))
        return false;
    return tokens_equal(std::string_view(request.authorization).substr(kBearer.size()),
                        hub.options.operator_token);
}

// POST /api/missions {"scenario": "zigzag" | {...}, "name"?: "...", "seed"?: N}
ApiReply create_mission(const ApiRequest& request, Hub& hub) {
    if (!hub.origins.allows(request.origin))
        return error_reply(403, "origin " + request.origin + " is not allowed");
    if (!is_operator(request, hub))
        return error_reply(401, "needs the operator token: Authorization: Bearer TOKEN");
    const json body = json::parse(request.body, nullptr, false);
    if (!body.is_object())
        return error_reply(400, "body: must be a JSON object");
    for (const auto& [key, value] : body.items()) {
        if (key != "scenario" && key != "name" && key != "seed")
            return error_reply(400, "body." + key + ": unknown field");
    }
    if (!body.contains("scenario"))
        return error_reply(400, "body.scenario: is required (a shipped name or a scenario object)");
    const json& scenario_field = body["scenario"];
    if (body.contains("name") &&
        (!body["name"].is_string() || body["name"].get<std::string>().size() > 64))
        return error_reply(400, "body.name: must be a string of at most 64 bytes");
    if (body.contains("seed") && !body["seed"].is_number_unsigned())
        return error_reply(400, "body.seed: must be an integer >= 0");
    try {
        sim::Scenario scenario;
        if (scenario_field.is_string()) {
            scenario = sim::load_shipped_scenario(scenario_field.get<std::string>());
        } else if (scenario_field.is_object()) {
            scenario = sim::parse_scenario(scenario_field.dump(), "body.scenario");
        } else {
            return error_reply(400, "body.scenario: must be a name or a scenario object");
        }
        if (body.contains("seed"))
            scenario.seed = body["seed"].get<std::uint64_t>();
        auto mission = hub.missions.create(std::move(scenario), body.value("name", std::string()));
        return json_reply(201, status_json(mission->status()));
    } catch (const sim::ScenarioError& e) {
        return error_reply(400, e.what());
    } catch (const MissionRefused& e) {
        return error_reply(e.status, e.what());
    }
}

ApiReply mission_detail(const std::string& id_text, Hub& hub) {
    std::int64_t id = 0;
    try {
        std::size_t used = 0;
        id = std::stoll(id_text, &used);
        if (used != id_text.size())
            throw std::invalid_argument(id_text);
    } catch (const std::exception&) {
        return error_reply(404, "no mission " + id_text);
    }
    const auto mission = hub.missions.find(id);
    if (!mission)
        return error_reply(404, "no mission " + id_text);
    json reply = status_json(mission->status());
    reply["scenario_json"] = json::parse(mission->scenario().source_json, nullptr, false);
    return json_reply(200, reply);
}

}  // namespace

std::optional<ApiReply> handle_api(const ApiRequest& request, Hub& hub) {
    const std::string path = path_of(request.target);
    const bool get = request.method == "GET" || request.method == "HEAD";
    if (path == "/healthz") {
        if (!get)
            return method_not_allowed("GET, HEAD");
        return ApiReply{200, "text/plain; charset=utf-8", "ok\n", ""};
    }
    if (path == "/metrics") {
        if (!get)
            return method_not_allowed("GET, HEAD");
        std::vector<MissionMetrics> missions;
        for (const auto& m : hub.missions.all())
            missions.push_back(m->metrics());
        return ApiReply{200, "text/plain; version=0.0.4; charset=utf-8",
                        render_metrics(hub.metrics, missions), ""};
    }
    if (path == "/api/missions") {
        if (request.method == "POST")
            return create_mission(request, hub);
        if (!get)
            return method_not_allowed("GET, HEAD, POST");
        json list = json::array();
        for (const auto& m : hub.missions.all())
            list.push_back(status_json(m->status()));
        return json_reply(200, list);
    }
    static constexpr std::string_view kMissionPrefix = "/api/missions/";
    if (path.starts_with(kMissionPrefix)) {
        if (!get)
            return method_not_allowed("GET, HEAD");
        return mission_detail(path.substr(kMissionPrefix.size()), hub);
    }
    if (path == "/api" || path.starts_with("/api/"))
        return error_reply(404, "no API route " + path);
    return std::nullopt;
}

}  // namespace server
