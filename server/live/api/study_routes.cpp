#include "live/api/study_routes.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <variant>

#include "db/study_store.hpp"
#include "live/api/api_routes.hpp"
#include "live/api/study_context.hpp"
#include "live/operator_access.hpp"
#include "live/transport/request_target.hpp"
#include "study/study_export.hpp"
#include "study/study_records.hpp"
#include "study/trial_plan.hpp"

namespace server {
namespace {

using json = nlohmann::json;

// /api/studies[/ID[/ACTION[/NAME]]]
struct StudyPath {
    std::optional<std::int64_t> id;
    std::string action, name;
};

std::optional<StudyPath> parse_study_path(const std::string& path) {
    static constexpr std::string_view kRoot = "/api/studies";
    if (path == kRoot)
        return StudyPath{};
    if (!path.starts_with(std::string(kRoot) + "/"))
        return std::nullopt;
    std::vector<std::string> parts;
    std::string rest = path.substr(kRoot.size() + 1);
    for (std::size_t at = 0; at <= rest.size();) {
        const auto slash = std::min(rest.find('/', at), rest.size());
        parts.push_back(rest.substr(at, slash - at));
        at = slash + 1;
    }
    StudyPath p;
    p.id = parse_id(parts[0]);
    if (!p.id || parts.size() > 3)
        return StudyPath{std::nullopt, "?", ""};
    p.action = parts.size() > 1 ? parts[1] : "";
    p.name = parts.size() > 2 ? parts[2] : "";
    return p;
}

// --- the experimenter's view
// ----------------------------------------------------------------------

json trial_json(const db::TrialRecord& t) {
    auto text = [](const std::optional<std::string>& s) { return s ? json(*s) : json(nullptr); };
    return {{"trial", t.id},
            {"position", t.position},
            {"attempt", t.attempt},
            {"state", t.state},
            {"end_reason", text(t.end_reason)},
            {"abort_reason", text(t.abort_reason)},
            {"session", t.session_id ? json(*t.session_id) : json(nullptr)},
            {"started_at", t.started_at},
            {"ended_at", text(t.ended_at)}};
}

json study_summary(StudyContext& c, const db::StudyRecord& s) {
    const auto participants = c.store.participants(s.id);
    const auto completed = std::count_if(participants.begin(), participants.end(),
                                         [](const auto& p) { return p.completed_at; });
    return {{"id", s.id},
            {"name", s.name},
            {"protocol_hash", s.protocol_hash},
            {"created_at", s.created_at},
            {"participants", participants.size()},
            {"completed", completed}};
}

json study_detail(StudyContext& c, const db::StudyRecord& s) {
    const auto protocol = protocol_of(s);
    json detail = study_summary(c, s);
    detail["title"] = protocol.title;
    detail["invitation"] = "/?study=" + std::to_string(s.id) + "&k=" + s.link_token;
    json people = json::array();
    for (const auto& p : c.store.participants(s.id)) {
        const auto progress = progress_of(c.store, protocol, p);
        json trials = json::array();
        for (const auto& t : c.store.trials(p.id)) {
            json j = trial_json(t);
            if (t.state == "flying") {
                const auto mission = c.hub.trial_flights().mission_of(t.id);
                j["mission"] = mission ? json(*mission) : json(nullptr);
            }
            trials.push_back(j);
        }
        people.push_back(
            {{"pid", p.pid},
             {"group",
              protocol.between
                  ? json(protocol.between->groups[static_cast<std::size_t>(p.group_index)].name)
                  : json(nullptr)},
             {"plan", json::parse(p.plan_json)},
             {"done", progress.done},
             {"step", step_name(next_step(c.store, protocol, p).kind)},
             {"consent_at", p.consent_at ? json(*p.consent_at) : json(nullptr)},
             {"completed_at", p.completed_at ? json(*p.completed_at) : json(nullptr)},
             {"trials", trials}});
    }
    detail["participant_list"] = people;
    return detail;
}

// The trial that `body` names, of study `s`: the record, or the error reply.
std::variant<ApiReply, db::TrialRecord> trial_of(StudyContext& c, const db::StudyRecord& s,
                                                 const json& body) {
    const json trial = body.value("trial", json()), reason = body.value("reason", json());
    if (!trial.is_number_integer())
        return api_error(400, "trial: must be a trial's id");
    if (!reason.is_string() || reason.get<std::string>().empty() ||
        reason.get<std::string>().size() > 500)
        return api_error(400, "reason: must say why, in 1-500 bytes");
    const auto record = c.store.trial(trial.get<std::int64_t>());
    bool ours = false;
    if (record) {
        for (const auto& p : c.store.participants(s.id))
            ours = ours || p.id == record->participant_id;
    }
    if (!ours)
        return api_error(404, "trial: no trial " + trial.dump() + " in this study");
    return *record;
}

// A done trial flown again, with the reason (studies/README.md).
ApiReply redo_trial(StudyContext& c, const db::StudyRecord& s, const json& body) {
    auto found = trial_of(c, s, body);
    if (auto* refused = std::get_if<ApiReply>(&found))
        return *refused;
    const auto& record = std::get<db::TrialRecord>(found);
    try {
        c.store.redo_trial(record.id, body["reason"].get<std::string>());
    } catch (const db::StudyConflict& e) {
        return api_error(409, std::string("trial: ") + e.what());
    }
    return api_json(200, trial_json(*c.store.trial(record.id)));
}

ApiReply abort_trial(StudyContext& c, const db::StudyRecord& s, const json& body) {
    auto found = trial_of(c, s, body);
    if (auto* refused = std::get_if<ApiReply>(&found))
        return *refused;
    const auto& record = std::get<db::TrialRecord>(found);
    try {
        c.store.end_trial(record.id, "aborted", "aborted", body["reason"].get<std::string>());
    } catch (const db::StudyConflict& e) {
        return api_error(409, std::string("trial: ") + e.what());
    }
    if (const auto mission = c.hub.trial_flights().mission_of(record.id))
        if (const auto m = c.hub.missions().find(*mission))
            m->abort_trial("aborted");
    return api_json(200, trial_json(*c.store.trial(record.id)));
}

// Another order of the same trials for a participant who has not begun (studies/README.md).
ApiReply override_plan(StudyContext& c, const db::StudyRecord& s, const json& body) {
    const json pid = body.value("pid", json()), plan = body.value("plan", json());
    if (!pid.is_string() || !plan.is_array())
        return api_error(400, "pid, plan: the participant's id and their trials in the new order");
    const auto participant = c.store.participant(s.id, pid.get<std::string>());
    if (!participant)
        return api_error(404, "pid: no such participant in this study");
    const auto protocol = protocol_of(s);
    const auto current = parse_plan(protocol, participant->plan_json);
    const auto replaced = parse_plan(protocol, plan.dump(), &current);
    try {
        c.store.override_plan(participant->id, plan_json(protocol, replaced));
    } catch (const db::StudyConflict& e) {
        return api_error(409, std::string("plan: ") + e.what());
    }
    return api_json(
        200, {{"pid", participant->pid}, {"plan", json::parse(plan_json(protocol, replaced))}});
}

ApiReply export_file(StudyContext& c, const db::StudyRecord& s, const std::string& name) {
    db::SessionStore sessions(c.hub.options().db_path);
    const auto protocol = protocol_of(s);
    const auto data = study_data(sessions, c.store, s, protocol);
    for (auto& [file, text] : study_export_files(c.store, s, protocol, data)) {
        if (file != name)
            continue;
        ApiReply reply;
        reply.content_type =
            name.ends_with(".json") ? "application/json" : "text/csv; charset=utf-8";
        reply.body = std::move(text);
        reply.download_name = "study-" + std::to_string(s.id) + "-" + name;
        return reply;
    }
    return api_error(404, "no export file " + name.substr(0, 64));
}

// The experimenter's routes, with the operator token.
ApiReply experimenter_route(StudyContext& c, const StudyPath& path, const ApiRequest& request) {
    if (request.method != "GET" && request.method != "HEAD" && !c.hub.allows_origin(request.origin))
        return api_error(403, "origin " + request.origin + " is not allowed");
    static constexpr std::string_view kBearer = "Bearer ";
    const std::string_view presented =
        request.authorization.starts_with(kBearer)
            ? std::string_view(request.authorization).substr(kBearer.size())
            : std::string_view();
    const auto check = check_operator_token(c.hub, presented, TokenVia::api, request.address);
    if (check == TokenCheck::throttled)
        return api_error(429, token_refusal(c.hub, check, request.address));
    if (check != TokenCheck::accepted)
        return api_error(401, "needs the operator token: Authorization: Bearer TOKEN");
    if (!path.id) {
        if (!request.is_read())
            return api_method_not_allowed("GET, HEAD");
        json list = json::array();
        for (const auto& s : c.store.studies())
            list.push_back(study_summary(c, s));
        return api_json(200, list);
    }
    const auto study = c.store.study(*path.id);
    if (!study)
        return api_error(404, "no study " + std::to_string(*path.id));
    const json body =
        request.is_read() ? json::object() : json::parse(request.body, nullptr, false);
    if (!body.is_object())
        return api_error(400, "body: must be a JSON object");
    if (path.action.empty())
        return request.is_read() ? api_json(200, study_detail(c, *study))
                                 : api_method_not_allowed("GET, HEAD");
    if (path.action == "export")
        return request.is_read() ? export_file(c, *study, path.name)
                                 : api_method_not_allowed("GET, HEAD");
    if (request.method != "POST")
        return api_method_not_allowed("POST");
    if (path.action == "abort")
        return abort_trial(c, *study, body);
    if (path.action == "redo")
        return redo_trial(c, *study, body);
    if (path.action == "plan")
        return override_plan(c, *study, body);
    const json pid = body.value("pid", json(""));
    if (!pid.is_string())
        return api_error(400, "pid: must be a string");
    bool joined = false;
    const auto p =
        admit_participant(c.store, *study, protocol_of(*study), pid.get<std::string>(), &joined);
    if (!joined)
        return api_error(409, "pid: " + p.pid + " is a participant already");
    return api_json(
        201, {{"pid", p.pid},
              {"key", p.secret},
              {"invitation", "/?study=" + std::to_string(study->id) + "&k=" + study->link_token +
                                 "&pid=" + p.pid + "&key=" + p.secret}});
}

}  // namespace

std::optional<ApiJob> study_api_job(const ApiRequest& request, Hub& hub) {
    const auto path = parse_study_path(path_of(request.target));
    if (!path)
        return std::nullopt;
    return [path = *path, request, &hub]() -> ApiReply {
        if (!path.id && path.action == "?")
            return api_error(404, "no API route " + path_of(request.target));
        const bool experimenter = !path.id || path.action.empty() || path.action == "export" ||
                                  path.action == "abort" || path.action == "participants" ||
                                  path.action == "plan" || path.action == "redo";
        if ((!experimenter && !is_participant_action(path.action)) ||
            (!path.name.empty() && path.action != "export"))
            return api_error(404, "no API route " + path_of(request.target));
        try {
            StudyContext c(hub);
            return experimenter ? experimenter_route(c, path, request)
                                : participant_route(c, *path.id, path.action, request);
        } catch (const StudyError& e) {
            return api_error(400, e.what());
        } catch (const std::exception& e) {
            return api_error(500, std::string("study store: ") + e.what());
        }
    };
}

}  // namespace server
