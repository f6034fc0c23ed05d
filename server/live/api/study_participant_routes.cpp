#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <variant>

#include "live/api/api_routes.hpp"
#include "live/api/study_context.hpp"
#include "live/operator_token.hpp"
#include "study/questionnaires.hpp"
#include "study/situation_probe.hpp"
#include "study/study_records.hpp"

namespace server {
namespace {

using json = nlohmann::json;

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
json participant_state(StudyContext& c, const db::StudyRecord& study, const StudyProtocol& protocol,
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
        state["demographics"] = items_json(protocol.demographics);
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
std::variant<ApiReply, Participant> participant_of(StudyContext& c, std::int64_t study_id,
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

// Once a trial's mission ends (on its strand): the trial's row at once, so that the participant's
// page finds it over when the event reaches it, and the mission forgotten.
void trial_ended(Hub& hub, std::int64_t trial, std::int64_t mission, const std::string& reason) {
    hub.trial_flights().remove(trial);
    hub.missions().remove(mission);
    try {
        db::Database database(hub.options().db_path);
        const bool by_rule = reason == "goal" || reason == "time_limit";
        db::StudyStore(database).end_trial(trial, by_rule ? "done" : reason, reason);
    } catch (const db::StudyConflict&) {
        // the experimenter's abort, or the participant's next start, wrote it first
    } catch (const std::exception& e) {
        std::cerr << "swarmpilot: study trial " << trial << " ended (" << reason
                  << ") but could not be stored: " << e.what() << "\n";
    }
}

ApiReply start_trial(StudyContext& c, Participant& p, const json& body) {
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
    config.probes = condition.probes;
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
                          {"probes", condition.probes.size()},
                          {"console", {{"ghost", console.ghost}}},
                          {"scenario_json", json::parse(condition.resolved.source_json)}});
}

// --- a participant's answers ---------------------------------------------------------------------

// A questionnaire's answers as sent (item -> a number, or a choice's text), or the error reply.
std::variant<ApiReply, std::map<std::string, std::string>> given_answers(const json& answers,
                                                                         const std::string& key) {
    if (!answers.is_object() || answers.size() > 100)
        return api_error(400, key + ": must be an object of at most 100 items");
    std::map<std::string, std::string> given;
    for (const auto& [item, value] : answers.items()) {
        if (value.is_string() && value.get<std::string>().size() <= 200)
            given[item] = value.get<std::string>();
        else if (value.is_number())
            given[item] = value.dump();
        else
            return api_error(
                400, key + "." + item.substr(0, 64) + ": must be a number or a choice's text");
    }
    return given;
}

ApiReply store_answers(StudyContext& c, Participant& p, const json& body) {
    const auto step = next_step(c.store, p.protocol, p.record);
    const json scope = body.value("scope", json()), name = body.value("questionnaire", json()),
               answers = body.value("answers", json());
    if (step.kind != NextStep::Kind::questionnaire || scope != step.scope || !name.is_string() ||
        std::find(step.questionnaires.begin(), step.questionnaires.end(),
                  name.get<std::string>()) == step.questionnaires.end())
        return api_error(409, "scope, questionnaire: not what the participant is asked now (" +
                                  std::string(step_name(step.kind)) + ")");
    auto given = given_answers(answers, "answers");
    if (auto* refused = std::get_if<ApiReply>(&given))
        return *refused;
    try {
        const auto scored = score_answers(name.get<std::string>(), p.protocol,
                                          std::get<std::map<std::string, std::string>>(given));
        c.store.store_answers(p.record.id, step.scope, step.trial_id, name.get<std::string>(),
                              scored.items);
        json reply = participant_state(c, p.study, p.protocol, p.record);
        reply["score"] = scored.score ? json(*scored.score) : json(nullptr);
        return api_json(200, reply);
    } catch (const StudyError& e) {
        return api_error(400, e.what());
    }
}

// The consent, with the protocol's demographic items answered (scored as a questionnaire, so an
// item it does not ask, or a required one missing, is refused and nothing is stored).
ApiReply consent(StudyContext& c, Participant& p, const json& body) {
    const json demographics = body.value("demographics", json::object());
    auto given = given_answers(demographics, "demographics");
    if (auto* refused = std::get_if<ApiReply>(&given))
        return *refused;
    if (!p.record.consent_at) {
        try {
            const auto scored = score_answers("demographics", p.protocol,
                                              std::get<std::map<std::string, std::string>>(given));
            // The answers first: a crash between the two leaves them to be replaced when the
            // participant consents again, never a consent without its answers.
            if (!scored.items.empty())
                c.store.store_answers(p.record.id, "demographics", std::nullopt, "demographics",
                                      scored.items);
            c.store.consent(p.record.id, demographics.empty() ? std::nullopt
                                                              : std::optional(demographics.dump()));
        } catch (const StudyError& e) {
            return api_error(400, e.what());
        }
    }
    return api_json(200, participant_state(c, p.study, p.protocol,
                                           *c.store.participant(p.study.id, p.record.pid)));
}

// --- a situation-awareness probe -------------------------------------------------------------

std::optional<sim::Vec2> point_of(const json& value) {
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number())
        return std::nullopt;
    return sim::Vec2(value[0].get<double>(), value[1].get<double>());
}

// The answers to the probe the participant's trial is frozen for: scored against the state it
// froze at, stored with the trial, and the trial goes on.
ApiReply answer_probe(StudyContext& c, Participant& p, const json& body) {
    const auto progress = progress_of(c.store, p.protocol, p.record);
    const auto mission_id =
        progress.flying ? c.hub.trial_flights().mission_of(progress.flying->id) : std::nullopt;
    const auto mission = mission_id ? c.hub.missions().find(*mission_id) : nullptr;
    const auto frozen = mission ? mission->frozen_probe() : std::nullopt;
    const json index = body.value("probe", json()), answers = body.value("answers", json());
    if (!frozen || index != frozen->index)
        return api_error(409, "probe: the participant's trial is not frozen for this probe");
    if (!answers.is_object())
        return api_error(400, "answers: must be an object (cut_off, centre)");
    ProbeAnswer answer;
    for (const auto& [item, value] : answers.items()) {
        const auto point = item == "centre" ? point_of(value) : std::nullopt;
        if (item == "cut_off" && value.is_number())
            answer.cut_off = value.get<double>();
        else if (point)
            answer.centre = point;
        else
            return api_error(400, "answers." + item.substr(0, 64) +
                                      ": must be cut_off (a number) or centre ([x, y] in m)");
    }
    const PlannedTrial& planned =
        progress.plan[static_cast<std::size_t>(progress.flying->position)];
    const StudyCondition& condition =
        p.protocol.conditions[static_cast<std::size_t>(planned.condition)];
    try {
        const auto items =
            score_probe(frozen->index, condition.probes.at(static_cast<std::size_t>(frozen->index)),
                        frozen->truth, answer);
        c.store.store_answers(p.record.id, "trial:" + std::to_string(progress.flying->id),
                              progress.flying->id, probe_questionnaire(frozen->index), items);
    } catch (const StudyError& e) {
        return api_error(400, e.what());
    }
    mission->resume_after_probe(frozen->index);
    return api_json(200, {{"probe", frozen->index}, {"stored", true}});
}

}  // namespace

bool is_participant_action(const std::string& action) {
    return action == "join" || action == "state" || action == "consent" || action == "start" ||
           action == "answers" || action == "probe";
}

// POST /api/studies/ID/{join,state,consent,start,answers,probe}: the participant's own steps.
ApiReply participant_route(StudyContext& c, std::int64_t study_id, const std::string& action,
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
    if (action == "probe")
        return answer_probe(c, p, body);
    return store_answers(c, p, body);
}

}  // namespace server
