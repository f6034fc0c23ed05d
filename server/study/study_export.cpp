#include "study/study_export.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "review/output_file.hpp"
#include "review/session_measures.hpp"
#include "study/study_codebook.hpp"
#include "study/trial_plan.hpp"

namespace server {
namespace {

using nlohmann::json;

std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", v);
    return text;
}

std::map<std::string, double> measures_of(const SessionMeasures& m) {
    const auto& r = m.run;
    std::map<std::string, double> out = {
        {"success", r.goal_reached ? 1.0 : 0.0},
        {"duration_s", r.sim_time},
        {"robots", r.robots},
        {"robots_in_goal", r.robots_in_goal},
        {"robot_contacts", static_cast<double>(r.robot_contacts)},
        {"wall_contacts", static_cast<double>(r.wall_contacts)},
        {"least_group_fraction", m.least_group_fraction},
        {"mean_group_fraction", m.mean_group_fraction},
        {"final_group_fraction", r.largest_group_fraction},
        {"path_deviation_m", r.path_deviation_m},
        {"path_length_m", m.centroid_path_m},
        {"heading_commands", static_cast<double>(m.heading_commands)},
        {"speed_commands", static_cast<double>(m.speed_commands)},
        {"zone_commands", static_cast<double>(m.zone_commands)},
        {"go_to_targets", static_cast<double>(m.go_to_targets)},
        {"links_down_s", m.links_down_s},
        {"under_loss_s", m.under_loss_s},
        {"mean_mu", r.mean_mu},
        {"verified", m.divergence ? 0.0 : 1.0}};
    if (r.goal_tick)
        out["completion_time_s"] = static_cast<double>(*r.goal_tick) * m.dt;
    return out;
}

// The raw TLX of the answers given after `trial`, when all six are there.
std::optional<double> tlx_after(const std::vector<db::AnswerRecord>& answers, std::int64_t trial) {
    const std::string scope = "trial:" + std::to_string(trial);
    double sum = 0;
    int items = 0;
    for (const auto& a : answers) {
        if (a.scope == scope && a.questionnaire == "nasa_tlx") {
            sum += a.value;
            ++items;
        }
    }
    return items == 6 ? std::optional<double>(sum / 6) : std::nullopt;
}

// The probes answered during `trial` (questionnaires sa_probe_N of its scope): their count, and
// the mean of each error over the probes that asked for it.
std::map<std::string, double> awareness_during(const std::vector<db::AnswerRecord>& answers,
                                               std::int64_t trial) {
    const std::string scope = "trial:" + std::to_string(trial);
    std::set<std::string> probes;
    std::map<std::string, std::pair<double, int>> errors;  // item -> (sum, count)
    for (const auto& a : answers) {
        if (a.scope != scope || !a.questionnaire.starts_with("sa_probe_"))
            continue;
        probes.insert(a.questionnaire);
        if (a.item == "cut_off_error" || a.item == "centre_error_m") {
            errors[a.item].first += a.value;
            errors[a.item].second += 1;
        }
    }
    std::map<std::string, double> out;
    if (probes.empty())
        return out;
    out["sa_probes"] = static_cast<double>(probes.size());
    for (const auto& [item, sum] : errors)
        out["sa_" + item] = sum.first / sum.second;
    return out;
}

}  // namespace

const std::vector<std::string>& awareness_names() {
    static const std::vector<std::string> names = {"sa_probes", "sa_cut_off_error",
                                                   "sa_centre_error_m"};
    return names;
}

const std::vector<std::string>& measure_names() {
    static const std::vector<std::string> names = {"success",
                                                   "completion_time_s",
                                                   "duration_s",
                                                   "robots",
                                                   "robots_in_goal",
                                                   "robot_contacts",
                                                   "wall_contacts",
                                                   "least_group_fraction",
                                                   "mean_group_fraction",
                                                   "final_group_fraction",
                                                   "path_deviation_m",
                                                   "path_length_m",
                                                   "heading_commands",
                                                   "speed_commands",
                                                   "zone_commands",
                                                   "go_to_targets",
                                                   "links_down_s",
                                                   "under_loss_s",
                                                   "mean_mu",
                                                   "verified"};
    return names;
}

std::vector<TrialData> study_data(db::SessionStore& sessions, db::StudyStore& studies,
                                  const db::StudyRecord& study, const StudyProtocol& protocol,
                                  const std::function<void(std::size_t, std::size_t)>& progress) {
    const auto participants = studies.participants(study.id);
    const auto trials = studies.study_trials(study.id);
    const auto answers = studies.answers(study.id);
    std::map<std::int64_t, std::pair<db::ParticipantRecord, std::vector<PlannedTrial>>> by_id;
    for (const auto& p : participants)
        by_id[p.id] = {p, parse_plan(protocol, p.plan_json)};
    std::vector<TrialData> data;
    for (const auto& t : trials) {
        const auto& [participant, plan] = by_id.at(t.participant_id);
        TrialData d{participant,
                    t,
                    "",
                    "",
                    1,
                    false,
                    {},
                    tlx_after(answers, t.id),
                    awareness_during(answers, t.id)};
        if (t.position >= 0 && t.position < static_cast<int>(plan.size())) {
            const PlannedTrial& planned = plan[static_cast<std::size_t>(t.position)];
            d.condition = protocol.conditions[static_cast<std::size_t>(planned.condition)].name;
            d.block = planned.block;
            d.repetition = planned.repetition;
            d.training = planned.training;
        }
        if (t.session_id) {
            if (const auto m = measure_session(sessions, *t.session_id))
                d.measures = measures_of(*m);
        }
        data.push_back(std::move(d));
        if (progress)
            progress(data.size(), trials.size());
    }
    return data;
}

