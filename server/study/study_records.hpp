#pragma once
// A study as the store keeps it (db/study_store.hpp), with its rules applied: a study created from
// a protocol file with a fresh invitation token, a participant admitted to the least-filled group
// with the plan of their join order, what a participant does next, and a study's progress. Used by
// `swarmpilot study` and by the live server's study routes alike.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "db/study_store.hpp"
#include "study/study_protocol.hpp"
#include "study/trial_plan.hpp"

namespace server {

// 32 hex digits from the system's entropy: invitation tokens and generated participant ids.
std::string random_hex(int digits);

// Whether `pid` may be a participant id: 1-64 of [A-Za-z0-9_-] (what platforms pass in ?pid=).
bool valid_pid(const std::string& pid);

// Reads the protocol at `path` (StudyError on a problem) and stores it as a new study.
db::StudyRecord create_study(db::StudyStore& store, const std::string& path);

// The protocol a stored study was created with (its text is kept, so a study outlives edits of
// its file). Throws StudyError when it no longer reads (a shipped scenario removed).
StudyProtocol protocol_of(const db::StudyRecord& study);

// The participant `pid` (generated when empty), admitted when new: the between-subject group
// with the fewest completed participants, the plan of their join order, a fresh key.
// `joined`, when given, says whether they are new (and so may be handed their key).
db::ParticipantRecord admit_participant(db::StudyStore& store, const db::StudyRecord& study,
                                        const StudyProtocol& protocol, std::string pid,
                                        bool* joined = nullptr);

// Where a participant stands: the first position of their plan without a done trial (the one
// to fly next, or to fly again after an abort or an interruption), the plan's size when all are
// done, and the trial in flight if any.
struct ParticipantProgress {
    std::vector<PlannedTrial> plan;
    int next = 0;
    int done = 0;
    std::optional<db::TrialRecord> flying;
};
ParticipantProgress progress_of(db::StudyStore& store, const StudyProtocol& protocol,
                                const db::ParticipantRecord& participant);

// What a participant does next: consent; the questionnaires not yet answered after a trial (not
// after training), after a block or after the study; the next trial; or nothing (done). After a
// reload or a restart this is where they resume: a trial is always flown from its start.
struct NextStep {
    enum class Kind { consent, questionnaire, trial, done };
    Kind kind = Kind::done;
    int position = 0;  // trial: the position in the plan to fly
    // questionnaire: its scope ("trial:ID", "block:NAME", "study"), the trial it follows, and
    // the questionnaires of that scope still to answer, in the protocol's order.
    std::string scope;
    std::optional<std::int64_t> trial_id;
    std::vector<std::string> questionnaires;
};
NextStep next_step(db::StudyStore& store, const StudyProtocol& protocol,
                   const db::ParticipantRecord& participant);
const char* step_name(NextStep::Kind kind);

}  // namespace server
