#include "live/api/api_routes.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <nlohmann/json.hpp>

#include "db/session_store.hpp"
#include "live/build_id.hpp"
#include "live/operator_access.hpp"
#include "live/transport/request_target.hpp"
#include "review/mcap_export.hpp"
#include "review/session_review.hpp"

namespace server {
namespace {

using json = nlohmann::json;

ApiReply plain_reply(int status, std::string content_type, std::string body) {
    ApiReply reply;
    reply.status = status;
    reply.content_type = std::move(content_type);
    reply.body = std::move(body);
    return reply;
}

}  // namespace

ApiReply api_json(int status, const json& body) {
    return plain_reply(status, "application/json", body.dump() + "\n");
}

ApiReply api_error(int status, const std::string& message) {
    return api_json(status, {{"error", message}});
}

ApiReply api_method_not_allowed(const std::string& allow) {
    ApiReply reply = api_error(405, "method not allowed; use " + allow);
    reply.allow = allow;
    return reply;
}

json mission_status_json(const MissionStatus& s) {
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

namespace {

// A query parameter's value: `fallback` when absent; else it must be a whole number in
// [min, max], or `problem` says so, naming the parameter, the range and what was sent.
constexpr std::int64_t kMaxOffset = std::int64_t{1} << 40;

struct QueryNumber {
    std::int64_t value = 0;
    std::optional<std::string> problem;
};

QueryNumber query_integer(const std::string& target, std::string_view key, std::int64_t fallback,
                          std::int64_t min, std::int64_t max) {
    const auto parsed = RequestTarget::parse(target);
    const auto text = parsed ? parsed->query_value(key) : std::nullopt;
    if (!text)
        return {fallback, std::nullopt};
    const auto value = integer_of(*text);
    if (value && *value >= min && *value <= max)
        return {*value, std::nullopt};
    return {0, std::string(key) + ": must be a whole number in [" + std::to_string(min) + ", " +
                   std::to_string(max) + "], got '" + text->substr(0, 40) + "'"};
}

TokenCheck operator_check(const ApiRequest& request, Hub& hub) {
    static constexpr std::string_view kBearer = "Bearer ";
    const std::string_view presented =
        request.authorization.starts_with(kBearer)
            ? std::string_view(request.authorization).substr(kBearer.size())
            : std::string_view();
    return check_operator_token(hub, presented, TokenVia::api, request.address);
}

// POST /api/missions {"scenario": "zigzag" | {...}, "name"?: "...", "seed"?: N}
ApiReply create_mission(const ApiRequest& request, Hub& hub) {
    if (!hub.allows_origin(request.origin))
        return api_error(403, "origin " + request.origin + " is not allowed");
    if (const auto check = operator_check(request, hub); check == TokenCheck::throttled)
        return api_error(429, token_refusal(hub, check, request.address));
    else if (check != TokenCheck::accepted)
        return api_error(401, "needs the operator token: Authorization: Bearer TOKEN");
    const json body = json::parse(request.body, nullptr, false);
    if (!body.is_object())
        return api_error(400, "body: must be a JSON object");
    for (const auto& [key, value] : body.items()) {
        if (key != "scenario" && key != "name" && key != "seed")
            return api_error(400, "body." + key + ": unknown field");
    }
    if (!body.contains("scenario"))
        return api_error(400, "body.scenario: is required (a shipped name or a scenario object)");
    const json& scenario_field = body["scenario"];
    if (body.contains("name") &&
        (!body["name"].is_string() || body["name"].get<std::string>().size() > 64))
        return api_error(400, "body.name: must be a string of at most 64 bytes");
    if (body.contains("seed") && !body["seed"].is_number_unsigned())
        return api_error(400, "body.seed: must be an integer >= 0");
    try {
        sim::Scenario scenario;
        if (scenario_field.is_string()) {
            scenario = sim::load_shipped_scenario(scenario_field.get<std::string>());
        } else if (scenario_field.is_object()) {
            scenario = sim::parse_scenario(scenario_field.dump(), "body.scenario");
        } else {
            return api_error(400, "body.scenario: must be a name or a scenario object");
        }
        if (body.contains("seed"))
            scenario.seed = body["seed"].get<std::uint64_t>();
        auto mission =
            hub.missions().create(std::move(scenario), body.value("name", std::string()));
        return api_json(201, mission_status_json(mission->status()));
    } catch (const sim::ScenarioError& e) {
        return api_error(400, e.what());
    } catch (const MissionRefused& e) {
        return api_error(e.status, e.what());
    }
}

// A study's trial is shown to the experimenter (the operator token) alone.
ApiReply mission_detail(const std::string& id_text, const ApiRequest& request, Hub& hub) {
    const auto id = parse_id(id_text);
    const auto mission = id ? hub.missions().find(*id) : nullptr;
    if (!mission || (mission->is_trial() && (request.authorization.empty() ||
                                             operator_check(request, hub) != TokenCheck::accepted)))
        return api_error(404, "no mission " + id_text);
    json reply = mission_status_json(mission->status());
    reply["scenario_json"] = json::parse(mission->scenario().source_json, nullptr, false);
    return api_json(200, reply);
}

ApiReply list_sessions(const std::string& target, db::SessionStore& store,
                       db::SessionStore::Which which) {
    const auto offset = query_integer(target, "offset", 0, 0, kMaxOffset);
    const auto limit = query_integer(target, "limit", 50, 1, 500);
    if (offset.problem || limit.problem)
        return api_error(400, offset.problem.value_or(limit.problem.value_or("")));
    const auto page = store.page(offset.value, limit.value, which);
    json sessions = json::array();
    for (const auto& s : page.sessions)
        sessions.push_back(session_json(s));
    return api_json(200, {{"total", page.total},
                          {"offset", offset.value},
                          {"limit", limit.value},
                          {"sessions", sessions}});
}

ApiReply session_detail(std::int64_t id, db::SessionStore& store) {
    auto log = store.load(id);
    if (!log)
        return api_error(404, "no recorded session " + std::to_string(id));
    json reply = session_json(log->session);
    json events = json::array();
    for (const auto& e : log->events) {
        json payload = json::parse(e.payload, nullptr, false);
        events.push_back({{"tick", e.tick}, {"kind", e.kind}, {"payload", payload}});
    }
    json commands = json::array();
    for (const auto& c : log->commands) {
        commands.push_back({{"tick", c.tick},
                            {"seq", c.seq},
                            {"client", c.client},
                            {"d_speed", c.command.d_speed},
                            {"d_zones", c.command.d_zones},
                            {"d_angle_deg", c.command.d_angle_deg}});
    }
    reply["events"] = events;
    reply["commands"] = commands;
    reply["keyframes"] = log->keyframe_ticks.size();
    reply["hashes"] = log->hashes.size();
    reply["scenario_json"] = json::parse(log->session.scenario_json, nullptr, false);
    return api_json(200, reply);
}

// export.csv (every 30 ticks unless ?every=N) or export.mcap (every tick unless ?every=N).
ApiReply session_export(std::int64_t id, const std::string& target, db::SessionStore& store,
                        const std::string& format) {
    const auto every = query_integer(target, "every", format == "mcap" ? 1 : 30, 1, 1000000);
    if (every.problem)
        return api_error(400, *every.problem);
    static std::atomic<int> counter{0};
    const auto file = std::filesystem::temp_directory_path() /
                      ("swarmpilot-export-" + std::to_string(::getpid()) + "-" +
                       std::to_string(counter++) + "." + format);
    const bool found =
        format == "mcap"
            ? export_session_mcap(
                  store, id,
                  {static_cast<int>(every.value), "swarmpilot " + std::string(build_id())}, file)
            : export_session_csv(store, id, static_cast<int>(every.value), file);
    if (!found)
        return api_error(404, "no recorded session " + std::to_string(id));
    ApiReply reply = plain_reply(
        200, format == "mcap" ? "application/octet-stream" : "text/csv; charset=utf-8", "");
    reply.file = file;
    reply.download_name = "session-" + std::to_string(id) + "." + format;
    return reply;
}

// /api/sessions/ID[/series|/export.csv|/export.mcap] against the store.
ApiReply session_route(const std::string& path, const std::string& target, db::SessionStore& store,
                       db::SessionStore::Which which) {
    static constexpr std::string_view kPrefix = "/api/sessions/";
    const std::string rest = path.substr(kPrefix.size());
    const auto slash = rest.find('/');
    const auto id = parse_id(rest.substr(0, slash));
    const std::string tail = slash == std::string::npos ? "" : rest.substr(slash);
    if (!id || (which == db::SessionStore::Which::outside_studies && store.in_study(*id)))
        return api_error(404, "no recorded session " + rest.substr(0, slash));
    if (tail.empty())
        return session_detail(*id, store);
    if (tail == "/series") {
        auto series = session_series(store, *id);
        if (!series)
            return api_error(404, "no recorded session " + std::to_string(*id));
        return plain_reply(200, "application/json", *series + "\n");
    }
    if (tail == "/export.csv")
        return session_export(*id, target, store, "csv");
    if (tail == "/export.mcap")
        return session_export(*id, target, store, "mcap");
    return api_error(404, "no API route " + path);
}

}  // namespace

std::optional<ApiJob> session_api_job(const ApiRequest& request, Hub& hub) {
    const std::string path = path_of(request.target);
    if (path != "/api/sessions" && !path.starts_with("/api/sessions/"))
        return std::nullopt;
    if (!request.is_read())
        return [] { return api_method_not_allowed("GET, HEAD"); };
    // A study's trials are the experimenter's: shown with the operator token alone.
    const auto which =
        !request.authorization.empty() && operator_check(request, hub) == TokenCheck::accepted
            ? db::SessionStore::Which::all
            : db::SessionStore::Which::outside_studies;
    return [path, target = request.target, db_path = hub.options().db_path, which] {
        try {
            db::SessionStore store(db_path);
            if (path == "/api/sessions")
                return list_sessions(target, store, which);
            return session_route(path, target, store, which);
        } catch (const std::exception& e) {
            return api_error(500, std::string("session store: ") + e.what());
        }
    };
}

std::optional<ApiReply> handle_api(const ApiRequest& request, Hub& hub) {
    const std::string path = path_of(request.target);
    const bool get = request.is_read();
    if (path == "/healthz") {
        if (!get)
            return api_method_not_allowed("GET, HEAD");
        return plain_reply(200, "text/plain; charset=utf-8", "ok\n");
    }
    if (path == "/metrics") {
        if (!get)
            return api_method_not_allowed("GET, HEAD");
        std::vector<MissionMetrics> missions;
        for (const auto& m : hub.missions().all())
            missions.push_back(m->metrics());
        const auto r = hub.recorder_stats();
        const RecorderMetrics recorder{r.batches,
                                       r.rows,
                                       r.queued_rows,
                                       r.keyframes_written,
                                       r.keyframes_deferred,
                                       r.max_commit_s,
                                       r.write_errors,
                                       r.sessions_stopped,
                                       r.rows_dropped,
                                       r.sessions_pruned,
                                       r.writing};
        return plain_reply(
            200, "text/plain; version=0.0.4; charset=utf-8",
            render_metrics(hub.metrics(), missions, recorder) + hub.cluster_metrics());
    }
    if (path == "/api/missions") {
        if (request.method == "POST")
            return create_mission(request, hub);
        if (!get)
            return api_method_not_allowed("GET, HEAD, POST");
        json list = json::array();
        for (const auto& m : hub.missions().all()) {
            if (!m->is_trial())  // a study's trial is not the observers' business
                list.push_back(mission_status_json(m->status()));
        }
        return api_json(200, list);
    }
    static constexpr std::string_view kMissionPrefix = "/api/missions/";
    if (path.starts_with(kMissionPrefix)) {
        if (!get)
            return api_method_not_allowed("GET, HEAD");
        return mission_detail(path.substr(kMissionPrefix.size()), request, hub);
    }
    if (path == "/api" || path.starts_with("/api/"))
        return api_error(404, "no API route " + path);
    return std::nullopt;
}

}  // namespace server
