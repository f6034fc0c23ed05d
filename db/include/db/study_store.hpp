#pragma once
// The records of operator studies (studies/README.md) in the session store: each study's
// protocol and invitation token, its participants, the trials they flew (each one a recorded
// session) and their questionnaire answers, item by item. Every write is one transaction, so a
// crash loses at most the trial in flight. The rules of a study (orders, groups, what comes next)
// are the caller's; this keeps what it decided. One connection; use one store per thread.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "db/database.hpp"

namespace db {

struct StudyRecord {
    std::int64_t id = 0;
    std::string name;
    std::string protocol_json;  // the protocol file's text, as created
    std::string protocol_hash;  // 16 hex digits
    std::string link_token;     // the invitation links' token (never the operator token)
    std::string created_at;     // ISO 8601, UTC
};

struct ParticipantRecord {
    std::int64_t id = 0;
    std::int64_t study_id = 0;
    std::string pid;           // pseudonymous: 1-64 of [A-Za-z0-9_-]
    std::string secret;        // the participant's key: their pages present it with every step
    std::int64_t ordinal = 0;  // 0-based, in the order they joined: their Williams row
    int group_index = 0;       // the between-subject group, 0 without one
    std::string plan_json;     // the trials they fly, in order (JSON array)
    std::optional<std::string> consent_at;
    std::optional<std::string> demographics;  // JSON object
    std::string created_at;
    std::optional<std::string> completed_at;
};

// One attempt at one trial of a participant's plan. "flying" until it ends; "done" once it ended
// by its end rule; "aborted" by the experimenter (kept, with the reason); "interrupted" when the
// server stopped or the participant left during it; "redone" when the experimenter had a done one
// flown again (with the reason). A position is flown again (attempt + 1) after any of the last
// three, never while it is "done".
struct TrialRecord {
    std::int64_t id = 0;
    std::int64_t participant_id = 0;
    int position = 0;  // index into the participant's plan
    int attempt = 1;
    std::string protocol_hash;
    std::optional<std::int64_t> session_id;
    std::string state;
    std::optional<std::string> end_reason;    // goal, time_limit, aborted, interrupted
    std::optional<std::string> abort_reason;  // the experimenter's words
    std::string started_at;
    std::optional<std::string> ended_at;
};

struct AnswerRecord {
    std::int64_t participant_id = 0;
    std::string scope;  // "trial:ID", "block:NAME", "study" or "demographics"
    std::string questionnaire;
    std::string item;
    double value = 0;
    std::string answered_at;
};

// A refusal of the study's rules (a trial already done, another in flight): nothing was written.
class StudyConflict : public DatabaseError {
public:
    using DatabaseError::DatabaseError;
};

class StudyStore {
public:
    // Uses `database`, opened and migrated by the caller.
    explicit StudyStore(Database& database) : database_(database) {}

    std::int64_t create_study(const std::string& name, const std::string& protocol_json,
                              const std::string& protocol_hash, const std::string& link_token);
    std::vector<StudyRecord> studies();
    std::optional<StudyRecord> study(std::int64_t id);

    // What a new participant gets, decided from those before (in join order).
    struct Admission {
        int group_index = 0;
        std::string plan_json;
        std::string secret;
    };
    using Admit = std::function<Admission(std::int64_t ordinal,
                                          const std::vector<ParticipantRecord>& before)>;
    // The participant with `pid`, added through `admit` when new (in one transaction, so that
    // two joining at once get different ordinals); `joined` says whether they are new.
    ParticipantRecord join(std::int64_t study_id, const std::string& pid, const Admit& admit,
                           bool* joined = nullptr);
    std::vector<ParticipantRecord> participants(std::int64_t study_id);
    std::optional<ParticipantRecord> participant(std::int64_t study_id, const std::string& pid);
    void consent(std::int64_t participant_id, const std::optional<std::string>& demographics);
    // Replaces the plan; StudyConflict once a trial has begun.
    void override_plan(std::int64_t participant_id, const std::string& plan_json);
    void complete(std::int64_t participant_id);

    // A new attempt at `position`; StudyConflict when that position is done or a trial of the
    // participant is in flight.
    TrialRecord begin_trial(std::int64_t participant_id, int position,
                            const std::string& protocol_hash);
    void set_trial_session(std::int64_t trial_id, std::int64_t session_id);
    // Ends a flying trial: state "done" with its end rule's reason, or "aborted"/"interrupted".
    // StudyConflict when it is not flying.
    void end_trial(std::int64_t trial_id, const std::string& state, const std::string& end_reason,
                   const std::optional<std::string>& abort_reason = std::nullopt);
    // The experimenter's redo of a trial that ended by its rule: state "redone" with the reason
    // (kept, as an abort is), and its position is flown again. StudyConflict when it is not done.
    void redo_trial(std::int64_t trial_id, const std::string& reason);
    // Marks every flying trial interrupted (a server starting again after a stop or a crash).
    int interrupt_flying();
    std::vector<TrialRecord> trials(std::int64_t participant_id);
    std::vector<TrialRecord> study_trials(std::int64_t study_id);
    std::optional<TrialRecord> trial(std::int64_t trial_id);

    // Stores one questionnaire's answers, replacing earlier ones of the same scope.
    void store_answers(std::int64_t participant_id, const std::string& scope,
                       std::optional<std::int64_t> trial_id, const std::string& questionnaire,
                       const std::map<std::string, double>& items);
    std::vector<AnswerRecord> answers(std::int64_t study_id);

private:
    // Runs `body` in one BEGIN IMMEDIATE transaction; rolls back and rethrows on an error.
    void transaction(const std::function<void()>& body);

    Database& database_;
};

}  // namespace db
