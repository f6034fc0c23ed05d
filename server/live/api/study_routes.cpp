#include "live/api/study_routes.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <variant>

#include "db/study_store.hpp"
#include "live/api/api_routes.hpp"
#include "live/operator_access.hpp"
#include "live/operator_token.hpp"
#include "live/transport/request_target.hpp"
#include "study/questionnaires.hpp"
#include "study/study_export.hpp"
#include "study/study_records.hpp"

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

// What every route holds: the hub, a connection to the store, the study's records.
struct Context {
    Hub& hub;
    db::Database database;
    db::StudyStore store;
    explicit Context(Hub& h) : hub(h), database(h.options().db_path), store(database) {}
};

// --- what a participant sees ----------------------------------------------------------------

json items_json(const std::vector<FormItem>& items) {
    json out = json::array();
    for (const auto& item : items) {
        json j = {{"id", item.id}, {"text", item.text}, {"required", item.required}};
        switch (item.kind) {
            case FormItem::Kind::likert:
                j["kind"] = "likert";
                j["points"] = item.points;
                break;
            case FormItem::Kind::number:
                j["kind"] = "number";
                j["min"] = item.min;
                j["max"] = item.max;
                break;
            case FormItem::Kind::choice:
                j["kind"] = "choice";
                j["choices"] = item.choices;
                break;
        }
        out.push_back(j);
    }
    return out;
}

const ConsoleOptions& console_for(const StudyProtocol& protocol, const StudyCondition& condition,
                                  const db::ParticipantRecord& participant) {
    if (protocol.between)
        return protocol.between->groups.at(static_cast<std::size_t>(participant.group_index))
            .console;
    return condition.console;
}

// The participant's own state: where they are and what the next step asks of them.
json participant_state(Context& c, const db::StudyRecord& study, const StudyProtocol& protocol,
                       const db::ParticipantRecord& participant) {
    const auto step = next_step(c.store, protocol, participant);
    const auto progress = progress_of(c.store, protocol, participant);
    if (step.kind == NextStep::Kind::done && !participant.completed_at)
        c.store.complete(participant.id);
    json state = {{"study", study.id},       {"pid", participant.pid},
                  {"title", protocol.title}, {"trials", progress.plan.size()},
                  {"done", progress.done},   {"step", step_name(step.kind)}};
    if (step.kind == NextStep::Kind::consent) {
        state["consent"] = protocol.consent;
    } else if (step.kind == NextStep::Kind::questionnaire) {
        json forms = json::array();
        for (const auto& name : step.questionnaires)
            forms.push_back(
                {{"name", name}, {"items", items_json(questionnaire_items(name, protocol))}});
        state["scope"] = step.scope;
        state["questionnaires"] = forms;
    } else if (step.kind == NextStep::Kind::trial) {
        const PlannedTrial& planned = progress.plan[static_cast<std::size_t>(step.position)];
        const auto& condition = protocol.conditions[static_cast<std::size_t>(planned.condition)];
        state["instructions"] = protocol.instructions;
        state["position"] = step.position;
        state["training"] = planned.training;
        state["time_limit_s"] = condition.end.time_limit_s;
        state["ends_at_goal"] = condition.end.goal && condition.resolved.goal.has_value();
    }
    return state;
}

// The participant a request names, after its token: an error reply, or the records.
struct Participant {
    db::StudyRecord study;
    StudyProtocol protocol;
    db::ParticipantRecord record;
};

// The invitation token says the study; the participant's key (handed out once, when they join)
// says who they are, so that a pid alone, which platforms pass in the clear, reaches nothing.
std::variant<ApiReply, Participant> participant_of(Context& c, std::int64_t study_id,
                                                   const json& body, bool may_join, bool* joined) {
    const auto study = c.store.study(study_id);
    const json token = body.value("token", json());
    if (!study || !token.is_string() || !tokens_equal(token.get<std::string>(), study->link_token))
        return api_error(403, "token: not this study's invitation token");
    const json pid = body.value("pid", json("")), key = body.value("key", json(""));
    if (!pid.is_string() || !key.is_string())
        return api_error(400, "pid, key: must be strings");
    auto protocol = protocol_of(*study);
    auto found = c.store.participant(study->id, pid.get<std::string>());
    if (!found && may_join) {
        auto admitted =
            admit_participant(c.store, *study, protocol, pid.get<std::string>(), joined);
        return Participant{*study, std::move(protocol), std::move(admitted)};
    }
    if (!found)
        return api_error(404, "pid: no such participant in this study");
    if (!tokens_equal(key.get<std::string>(), found->secret))
        return api_error(403, "key: not this participant's key (the one their first visit kept)");
    return Participant{*study, std::move(protocol), std::move(*found)};
}

// --- flying a trial ---------------------------------------------------------------------------

