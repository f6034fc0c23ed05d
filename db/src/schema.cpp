#include "db/schema.hpp"

#include <array>
#include <string>

namespace db {
namespace {

// Migration k takes a database from version k to k + 1. Never edit one that has shipped: add a
// new one, and say in it why (a change that breaks replay of old recordings must say so here).
constexpr std::array<const char*, 5> kMigrations = {
    // 0 -> 1: the first schema.
    R"sql(
    CREATE TABLE sessions (
        id            INTEGER PRIMARY KEY,
        mission_name  TEXT    NOT NULL,
        scenario_json TEXT    NOT NULL,
        seed          INTEGER NOT NULL,
        build_id      TEXT    NOT NULL,
        tick_hz       REAL    NOT NULL,
        started_at    TEXT    NOT NULL,
        ended_at      TEXT,
        end_reason    TEXT,
        last_tick     INTEGER NOT NULL DEFAULT 0
    );
    CREATE TABLE commands (
        session_id  INTEGER NOT NULL REFERENCES sessions(id),
        tick        INTEGER NOT NULL,
        seq         INTEGER NOT NULL,
        client      TEXT    NOT NULL,
        d_speed     REAL    NOT NULL,
        d_zones     REAL    NOT NULL,
        d_angle_deg REAL    NOT NULL
    );
    CREATE INDEX commands_by_tick ON commands(session_id, tick);
    CREATE TABLE events (
        session_id INTEGER NOT NULL REFERENCES sessions(id),
        tick       INTEGER NOT NULL,
        kind       TEXT    NOT NULL,
        payload    TEXT    NOT NULL
    );
    CREATE INDEX events_by_tick ON events(session_id, tick);
    CREATE TABLE keyframes (
        session_id INTEGER NOT NULL REFERENCES sessions(id),
        tick       INTEGER NOT NULL,
        state      BLOB    NOT NULL,
        PRIMARY KEY (session_id, tick)
    );
    CREATE TABLE hashes (
        session_id INTEGER NOT NULL REFERENCES sessions(id),
        tick       INTEGER NOT NULL,
        hash       INTEGER NOT NULL,
        PRIMARY KEY (session_id, tick)
    ) WITHOUT ROWID;
    )sql",
    // 1 -> 2: the swarm size for session lists, and a cache of the per-tick series that plots
    // show (computed once by re-simulation). Replay of version-1 recordings is unchanged.
    R"sql(
    ALTER TABLE sessions ADD COLUMN robots INTEGER NOT NULL DEFAULT 0;
    CREATE TABLE series (
        session_id INTEGER PRIMARY KEY REFERENCES sessions(id),
        every      INTEGER NOT NULL,
        json       TEXT    NOT NULL
    );
    )sql",
    // 2 -> 3: the simulation model a session was recorded with (sim::kModelVersion). This
    // breaks replay of older recordings, on purpose: every session before it is model 1, where
    // robots passed through each other, eq. 10 damped every tick's steering (d_angle = 0 without
    // a command), a command could turn a robot past the turning rate, and a failed link still
    // received speed and zone commands. Model 2 changed all four, so a model-1 session cannot
    // re-simulate to its stored hashes; replay and verify refuse it and say why, instead of
    // reporting a divergence at its first tick. Its commands, events and series stay readable.
    R"sql(
    ALTER TABLE sessions ADD COLUMN model INTEGER NOT NULL DEFAULT 1;
    )sql",
    // 3 -> 4: operator studies (studies/README.md): a study's protocol and invitation token, its
    // participants (a pseudonymous id, the key their pages hold, the trials they fly in order,
    // consent), each trial flown
    // (its recorded session, why it ended, an abort's reason) and every questionnaire answer item
    // by item. Sessions and their replay are unchanged; retention never deletes a session that a
    // trial flew (study_trials.session_id).
    R"sql(
    CREATE TABLE studies (
        id            INTEGER PRIMARY KEY,
        name          TEXT NOT NULL,
        protocol_json TEXT NOT NULL,
        protocol_hash TEXT NOT NULL,
        link_token    TEXT NOT NULL UNIQUE,
        created_at    TEXT NOT NULL
    );
    CREATE TABLE study_participants (
        id           INTEGER PRIMARY KEY,
        study_id     INTEGER NOT NULL REFERENCES studies(id),
        pid          TEXT    NOT NULL,
        secret       TEXT    NOT NULL,
        ordinal      INTEGER NOT NULL,
        group_index  INTEGER NOT NULL,
        plan_json    TEXT    NOT NULL,
        consent_at   TEXT,
        demographics TEXT,
        created_at   TEXT    NOT NULL,
        completed_at TEXT,
        UNIQUE (study_id, pid),
        UNIQUE (study_id, ordinal)
    );
    CREATE TABLE study_trials (
        id             INTEGER PRIMARY KEY,
        participant_id INTEGER NOT NULL REFERENCES study_participants(id),
        position       INTEGER NOT NULL,
        attempt        INTEGER NOT NULL,
        protocol_hash  TEXT    NOT NULL,
        session_id     INTEGER REFERENCES sessions(id),
        state          TEXT    NOT NULL,
        end_reason     TEXT,
        abort_reason   TEXT,
        started_at     TEXT    NOT NULL,
        ended_at       TEXT,
        UNIQUE (participant_id, position, attempt)
    );
    CREATE INDEX study_trials_by_session ON study_trials(session_id);
    CREATE TABLE study_answers (
        participant_id INTEGER NOT NULL REFERENCES study_participants(id),
        scope          TEXT    NOT NULL,
        trial_id       INTEGER REFERENCES study_trials(id),
        questionnaire  TEXT    NOT NULL,
        item           TEXT    NOT NULL,
        value          REAL    NOT NULL,
        answered_at    TEXT    NOT NULL,
        PRIMARY KEY (participant_id, scope, questionnaire, item)
    );
    )sql",
    // 4 -> 5: shared control (swarm.groups): the group a command was addressed to, NULL for every
    // group (as every command before it was). Replay of older recordings is unchanged.
    R"sql(
    ALTER TABLE commands ADD COLUMN group_name TEXT;
    )sql",
};

}  // namespace

int current_schema_version() {
    return static_cast<int>(kMigrations.size());
}

void migrate(Database& database) {
    migrate_to(database, current_schema_version());
}

void check_readable(Database& database) {
    const int found = database.user_version();
    if (found != current_schema_version()) {
        throw DatabaseError("'" + database.path() + "' has schema version " +
                            std::to_string(found) + "; this build reads version " +
                            std::to_string(current_schema_version()));
    }
}

void migrate_to(Database& database, int target) {
    const int found = database.user_version();
    if (found > current_schema_version()) {
        throw DatabaseError("'" + database.path() + "' has schema version " +
                            std::to_string(found) + " is newer than this build understands (" +
                            std::to_string(current_schema_version()) + "); use a newer swarmpilot");
    }
    for (int version = found; version < target; ++version) {
        database.execute("BEGIN IMMEDIATE");
        try {
            database.execute(kMigrations[static_cast<std::size_t>(version)]);
            database.set_user_version(version + 1);
            database.execute("COMMIT");
        } catch (...) {
            database.execute("ROLLBACK");
            throw;
        }
    }
}

}  // namespace db
