#include "study/study_records.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "study/trial_order.hpp"

namespace server {

std::string random_hex(int digits) {
    std::random_device entropy;  // /dev/urandom on Linux
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    while (static_cast<int>(out.size()) < digits) {
        std::uint32_t bits = entropy();
        for (int d = 0; d < 8 && static_cast<int>(out.size()) < digits; ++d, bits >>= 4)
            out.push_back(kHex[bits & 0xf]);
    }
    return out;
}

bool valid_pid(const std::string& pid) {
    return !pid.empty() && pid.size() <= 64 && std::all_of(pid.begin(), pid.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '_' || c == '-';
    });
}

db::StudyRecord create_study(db::StudyStore& store, const std::string& path) {
    const StudyProtocol protocol = load_study(path);
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const auto id = store.create_study(protocol.name, text.str(), protocol.hash, random_hex(32));
    return *store.study(id);
}

StudyProtocol protocol_of(const db::StudyRecord& study) {
    return parse_study(study.protocol_json, "study " + std::to_string(study.id));
}

db::ParticipantRecord admit_participant(db::StudyStore& store, const db::StudyRecord& study,
                                        const StudyProtocol& protocol, std::string pid,
                                        bool* joined) {
    if (pid.empty())
        pid = "p" + random_hex(12);
    if (!valid_pid(pid))
        throw StudyError("pid: must be 1-64 of A-Z, a-z, 0-9, '_' and '-'");
    const int groups = protocol.between ? static_cast<int>(protocol.between->groups.size()) : 1;
    return store.join(
        study.id, pid,
        [&](std::int64_t ordinal, const auto& before) {
            std::vector<ParticipantGroup> counted;
            for (const auto& p : before)
                counted.push_back({p.group_index, p.completed_at.has_value()});
            return db::StudyStore::Admission{least_filled_group(groups, counted),
                                             plan_json(protocol, trial_plan(protocol, ordinal)),
                                             random_hex(32)};
        },
        joined);
}

ParticipantProgress progress_of(db::StudyStore& store, const StudyProtocol& protocol,
                                const db::ParticipantRecord& participant) {
    ParticipantProgress progress;
    progress.plan = parse_plan(protocol, participant.plan_json);
    std::vector<bool> done(progress.plan.size(), false);
    for (const auto& t : store.trials(participant.id)) {
        if (t.state == "done" && t.position >= 0 && t.position < static_cast<int>(done.size()))
            done[static_cast<std::size_t>(t.position)] = true;
        if (t.state == "flying")
            progress.flying = t;
    }
    progress.done = static_cast<int>(std::count(done.begin(), done.end(), true));
    progress.next = static_cast<int>(std::find(done.begin(), done.end(), false) - done.begin());
    return progress;
}

namespace {

using Answered = std::set<std::pair<std::string, std::string>>;  // (scope, questionnaire)

// The questionnaires of `names` not answered in `scope`; a questionnaire step when there are.
std::optional<NextStep> ask(const std::vector<std::string>& names, const std::string& scope,
                            const Answered& answered, std::optional<std::int64_t> trial = {}) {
    NextStep step{NextStep::Kind::questionnaire, 0, scope, trial, {}};
    for (const auto& name : names) {
        if (!answered.contains({scope, name}))
            step.questionnaires.push_back(name);
    }
    if (step.questionnaires.empty())
        return std::nullopt;
    return step;
}

}  // namespace

NextStep next_step(db::StudyStore& store, const StudyProtocol& protocol,
                   const db::ParticipantRecord& participant) {
    if (!participant.consent_at)
        return {NextStep::Kind::consent, 0, "", std::nullopt, {}};
    Answered answered;
    for (const auto& a : store.answers(participant.study_id)) {
        if (a.participant_id == participant.id)
            answered.emplace(a.scope, a.questionnaire);
    }
    const auto plan = parse_plan(protocol, participant.plan_json);
    std::map<int, std::int64_t> done;  // position -> the trial that did it
    for (const auto& t : store.trials(participant.id)) {
        if (t.state == "done")
            done[t.position] = t.id;
    }
    const auto& q = protocol.questionnaires;
    auto block_end = [&](std::size_t k) {  // after plan[k], a block of the analysis ended
        return !plan[k].training && (k + 1 == plan.size() || plan[k + 1].block != plan[k].block);
    };
    for (std::size_t k = 0; k < plan.size(); ++k) {
        const auto it = done.find(static_cast<int>(k));
        if (it == done.end())
            return {NextStep::Kind::trial, static_cast<int>(k), "", std::nullopt, {}};
        if (plan[k].training)
            continue;
        if (auto step =
                ask(q.after_trial, "trial:" + std::to_string(it->second), answered, it->second))
            return *step;
        if (block_end(k)) {
            if (auto step = ask(q.after_block, "block:" + plan[k].block, answered))
                return *step;
        }
    }
    if (auto step = ask(q.after_study, "study", answered))
        return *step;
    return {};
}

const char* step_name(NextStep::Kind kind) {
    switch (kind) {
        case NextStep::Kind::consent:
            return "consent";
        case NextStep::Kind::questionnaire:
            return "questionnaire";
        case NextStep::Kind::trial:
            return "trial";
        case NextStep::Kind::done:
            break;
    }
    return "done";
}

}  // namespace server
