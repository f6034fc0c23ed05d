#pragma once
// Reading recorded sessions: lists, one session's log for replay, keyframes, the series cache.
// One connection; use one store per thread.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "db/database.hpp"
#include "db/recorded_inputs.hpp"
#include "sim/manual_command.hpp"

namespace db {

struct SessionRecord {
    std::int64_t id = 0;
    std::string mission_name;
    std::string scenario_json;
    std::uint64_t seed = 0;
    std::string build_id;
    double tick_hz = 30;
    std::string started_at;                 // ISO 8601, UTC
    std::optional<std::string> ended_at;    // nullopt: still recording
    std::optional<std::string> end_reason;  // shutdown, reset, crashed
    std::uint64_t last_tick = 0;            // the last tick with a stored hash
    int robots = 0;
    int model = 0;  // the simulation model it was recorded with (sim::kModelVersion then)
};

struct RecordedCommand {
    std::uint64_t tick = 0;  // the tick it acted on: the step that produced this tick
    std::int64_t seq = 0;
    std::string client;
    sim::ManualCommand command;
    std::optional<std::string> group;  // the group it was addressed to; none: every group
};

// Every event row as stored, for the review and the replay's viewers (recorded_inputs.hpp).
struct RecordedEvent {
    std::uint64_t tick = 0;  // the mission's tick when it happened (before the next step)
    std::string kind;
    std::string payload;  // JSON object
};

struct SessionLog {
    SessionRecord session;
    std::vector<RecordedCommand> commands;                        // by tick, then arrival
    std::vector<RecordedEvent> events;                            // by tick, then arrival
    std::vector<RecordedLinkChange> link_changes;                 // the "links" events, typed
    std::vector<RecordedLinkConditions> link_conditions;          // "link_conditions", typed
    std::vector<std::pair<std::uint64_t, std::uint64_t>> hashes;  // (tick, hash) by tick
    std::vector<std::uint64_t> keyframe_ticks;                    // ascending
};

class SessionStore {
public:
    // Opens an existing, migrated database. Throws DatabaseError. A read_only store may not
    // cache series (store_series throws).
    explicit SessionStore(const std::string& path,
                          Database::Access access = Database::Access::read_write);

    // Which sessions a list takes in: all, or those outside the operator studies (a trial's
    // session is its participant's data, for the experimenter alone).
    enum class Which { all, outside_studies };

    std::int64_t count(Which which = Which::all);
    // Newest first.
    std::vector<SessionRecord> list(std::int64_t offset, std::int64_t limit,
                                    Which which = Which::all);
    // A page of list() and count() read from one snapshot, so that a session the recorder commits
    // in between is not counted without being listed.
    struct Page {
        std::int64_t total = 0;
        std::vector<SessionRecord> sessions;
    };
    Page page(std::int64_t offset, std::int64_t limit, Which which = Which::all);
    // Whether a study's trial flew the session.
    bool in_study(std::int64_t id);
    std::optional<SessionRecord> find(std::int64_t id);
    // nullopt when there is no such session. Throws RecordingError naming the row when a
    // state-changing event (recorded_inputs.hpp) does not read back.
    std::optional<SessionLog> load(std::int64_t id);
    // The keyframe's bytes, "" when there is none at that tick.
    std::string keyframe(std::int64_t id, std::uint64_t tick);

    std::optional<std::string> cached_series(std::int64_t id);
    void store_series(std::int64_t id, int every, const std::string& json);

    Database& database() { return database_; }

private:
    Database database_;
};

}  // namespace db
