#include "db/study_store.hpp"

#include "db/statement.hpp"
#include "db/utc_time.hpp"

namespace db {
namespace {

std::optional<std::string> optional_text(const Statement& s, int column) {
    return s.is_null(column) ? std::nullopt : std::optional<std::string>(s.text(column));
}

void bind_optional(Statement& s, int index, const std::optional<std::string>& text) {
    if (text)
        s.bind(index, *text);
    else
        s.bind_null(index);
}

constexpr const char* kStudyColumns =
    "SELECT id, name, protocol_json, protocol_hash, link_token, created_at FROM studies";

StudyRecord study_row(const Statement& s) {
    return {s.int64(0), s.text(1), s.text(2), s.text(3), s.text(4), s.text(5)};
}

constexpr const char* kParticipantColumns =
    "SELECT id, study_id, pid, ordinal, group_index, plan_json, consent_at, demographics, "
    "created_at, completed_at, secret FROM study_participants";

ParticipantRecord participant_row(const Statement& s) {
    ParticipantRecord p;
    p.id = s.int64(0);
    p.study_id = s.int64(1);
    p.pid = s.text(2);
    p.ordinal = s.int64(3);
    p.group_index = static_cast<int>(s.int64(4));
    p.plan_json = s.text(5);
    p.consent_at = optional_text(s, 6);
    p.demographics = optional_text(s, 7);
    p.created_at = s.text(8);
    p.completed_at = optional_text(s, 9);
    p.secret = s.text(10);
    return p;
}

constexpr const char* kTrialColumns =
    "SELECT t.id, t.participant_id, t.position, t.attempt, t.protocol_hash, t.session_id, "
    "t.state, t.end_reason, t.abort_reason, t.started_at, t.ended_at FROM study_trials t";

TrialRecord trial_row(const Statement& s) {
    TrialRecord t;
    t.id = s.int64(0);
    t.participant_id = s.int64(1);
    t.position = static_cast<int>(s.int64(2));
    t.attempt = static_cast<int>(s.int64(3));
    t.protocol_hash = s.text(4);
    if (!s.is_null(5))
        t.session_id = s.int64(5);
    t.state = s.text(6);
    t.end_reason = optional_text(s, 7);
    t.abort_reason = optional_text(s, 8);
    t.started_at = s.text(9);
    t.ended_at = optional_text(s, 10);
    return t;
}

template <class Row, class Read>
std::vector<Row> rows(Statement& s, Read read) {
    std::vector<Row> out;
    while (s.step())
        out.push_back(read(s));
    return out;
}

}  // namespace

void StudyStore::transaction(const std::function<void()>& body) {
    database_.execute("BEGIN IMMEDIATE");
    try {
        body();
        database_.execute("COMMIT");
    } catch (...) {
        database_.execute("ROLLBACK");
        throw;
    }
}

std::int64_t StudyStore::create_study(const std::string& name, const std::string& protocol_json,
                                      const std::string& protocol_hash,
                                      const std::string& link_token) {
    std::int64_t id = 0;
    transaction([&] {
        Statement insert(database_,
                         "INSERT INTO studies (name, protocol_json, protocol_hash, link_token, "
                         "created_at) VALUES (?, ?, ?, ?, ?) RETURNING id");
        insert.bind(1, name).bind(2, protocol_json).bind(3, protocol_hash).bind(4, link_token);
        insert.bind(5, utc_now());
        insert.step();
        id = insert.int64(0);
    });
    return id;
}

std::vector<StudyRecord> StudyStore::studies() {
    Statement s(database_, std::string(kStudyColumns) + " ORDER BY id");
    return rows<StudyRecord>(s, study_row);
}

std::optional<StudyRecord> StudyStore::study(std::int64_t id) {
    Statement s(database_, std::string(kStudyColumns) + " WHERE id = ?");
    s.bind(1, id);
    if (!s.step())
        return std::nullopt;
    return study_row(s);
}

ParticipantRecord StudyStore::join(std::int64_t study_id, const std::string& pid,
                                   const Admit& admit, bool* is_new) {
    ParticipantRecord joined;
    if (is_new)
        *is_new = false;
    transaction([&] {
        auto before = participants(study_id);
        for (const auto& p : before) {
            if (p.pid == pid) {
                joined = p;
                return;
            }
        }
        const auto ordinal = static_cast<std::int64_t>(before.size());
        const Admission admission = admit(ordinal, before);
        Statement insert(
            database_,
            "INSERT INTO study_participants (study_id, pid, ordinal, group_index, "
            "plan_json, created_at, secret) VALUES (?, ?, ?, ?, ?, ?, ?) RETURNING id");
        insert.bind(1, study_id).bind(2, pid).bind(3, ordinal);
        insert.bind(4, static_cast<std::int64_t>(admission.group_index));
        insert.bind(5, admission.plan_json).bind(6, utc_now()).bind(7, admission.secret);
        insert.step();
        if (is_new)
            *is_new = true;
        joined = *participant(study_id, pid);
    });
    return joined;
}

std::vector<ParticipantRecord> StudyStore::participants(std::int64_t study_id) {
    Statement s(database_,
                std::string(kParticipantColumns) + " WHERE study_id = ? ORDER BY ordinal");
    s.bind(1, study_id);
    return rows<ParticipantRecord>(s, participant_row);
}

std::optional<ParticipantRecord> StudyStore::participant(std::int64_t study_id,
                                                         const std::string& pid) {
    Statement s(database_, std::string(kParticipantColumns) + " WHERE study_id = ? AND pid = ?");
    s.bind(1, study_id).bind(2, pid);
    if (!s.step())
        return std::nullopt;
    return participant_row(s);
}

void StudyStore::consent(std::int64_t participant_id,
                         const std::optional<std::string>& demographics) {
    transaction([&] {
        Statement s(database_,
                    "UPDATE study_participants SET consent_at = ?, demographics = ? WHERE id = ?");
        s.bind(1, utc_now());
        bind_optional(s, 2, demographics);
        s.bind(3, participant_id).run();
    });
}

void StudyStore::override_plan(std::int64_t participant_id, const std::string& plan_json) {
    transaction([&] {
        if (!trials(participant_id).empty())
            throw StudyConflict("the participant has begun a trial: the order is fixed now");
        Statement s(database_, "UPDATE study_participants SET plan_json = ? WHERE id = ?");
        s.bind(1, plan_json).bind(2, participant_id).run();
    });
}

void StudyStore::complete(std::int64_t participant_id) {
    transaction([&] {
        Statement s(database_,
                    "UPDATE study_participants SET completed_at = ? WHERE id = ? AND completed_at "
                    "IS NULL");
        s.bind(1, utc_now()).bind(2, participant_id).run();
    });
}

TrialRecord StudyStore::begin_trial(std::int64_t participant_id, int position,
                                    const std::string& protocol_hash) {
    std::int64_t id = 0;
    transaction([&] {
        int attempts = 0;
        for (const auto& t : trials(participant_id)) {
            if (t.state == "flying")
                throw StudyConflict("trial " + std::to_string(t.position + 1) +
                                    " is in flight already");
            if (t.position == position && t.state == "done")
                throw StudyConflict("trial " + std::to_string(position + 1) +
                                    " is done: a finished trial is not flown again");
            attempts += t.position == position;
        }
        Statement insert(database_,
                         "INSERT INTO study_trials (participant_id, position, attempt, "
                         "protocol_hash, state, started_at) VALUES (?, ?, ?, ?, 'flying', ?) "
                         "RETURNING id");
        insert.bind(1, participant_id).bind(2, static_cast<std::int64_t>(position));
        insert.bind(3, static_cast<std::int64_t>(attempts + 1)).bind(4, protocol_hash);
        insert.bind(5, utc_now());
        insert.step();
        id = insert.int64(0);
    });
    return *trial(id);
}

void StudyStore::set_trial_session(std::int64_t trial_id, std::int64_t session_id) {
    transaction([&] {
        Statement s(database_, "UPDATE study_trials SET session_id = ? WHERE id = ?");
        s.bind(1, session_id).bind(2, trial_id).run();
    });
}

void StudyStore::end_trial(std::int64_t trial_id, const std::string& state,
                           const std::string& end_reason,
                           const std::optional<std::string>& abort_reason) {
    transaction([&] {
        const auto t = trial(trial_id);
        if (!t || t->state != "flying")
            throw StudyConflict("trial " + std::to_string(trial_id) + " is not in flight");
        Statement s(database_,
                    "UPDATE study_trials SET state = ?, end_reason = ?, abort_reason = ?, "
                    "ended_at = ? WHERE id = ?");
        s.bind(1, state).bind(2, end_reason);
        bind_optional(s, 3, abort_reason);
        s.bind(4, utc_now()).bind(5, trial_id).run();
    });
}

void StudyStore::redo_trial(std::int64_t trial_id, const std::string& reason) {
    transaction([&] {
        const auto t = trial(trial_id);
        if (!t || t->state != "done")
            throw StudyConflict("trial " + std::to_string(trial_id) +
                                " has not ended by its rule: only a done trial is redone");
        Statement s(database_,
                    "UPDATE study_trials SET state = 'redone', abort_reason = ? WHERE id = ?");
        s.bind(1, reason).bind(2, trial_id).run();
    });
}

int StudyStore::interrupt_flying() {
    int changed = 0;
    transaction([&] {
        Statement s(database_,
                    "UPDATE study_trials SET state = 'interrupted', end_reason = 'interrupted', "
                    "ended_at = ? WHERE state = 'flying' RETURNING id");
        s.bind(1, utc_now());
        while (s.step())
            ++changed;
    });
    return changed;
}

std::vector<TrialRecord> StudyStore::trials(std::int64_t participant_id) {
    Statement s(database_, std::string(kTrialColumns) +
                               " WHERE t.participant_id = ? ORDER BY t.position, t.attempt");
    s.bind(1, participant_id);
    return rows<TrialRecord>(s, trial_row);
}

std::vector<TrialRecord> StudyStore::study_trials(std::int64_t study_id) {
    Statement s(database_,
                std::string(kTrialColumns) +
                    " JOIN study_participants p ON p.id = t.participant_id WHERE p.study_id = ? "
                    "ORDER BY p.ordinal, t.position, t.attempt");
    s.bind(1, study_id);
    return rows<TrialRecord>(s, trial_row);
}

std::optional<TrialRecord> StudyStore::trial(std::int64_t trial_id) {
    Statement s(database_, std::string(kTrialColumns) + " WHERE t.id = ?");
    s.bind(1, trial_id);
    if (!s.step())
        return std::nullopt;
    return trial_row(s);
}

void StudyStore::store_answers(std::int64_t participant_id, const std::string& scope,
                               std::optional<std::int64_t> trial_id,
                               const std::string& questionnaire,
                               const std::map<std::string, double>& items) {
    transaction([&] {
        Statement clear(database_,
                        "DELETE FROM study_answers WHERE participant_id = ? AND scope = ? AND "
                        "questionnaire = ?");
        clear.bind(1, participant_id).bind(2, scope).bind(3, questionnaire).run();
        Statement insert(database_,
                         "INSERT INTO study_answers (participant_id, scope, trial_id, "
                         "questionnaire, item, value, answered_at) VALUES (?, ?, ?, ?, ?, ?, ?)");
        const std::string now = utc_now();
        for (const auto& [item, value] : items) {
            insert.bind(1, participant_id).bind(2, scope);
            if (trial_id)
                insert.bind(3, *trial_id);
            else
                insert.bind_null(3);
            insert.bind(4, questionnaire).bind(5, item).bind(6, value).bind(7, now);
            insert.run();
        }
    });
}

std::vector<AnswerRecord> StudyStore::answers(std::int64_t study_id) {
    Statement s(database_,
                "SELECT a.participant_id, a.scope, a.questionnaire, a.item, a.value, "
                "a.answered_at FROM study_answers a JOIN study_participants p ON p.id = "
                "a.participant_id WHERE p.study_id = ? ORDER BY p.ordinal, a.rowid");
    s.bind(1, study_id);
    return rows<AnswerRecord>(s, [](const Statement& r) {
        return AnswerRecord{r.int64(0), r.text(1), r.text(2), r.text(3), r.real(4), r.text(5)};
    });
}

}  // namespace db