std::string csv_cell(const std::string& text) {
    if (text.find_first_of(",\"\r\n") == std::string::npos)
        return text;
    std::string quoted = "\"";
    for (const char c : text)
        quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
}

namespace {

std::string group_name(const StudyProtocol& protocol, int group) {
    if (!protocol.between)
        return "";
    return protocol.between->groups.at(static_cast<std::size_t>(group)).name;
}

// The columns that name a trial, as both tables begin.
std::string trial_key_header() {
    return "participant,group,trial_id,position,attempt,block,repetition,condition,training,"
           "state";
}

std::string trial_key(const StudyProtocol& protocol, const TrialData& d) {
    std::ostringstream row;
    row << csv_cell(d.participant.pid) << ","
        << csv_cell(group_name(protocol, d.participant.group_index)) << "," << d.trial.id << ","
        << d.trial.position + 1 << "," << d.trial.attempt << "," << csv_cell(d.block) << ","
        << d.repetition << "," << csv_cell(d.condition) << "," << (d.training ? 1 : 0) << ","
        << d.trial.state;
    return row.str();
}

std::string long_table(const StudyProtocol& protocol, const std::vector<TrialData>& data) {
    std::string out = trial_key_header() + ",measure,value\n";
    for (const auto& d : data) {
        const std::string key = trial_key(protocol, d);
        for (const auto& name : measure_names()) {
            const auto found = d.measures.find(name);
            if (found != d.measures.end())
                out += key + "," + name + "," + number(found->second) + "\n";
        }
        if (d.tlx)
            out += key + ",nasa_tlx," + number(*d.tlx) + "\n";
        for (const auto& [name, value] : d.awareness)
            out += key + "," + name + "," + number(value) + "\n";
    }
    return out;
}

std::string wide_table(const StudyProtocol& protocol, const std::vector<TrialData>& data) {
    std::string out = trial_key_header() +
                      ",end_reason,abort_reason,started_at,ended_at,protocol_hash,session_id";
    for (const auto& name : measure_names())
        out += "," + name;
    out += ",nasa_tlx";
    for (const auto& name : awareness_names())
        out += "," + name;
    out += "\n";
    for (const auto& d : data) {
        const auto& t = d.trial;
        out += trial_key(protocol, d) + "," + t.end_reason.value_or("") + "," +
               csv_cell(t.abort_reason.value_or("")) + "," + t.started_at + "," +
               t.ended_at.value_or("") + "," + t.protocol_hash + "," +
               (t.session_id ? std::to_string(*t.session_id) : "");
        for (const auto& name : measure_names()) {
            const auto found = d.measures.find(name);
            out += "," + (found != d.measures.end() ? number(found->second) : "");
        }
        out += "," + (d.tlx ? number(*d.tlx) : "");
        for (const auto& name : awareness_names()) {
            const auto found = d.awareness.find(name);
            out += "," + (found != d.awareness.end() ? number(found->second) : "");
        }
        out += "\n";
    }
    return out;
}

std::string participants_table(const StudyProtocol& protocol,
                               const std::vector<db::ParticipantRecord>& participants) {
    std::string out = "participant,ordinal,group,consent_at,completed_at,created_at\n";
    for (const auto& p : participants) {
        out += csv_cell(p.pid) + "," + std::to_string(p.ordinal + 1) + "," +
               csv_cell(group_name(protocol, p.group_index)) + "," + p.consent_at.value_or("") +
               "," + p.completed_at.value_or("") + "," + p.created_at + "\n";
    }
    return out;
}

std::string answers_table(const std::vector<db::ParticipantRecord>& participants,
                          const std::vector<db::AnswerRecord>& answers) {
    std::map<std::int64_t, std::string> pid;
    for (const auto& p : participants)
        pid[p.id] = p.pid;
    std::string out = "participant,scope,questionnaire,item,value,answered_at\n";
    for (const auto& a : answers) {
        out += csv_cell(pid[a.participant_id]) + "," + csv_cell(a.scope) + "," + a.questionnaire +
               "," + a.item + "," + number(a.value) + "," + a.answered_at + "\n";
    }
    return out;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> study_export_files(
    db::StudyStore& studies, const db::StudyRecord& study, const StudyProtocol& protocol,
    const std::vector<TrialData>& data) {
    const auto participants = studies.participants(study.id);
    return {{"trials_long.csv", long_table(protocol, data)},
            {"trials_wide.csv", wide_table(protocol, data)},
            {"participants.csv", participants_table(protocol, participants)},
            {"answers.csv", answers_table(participants, studies.answers(study.id))},
            {"codebook.csv", study_codebook()},
            {"protocol.json", study.protocol_json}};
}

std::vector<std::string> write_study_export(const std::filesystem::path& dir,
                                            db::StudyStore& studies, const db::StudyRecord& study,
                                            const StudyProtocol& protocol,
                                            const std::vector<TrialData>& data) {
    std::filesystem::create_directories(dir);
    std::vector<std::string> names;
    for (const auto& [name, text] : study_export_files(studies, study, protocol, data)) {
        write_text_file(dir / name, text);
        names.push_back(name);
    }
    return names;
}

}  // namespace server
