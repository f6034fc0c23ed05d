#include "db/session_store.hpp"

#include "db/statement.hpp"

namespace db {
namespace {

constexpr const char* kSessionColumns =
    "id, mission_name, scenario_json, seed, build_id, tick_hz, started_at, ended_at, end_reason, "
    "last_tick, robots, model";

SessionRecord read_session(const Statement& row) {
    SessionRecord s;
    s.id = row.int64(0);
    s.mission_name = row.text(1);
    s.scenario_json = row.text(2);
    s.seed = static_cast<std::uint64_t>(row.int64(3));
    s.build_id = row.text(4);
    s.tick_hz = row.real(5);
    s.started_at = row.text(6);
    if (!row.is_null(7))
        s.ended_at = row.text(7);
    if (!row.is_null(8))
        s.end_reason = row.text(8);
    s.last_tick = static_cast<std::uint64_t>(row.int64(9));
    s.robots = static_cast<int>(row.int64(10));
    s.model = static_cast<int>(row.int64(11));
    return s;
}

}  // namespace

SessionStore::SessionStore(const std::string& path, Database::Access access)
    : database_(path, access) {}

namespace {

// The sessions that `which` takes in, as a WHERE clause.
std::string where(SessionStore::Which which) {
    return which == SessionStore::Which::all
               ? ""
               : " WHERE id NOT IN (SELECT session_id FROM study_trials WHERE session_id IS NOT "
                 "NULL)";
}

}  // namespace

std::int64_t SessionStore::count(Which which) {
    Statement q(database_, "SELECT COUNT(*) FROM sessions" + where(which));
    q.step();
    return q.int64(0);
}

SessionStore::Page SessionStore::page(std::int64_t offset, std::int64_t limit, Which which) {
    database_.execute("BEGIN");  // deferred: a read snapshot from the first query to COMMIT
    try {
        Page page{count(which), list(offset, limit, which)};
        database_.execute("COMMIT");
        return page;
    } catch (...) {
        database_.execute("ROLLBACK");
        throw;
    }
}

std::vector<SessionRecord> SessionStore::list(std::int64_t offset, std::int64_t limit,
                                              Which which) {
    Statement q(database_, std::string("SELECT ") + kSessionColumns + " FROM sessions" +
                               where(which) + " ORDER BY id DESC LIMIT ? OFFSET ?");
    q.bind(1, limit).bind(2, offset);
    std::vector<SessionRecord> out;
    while (q.step())
        out.push_back(read_session(q));
    return out;
}

bool SessionStore::in_study(std::int64_t id) {
    Statement q(database_, "SELECT 1 FROM study_trials WHERE session_id = ? LIMIT 1");
    q.bind(1, id);
    return q.step();
}

std::optional<SessionRecord> SessionStore::find(std::int64_t id) {
    Statement q(database_,
                std::string("SELECT ") + kSessionColumns + " FROM sessions WHERE id = ?");
    q.bind(1, id);
    if (!q.step())
        return std::nullopt;
    return read_session(q);
}

namespace {

// Reads an event's payload with `parse`, naming the session and tick when it cannot.
template <class Parse>
auto typed_event(std::int64_t session, const RecordedEvent& e, Parse parse) {
    try {
        return parse(e.payload);
    } catch (const RecordingError& error) {
        throw RecordingError("session " + std::to_string(session) + ", event at tick " +
                             std::to_string(e.tick) + ": " + error.what());
    }
}

}  // namespace

std::optional<SessionLog> SessionStore::load(std::int64_t id) {
    auto session = find(id);
    if (!session)
        return std::nullopt;
    SessionLog log;
    log.session = std::move(*session);
    Statement commands(database_,
                       "SELECT tick, seq, client, d_speed, d_zones, d_angle_deg, group_name "
                       "FROM commands WHERE session_id = ? ORDER BY tick, rowid");
    commands.bind(1, id);
    while (commands.step()) {
        log.commands.push_back(
            {static_cast<std::uint64_t>(commands.int64(0)),
             commands.int64(1),
             commands.text(2),
             {commands.real(3), commands.real(4), commands.real(5)},
             commands.is_null(6) ? std::nullopt : std::optional<std::string>(commands.text(6))});
    }
    Statement events(database_,
                     "SELECT tick, kind, payload FROM events WHERE session_id = ? "
                     "ORDER BY tick, rowid");
    events.bind(1, id);
    while (events.step()) {
        RecordedEvent e{static_cast<std::uint64_t>(events.int64(0)), events.text(1),
                        events.text(2)};
        if (e.kind == "links")
            log.link_changes.push_back({e.tick, typed_event(id, e, parse_link_change)});
        if (e.kind == "link_conditions")
            log.link_conditions.push_back({e.tick, typed_event(id, e, parse_link_conditions)});
        log.events.push_back(std::move(e));
    }
    Statement hashes(database_, "SELECT tick, hash FROM hashes WHERE session_id = ? ORDER BY tick");
    hashes.bind(1, id);
    while (hashes.step()) {
        log.hashes.emplace_back(static_cast<std::uint64_t>(hashes.int64(0)),
                                static_cast<std::uint64_t>(hashes.int64(1)));
    }
    Statement keyframes(database_, "SELECT tick FROM keyframes WHERE session_id = ? ORDER BY tick");
    keyframes.bind(1, id);
    while (keyframes.step())
        log.keyframe_ticks.push_back(static_cast<std::uint64_t>(keyframes.int64(0)));
    return log;
}

std::string SessionStore::keyframe(std::int64_t id, std::uint64_t tick) {
    Statement q(database_, "SELECT state FROM keyframes WHERE session_id = ? AND tick = ?");
    q.bind(1, id).bind(2, static_cast<std::int64_t>(tick));
    return q.step() ? q.blob(0) : std::string();
}

std::optional<std::string> SessionStore::cached_series(std::int64_t id) {
    Statement q(database_, "SELECT json FROM series WHERE session_id = ?");
    q.bind(1, id);
    if (!q.step())
        return std::nullopt;
    return q.text(0);
}

void SessionStore::store_series(std::int64_t id, int every, const std::string& json) {
    Statement q(database_,
                "INSERT OR REPLACE INTO series (session_id, every, json) VALUES (?, ?, ?)");
    q.bind(1, id).bind(2, static_cast<std::int64_t>(every)).bind(3, json).run();
}

}  // namespace db