// Once a trial's mission ends: the mission forgotten, and the trial's row written outside the
// mission's strand.
void trial_ended(Hub& hub, std::int64_t trial, std::int64_t mission, const std::string& reason) {
    hub.trial_flights().remove(trial);
    hub.missions().remove(mission);
    hub.jobs().post([&hub, trial, reason] {
        try {
            db::Database database(hub.options().db_path);
            db::StudyStore(database).end_trial(
                trial, reason == "goal" || reason == "time_limit" ? "done" : reason, reason);
        } catch (const db::StudyConflict&) {
            // the experimenter's abort, or the participant's reload, wrote it first
        } catch (const std::exception& e) {
            std::cerr << "swarmpilot: study trial " << trial << " ended (" << reason
                      << ") but could not be stored: " << e.what() << "\n";
        }
    });
}

ApiReply start_trial(Context& c, Participant& p, const json& body) {
    const json position = body.value("position", json());
    if (!position.is_number_integer())
        return api_error(400, "position: must be the trial's position in the plan (from 0)");
    auto progress = progress_of(c.store, p.protocol, p.record);
    if (progress.flying) {  // a reload during a trial: that attempt is over, flown from its start
        if (const auto mission = c.hub.trial_flights().mission_of(progress.flying->id))
            if (const auto m = c.hub.missions().find(*mission))
                m->abort_trial("interrupted");
        try {
            c.store.end_trial(progress.flying->id, "interrupted", "interrupted");
        } catch (const db::StudyConflict&) {
        }
    }
    const auto step = next_step(c.store, p.protocol, p.record);
    if (step.kind != NextStep::Kind::trial || step.position != position.get<int>())
        return api_error(
            409,
            std::string("position: the participant's next step is ") + step_name(step.kind) +
                (step.kind == NextStep::Kind::trial ? " " + std::to_string(step.position) : ""));
    const PlannedTrial& planned = progress.plan[static_cast<std::size_t>(step.position)];
    const StudyCondition& condition =
        p.protocol.conditions[static_cast<std::size_t>(planned.condition)];
    const auto trial = c.store.begin_trial(p.record.id, step.position, p.study.protocol_hash);
    auto mission_id = std::make_shared<std::int64_t>(0);
    TrialConfig config;
    config.pilot_key = random_hex(32);
    config.end_at_goal = condition.end.goal;
    config.last_tick = static_cast<std::uint64_t>(
        std::llround(condition.end.time_limit_s / condition.resolved.dt));
    Hub& hub = c.hub;
    config.on_end = [&hub, trial_id = trial.id, mission_id](const std::string& reason,
                                                            std::int64_t) {
        trial_ended(hub, trial_id, *mission_id, reason);
    };
    std::shared_ptr<Mission> mission;
    try {
        mission = hub.missions().create(condition.resolved, "study trial", true, config);
    } catch (const MissionRefused& e) {
        c.store.end_trial(trial.id, "interrupted", "interrupted");
        return api_error(e.status, e.what());
    }
    *mission_id = mission->info().id;
    hub.trial_flights().add(trial.id, *mission_id);
    if (const auto session = mission->status().session; session > 0)
        c.store.set_trial_session(trial.id, session);
    const auto& console = console_for(p.protocol, condition, p.record);
    return api_json(201, {{"trial", trial.id},
                          {"position", trial.position},
                          {"attempt", trial.attempt},
                          {"mission", *mission_id},
                          {"pilot_key", config.pilot_key},
                          {"training", planned.training},
                          {"time_limit_s", condition.end.time_limit_s},
                          {"console", {{"ghost", console.ghost}}}});
}

// --- a participant's answers ---------------------------------------------------------------------

ApiReply store_answers(Context& c, Participant& p, const json& body) {
    const auto step = next_step(c.store, p.protocol, p.record);
    const json scope = body.value("scope", json()), name = body.value("questionnaire", json()),
               answers = body.value("answers", json());
    if (step.kind != NextStep::Kind::questionnaire || scope != step.scope || !name.is_string() ||
        std::find(step.questionnaires.begin(), step.questionnaires.end(),
                  name.get<std::string>()) == step.questionnaires.end())
        return api_error(409, "scope, questionnaire: not what the participant is asked now (" +
                                  std::string(step_name(step.kind)) + ")");
    if (!answers.is_object() || answers.size() > 100)
        return api_error(400, "answers: must be an object of at most 100 items");
    std::map<std::string, std::string> given;
    for (const auto& [item, value] : answers.items()) {
        if (value.is_string() && value.get<std::string>().size() <= 200)
            given[item] = value.get<std::string>();
        else if (value.is_number())
            given[item] = value.dump();
        else
            return api_error(
                400, "answers." + item.substr(0, 64) + ": must be a number or a choice's text");
    }
    try {
        const auto scored = score_answers(name.get<std::string>(), p.protocol, given);
        c.store.store_answers(p.record.id, step.scope, step.trial_id, name.get<std::string>(),
                              scored.items);
        json reply = participant_state(c, p.study, p.protocol, p.record);
        reply["score"] = scored.score ? json(*scored.score) : json(nullptr);
        return api_json(200, reply);
    } catch (const StudyError& e) {
        return api_error(400, e.what());
    }
}

