// The records of an operator study: participants join once each, in order; a trial position is
// flown again after an abort or an interruption but never after it is done; answers replace
// earlier ones of the same questionnaire; retention never deletes a session that a trial flew.
#include "db/study_store.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "db/retention.hpp"
#include "db/schema.hpp"
#include "db/statement.hpp"
#include "scratch.hpp"

namespace {

std::filesystem::path fresh_db(const std::string& name) {
    auto path = testing_support::scratch_dir() / (name + ".db");
    for (const char* suffix : {"", "-wal", "-shm"})
        std::filesystem::remove(path.string() + suffix);
    return path;
}

db::StudyStore::Admission admit_in_order(std::int64_t ordinal,
                                         const std::vector<db::ParticipantRecord>&) {
    return {static_cast<int>(ordinal % 2), "[" + std::to_string(ordinal) + "]", "key"};
}

std::int64_t add_session(db::Database& database, bool ended) {
    database.execute(
        std::string("INSERT INTO sessions (mission_name, scenario_json, seed, build_id, tick_hz, "
                    "started_at, ended_at) VALUES ('m', '{}', 1, 'b', 30, 'then', ") +
        (ended ? "'later'" : "NULL") + ")");
    db::Statement last(database, "SELECT MAX(id) FROM sessions");
    last.step();
    return last.int64(0);
}

// A fresh store with one study and its first participant, p1.
struct OneStudy {
    explicit OneStudy(const std::string& name)
        : path(fresh_db(name)), database(path.string()), store((db::migrate(database), database)) {
        study = store.create_study("s", "{}", "h", "token");
        participant = store.join(study, "p1", admit_in_order);
    }
    ~OneStudy() { std::filesystem::remove(path); }
    std::filesystem::path path;
    db::Database database;
    db::StudyStore store;
    std::int64_t study = 0;
    db::ParticipantRecord participant;
};

}  // namespace

TEST(StudyStore, ParticipantsJoinOnceInOrderAndTheirPlanIsFixedOnceATrialBegins) {
    const auto path = fresh_db("study-join");
    db::Database database(path.string());
    db::migrate(database);
    db::StudyStore store(database);
    const auto study = store.create_study("s", "{}", "0123456789abcdef", "token");
    int admitted = 0;
    auto counting = [&](std::int64_t ordinal, const std::vector<db::ParticipantRecord>& before) {
        ++admitted;
        EXPECT_EQ(static_cast<std::int64_t>(before.size()), ordinal);
        return admit_in_order(ordinal, before);
    };
    const auto ana = store.join(study, "ana", counting);
    const auto ben = store.join(study, "ben", counting);
    const auto ana_again = store.join(study, "ana", counting);
    EXPECT_EQ(admitted, 2);
    EXPECT_EQ(ana.ordinal, 0);
    EXPECT_EQ(ben.ordinal, 1);
    EXPECT_EQ(ben.group_index, 1);
    EXPECT_EQ(ana_again.id, ana.id);
    EXPECT_EQ(ana_again.plan_json, "[0]");
    EXPECT_EQ(store.participants(study).size(), 2u);

    store.override_plan(ana.id, "[9]");
    EXPECT_EQ(store.participant(study, "ana")->plan_json, "[9]");
    store.begin_trial(ana.id, 0, "0123456789abcdef");
    EXPECT_THROW(store.override_plan(ana.id, "[8]"), db::StudyConflict);
    EXPECT_EQ(store.participant(study, "ana")->plan_json, "[9]");
    std::filesystem::remove(path);
}

TEST(StudyStore, AFinishedTrialIsNotFlownAgainAndAnAbortedOneIsKeptBesideItsRedo) {
    OneStudy one("study-trials");
    auto& [path, database, store, study, p] = one;

    const auto first = store.begin_trial(p.id, 0, "h");
    EXPECT_EQ(first.attempt, 1);
    EXPECT_EQ(first.state, "flying");
    EXPECT_THROW(store.begin_trial(p.id, 1, "h"), db::StudyConflict) << "one in flight at a time";
    store.end_trial(first.id, "aborted", "aborted", std::string("robot froze, a redo"));
    EXPECT_THROW(store.end_trial(first.id, "done", "goal"), db::StudyConflict);

    const auto redo = store.begin_trial(p.id, 0, "h");
    EXPECT_EQ(redo.attempt, 2);
    store.set_trial_session(redo.id, add_session(database, true));
    store.end_trial(redo.id, "done", "goal");
    EXPECT_THROW(store.begin_trial(p.id, 0, "h"), db::StudyConflict) << "done: never again";

    const auto second = store.begin_trial(p.id, 1, "h");
    EXPECT_EQ(store.interrupt_flying(), 1);
    EXPECT_EQ(store.trial(second.id)->state, "interrupted");
    EXPECT_EQ(store.begin_trial(p.id, 1, "h").attempt, 2);

    // A done trial redone at the experimenter's word: kept with the reason, flown again.
    EXPECT_THROW(store.redo_trial(second.id, "not done"), db::StudyConflict);
    store.redo_trial(redo.id, "the participant misunderstood the goal");
    EXPECT_EQ(store.trial(redo.id)->state, "redone");
    EXPECT_EQ(store.trial(redo.id)->abort_reason.value_or(""),
              "the participant misunderstood the goal");
    EXPECT_THROW(store.begin_trial(p.id, 0, "h"), db::StudyConflict) << "position 1 in flight";

    const auto trials = store.study_trials(study);
    ASSERT_EQ(trials.size(), 4u);
    EXPECT_EQ(trials[0].state, "aborted");
    EXPECT_EQ(trials[0].abort_reason.value_or(""), "robot froze, a redo");
    EXPECT_EQ(trials[1].state, "redone");
    EXPECT_EQ(trials[1].end_reason.value_or(""), "goal");
    EXPECT_TRUE(trials[1].session_id.has_value());
}

TEST(StudyStore, AnswersAreKeptItemByItemAndAGivenAgainQuestionnaireReplacesTheFirst) {
    OneStudy one("study-answers");
    auto& [path, database, store, study, p] = one;
    store.store_answers(p.id, "study", std::nullopt, "sus", {{"q1", 4}, {"q2", 2}});
    store.store_answers(p.id, "study", std::nullopt, "sus", {{"q1", 5}, {"q2", 1}});
    store.store_answers(p.id, "demographics", std::nullopt, "demographics", {{"age", 31}});
    const auto answers = store.answers(study);
    ASSERT_EQ(answers.size(), 3u);
    EXPECT_EQ(answers[0].item, "q1");
    EXPECT_EQ(answers[0].value, 5);
    EXPECT_EQ(answers[2].questionnaire, "demographics");
}

TEST(StudyStore, PruningNeverDeletesASessionThatATrialFlew) {
    OneStudy one("study-retention");
    auto& [path, database, store, study, p] = one;
    const auto plain = add_session(database, true);
    const auto flown = add_session(database, true);
    const auto trial = store.begin_trial(p.id, 0, "h");
    store.set_trial_session(trial.id, flown);
    store.end_trial(trial.id, "done", "time_limit");

    const auto deleted = db::prune_to(database, 0);
    ASSERT_EQ(deleted.size(), 1u);
    EXPECT_EQ(deleted[0], plain);
    db::Statement left(database, "SELECT id FROM sessions");
    ASSERT_TRUE(left.step());
    EXPECT_EQ(left.int64(0), flown);
    EXPECT_TRUE(db::prune_sessions(database, {0, 0}).empty());
}