ApiReply consent(Context& c, Participant& p, const json& body) {
    const json demographics = body.value("demographics", json::object());
    if (!demographics.is_object() || demographics.size() > 20 || demographics.dump().size() > 4000)
        return api_error(400, "demographics: must be an object of at most 20 short answers");
    for (const auto& [key, value] : demographics.items()) {
        if (!value.is_string() && !value.is_number())
            return api_error(400,
                             "demographics." + key.substr(0, 64) + ": must be text or a number");
    }
    if (!p.record.consent_at)
        c.store.consent(p.record.id,
                        demographics.empty() ? std::nullopt : std::optional(demographics.dump()));
    return api_json(200, participant_state(c, p.study, p.protocol,
                                           *c.store.participant(p.study.id, p.record.pid)));
}

// POST /api/studies/ID/{join,state,consent,start,answers}: the participant's own steps.
ApiReply participant_route(Context& c, std::int64_t study_id, const std::string& action,
                           const ApiRequest& request) {
    if (request.method != "POST")
        return api_method_not_allowed("POST");
    if (!c.hub.allows_origin(request.origin))
        return api_error(403, "origin " + request.origin + " is not allowed");
    const json body = json::parse(request.body, nullptr, false);
    if (!body.is_object())
        return api_error(400, "body: must be a JSON object");
    bool joined = false;
    auto found = participant_of(c, study_id, body, action == "join", &joined);
    if (auto* refused = std::get_if<ApiReply>(&found))
        return *refused;
    auto& p = std::get<Participant>(found);
    if (action == "join" || action == "state") {
        json state = participant_state(c, p.study, p.protocol, p.record);
        if (joined)
            state["key"] = p.record.secret;  // once: the page keeps it to resume
        return api_json(joined ? 201 : 200, state);
    }
    if (action == "consent")
        return consent(c, p, body);
    if (action == "start")
        return start_trial(c, p, body);
    return store_answers(c, p, body);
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

json study_summary(Context& c, const db::StudyRecord& s) {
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

json study_detail(Context& c, const db::StudyRecord& s) {
    const auto protocol = protocol_of(s);
    json detail = study_summary(c, s);
    detail["title"] = protocol.title;
    detail["invitation"] = "/study.html?study=" + std::to_string(s.id) + "&k=" + s.link_token;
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

ApiReply abort_trial(Context& c, const db::StudyRecord& s, const json& body) {
    const json trial = body.value("trial", json()), reason = body.value("reason", json());
    if (!trial.is_number_integer())
        return api_error(400, "trial: must be the id of a trial in flight");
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
    try {
        c.store.end_trial(record->id, "aborted", "aborted", reason.get<std::string>());
    } catch (const db::StudyConflict& e) {
        return api_error(409, std::string("trial: ") + e.what());
    }
    if (const auto mission = c.hub.trial_flights().mission_of(record->id))
        if (const auto m = c.hub.missions().find(*mission))
            m->abort_trial("aborted");
    return api_json(200, trial_json(*c.store.trial(record->id)));
}

ApiReply export_file(Context& c, const db::StudyRecord& s, const std::string& name) {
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
ApiReply experimenter_route(Context& c, const StudyPath& path, const ApiRequest& request) {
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
    const json pid = body.value("pid", json(""));
    if (!pid.is_string())
        return api_error(400, "pid: must be a string");
    bool joined = false;
    const auto p =
        admit_participant(c.store, *study, protocol_of(*study), pid.get<std::string>(), &joined);
    if (!joined)
        return api_error(409, "pid: " + p.pid + " is a participant already");
    return api_json(201, {{"pid", p.pid},
                          {"key", p.secret},
                          {"invitation", "/study.html?study=" + std::to_string(study->id) +
                                             "&k=" + study->link_token + "&pid=" + p.pid +
                                             "&key=" + p.secret}});
}

bool is_participant_action(const std::string& action) {
    return action == "join" || action == "state" || action == "consent" || action == "start" ||
           action == "answers";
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
                                  path.action == "abort" || path.action == "participants";
        if ((!experimenter && !is_participant_action(path.action)) ||
            (!path.name.empty() && path.action != "export"))
            return api_error(404, "no API route " + path_of(request.target));
        try {
            Context c(hub);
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
