#include "db/recorder.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <optional>

#include "db/database.hpp"
#include "db/statement.hpp"
#include "db/utc_time.hpp"
#include "sim/simulation.hpp"

namespace db {
namespace {

template <class... Handlers>
struct Overloaded : Handlers... {
    using Handlers::operator()...;
};

// Runs `body` in one transaction; on an error rolls back and returns SQLite's message.
std::optional<std::string> try_transaction(Database& database, const std::function<void()>& body) {
    try {
        database.execute("BEGIN");
        body();
        database.execute("COMMIT");
        return std::nullopt;
    } catch (const DatabaseError& e) {
        try {
            database.execute("ROLLBACK");
        } catch (const DatabaseError&) {
            // SQLite rolls back by itself after some errors; there was nothing left to undo.
        }
        return e.what();
    }
}

}  // namespace

Recorder::Recorder(const std::string& path, RecorderOptions options)
    : path_(path), lock_(path), options_(options) {
    Database database(path_);
    database.execute("PRAGMA journal_mode=WAL");
    {
        Statement open(database, "SELECT COUNT(*) FROM sessions WHERE ended_at IS NULL");
        open.step();
        stats_.sessions_marked_crashed = static_cast<int>(open.int64(0));
    }
    Statement crashed(database,
                      "UPDATE sessions SET ended_at = ?, end_reason = 'crashed' "
                      "WHERE ended_at IS NULL");
    crashed.bind(1, utc_now()).run();
    Statement last(database, "SELECT COALESCE(MAX(id), 0) FROM sessions");
    last.step();
    next_session_ = last.int64(0) + 1;
    // The writer's connection is opened here, with its log files, rather than on the writer's
    // thread: an error then is the constructor's to report, and a process that later runs out of
    // descriptors (or of room) has its store open already instead of losing the writer thread.
    writer_database_ = std::make_unique<Database>(path_);
    writer_database_->execute("PRAGMA synchronous=NORMAL");
    writer_ = std::thread([this] { writer_loop(); });
}

Recorder::~Recorder() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    writer_.join();
}

void Recorder::enqueue(Row row) {
    {
        std::lock_guard lock(mutex_);
        queue_.push_back(std::move(row));
        ++enqueued_;
    }
}

std::int64_t Recorder::begin_session(const SessionStart& start) {
    std::int64_t id;
    {
        std::lock_guard lock(mutex_);
        id = next_session_++;
    }
    enqueue({id, Begin{start, utc_now()}});
    return id;
}

void Recorder::command(std::int64_t session, std::uint64_t tick, std::int64_t seq,
                       const std::string& client, const sim::ManualCommand& c,
                       const std::optional<std::string>& group) {
    enqueue({session, Command{tick, seq, client, c, group}});
}

void Recorder::link_change(std::int64_t session, std::uint64_t tick, LinkChange change) {
    enqueue({session, Links{tick, std::move(change)}});
}

void Recorder::mission_action(std::int64_t session, std::uint64_t tick, MissionAction action,
                              std::int64_t by) {
    enqueue({session, Action{tick, action, by}});
}

void Recorder::event(std::int64_t session, std::uint64_t tick, const std::string& kind,
                     std::string payload_json) {
    enqueue({session, Event{tick, kind, std::move(payload_json)}});
}

void Recorder::hash(std::int64_t session, std::uint64_t tick, std::uint64_t state_hash) {
    enqueue({session, Hash{tick, state_hash}});
}

bool Recorder::keyframe(std::int64_t session, std::uint64_t tick, std::string state) {
    std::lock_guard lock(mutex_);
    if (queued_keyframe_bytes_ + state.size() > options_.keyframe_backlog_bytes) {
        ++stats_.keyframes_deferred;
        return false;
    }
    queued_keyframe_bytes_ += state.size();
    queue_.push_back({session, Keyframe{tick, std::move(state)}});
    ++enqueued_;
    return true;
}

void Recorder::end_session(std::int64_t session, const std::string& reason) {
    enqueue({session, End{reason, utc_now()}});
}

std::size_t Recorder::keyframe_bytes(const Row& row) {
    const auto* keyframe = std::get_if<Keyframe>(&row.what);
    return keyframe ? keyframe->state.size() : 0;
}

void Recorder::flush() {
    std::unique_lock lock(mutex_);
    const auto target = enqueued_;
    flush_wanted_ = std::max(flush_wanted_, target);
    wake_.notify_all();
    flushed_.wait(lock, [&] { return written_ >= target; });
}

RecorderStats Recorder::stats() const {
    std::lock_guard lock(mutex_);
    RecorderStats s = stats_;
    s.queued_rows = queue_.size();
    return s;
}

void Recorder::writer_loop() {
    Database& database = *writer_database_;
    auto last_prune = std::chrono::steady_clock::time_point{};  // at once, the first time
    std::unique_lock lock(mutex_);
    for (;;) {
        wake_.wait_for(lock, options_.batch_interval,
                       [&] { return stopping_ || flush_wanted_ > written_; });
        std::vector<Row> rows;
        rows.swap(queue_);
        // A stopped session's rows are dropped: its recording has a gap, replay could not use them.
        const auto dropped = std::erase_if(rows, [&](const Row& r) {
            if (stopped_.count(r.session) == 0)
                return false;
            queued_keyframe_bytes_ -= keyframe_bytes(r);
            return true;
        });
        lock.unlock();
        bool written = true;
        if (!rows.empty())
            written = commit_batch(database, rows);
        if (!unmarked_.empty())
            mark_incomplete(database);
        const bool ended = std::any_of(rows.begin(), rows.end(), [](const Row& r) {
            return std::holds_alternative<End>(r.what);
        });
        const auto now = std::chrono::steady_clock::now();
        if (options_.retention.any() && (ended || now - last_prune >= options_.prune_interval)) {
            last_prune = now;
            apply_retention(database);
        }
        lock.lock();
        stats_.rows_dropped += dropped + (written ? 0 : rows.size());
        for (const Row& r : rows) {
            if (std::holds_alternative<Keyframe>(r.what)) {
                queued_keyframe_bytes_ -= keyframe_bytes(r);
                stats_.keyframes_written += written ? 1 : 0;
            }
        }
        written_ += rows.size() + dropped;
        flushed_.notify_all();
        if (stopping_ && queue_.empty())
            return;
    }
}

bool Recorder::commit_batch(Database& database, const std::vector<Row>& rows) {
    const auto started = std::chrono::steady_clock::now();
    std::map<std::int64_t, std::uint64_t> hashed;
    // The statements are prepared per batch: microseconds against a commit.
    const auto error = try_transaction(database, [&] { hashed = write_batch(database, rows); });
    if (error) {
        stop_sessions(rows, *error);
        return false;
    }
    for (const auto& [session, tick] : hashed)
        committed_tick_[session] = std::max(committed_tick_[session], tick);
    for (const Row& r : rows) {
        if (std::holds_alternative<End>(r.what))
            committed_tick_.erase(r.session);
    }
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::lock_guard lock(mutex_);
    stats_.last_commit_s = took;
    stats_.max_commit_s = std::max(stats_.max_commit_s, took);
    ++stats_.batches;
    stats_.rows += rows.size();
    stats_.writing = true;
    return true;
}

void Recorder::stop_sessions(const std::vector<Row>& rows, const std::string& error) {
    std::vector<RecordingFailure> failures;
    for (const Row& r : rows) {
        if (stopped_.insert(r.session).second) {
            unmarked_.insert(r.session);
            failures.push_back({r.session, committed_tick_[r.session], error});
        }
    }
    {
        std::lock_guard lock(mutex_);
        ++stats_.write_errors;
        stats_.sessions_stopped += failures.size();
        stats_.writing = false;
    }
    if (options_.on_failure) {
        for (const auto& failure : failures)
            options_.on_failure(failure);
    }
}

void Recorder::apply_retention(Database& database) {
    std::vector<std::int64_t> deleted;
    try {
        deleted = prune_sessions(database, options_.retention);
    } catch (const DatabaseError&) {
        return;  // a full disk, say: the next attempt may do better, and nothing was half-deleted
    }
    if (deleted.empty())
        return;
    {
        std::lock_guard lock(mutex_);
        stats_.sessions_pruned += deleted.size();
    }
    if (options_.on_pruned)
        options_.on_pruned(deleted);
}

void Recorder::mark_incomplete(Database& database) {
    auto mark = [&] {
        Statement update(database,
                         "UPDATE sessions SET ended_at = ?, end_reason = 'incomplete' "
                         "WHERE id = ? AND ended_at IS NULL");
        const std::string now = utc_now();
        for (const std::int64_t session : unmarked_)
            update.bind(1, now).bind(2, session).run();
    };
    if (try_transaction(database, mark)) {
        // The log (WAL) may be what is full: move it into the database and truncate it, which
        // can free the room the mark needs; a failure here changes nothing.
        try {
            database.execute("PRAGMA wal_checkpoint(TRUNCATE)");
        } catch (const DatabaseError&) {
        }
        if (try_transaction(database, mark))
            return;  // still no room: tried again after the next batch
    }
    unmarked_.clear();
}

std::map<std::int64_t, std::uint64_t> Recorder::write_batch(Database& database,
                                                            const std::vector<Row>& rows) {
    Statement begin(database,
                    "INSERT INTO sessions (id, mission_name, scenario_json, seed, build_id, "
                    "tick_hz, started_at, robots, model) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    Statement command(database,
                      "INSERT INTO commands (session_id, tick, seq, client, d_speed, d_zones, "
                      "d_angle_deg, group_name) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    Statement event(database,
                    "INSERT INTO events (session_id, tick, kind, payload) VALUES (?, ?, ?, ?)");
    Statement hash(database,
                   "INSERT OR REPLACE INTO hashes (session_id, tick, hash) VALUES (?, ?, ?)");
    Statement keyframe(
        database, "INSERT OR REPLACE INTO keyframes (session_id, tick, state) VALUES (?, ?, ?)");
    Statement end(
        database,
        "UPDATE sessions SET ended_at = ?, end_reason = ? WHERE id = ? AND ended_at IS NULL");
    Statement last(database, "UPDATE sessions SET last_tick = ? WHERE id = ? AND last_tick < ?");
    std::map<std::int64_t, std::uint64_t> last_hashed;
    auto as_int = [](std::uint64_t v) { return static_cast<std::int64_t>(v); };
    auto write_event = [&](std::int64_t session, std::uint64_t tick, const std::string& kind,
                           const std::string& payload) {
        event.bind(1, session).bind(2, as_int(tick)).bind(3, kind).bind(4, payload).run();
    };
    for (const Row& r : rows) {
        const std::int64_t id = r.session;
        std::visit(
            Overloaded{
                [&](const Begin& b) {
                    begin.bind(1, id)
                        .bind(2, b.start.mission_name)
                        .bind(3, b.start.scenario_json)
                        .bind(4, as_int(b.start.seed))
                        .bind(5, b.start.build_id)
                        .bind(6, b.start.tick_hz)
                        .bind(7, b.started_at)
                        .bind(8, static_cast<std::int64_t>(b.start.robots))
                        .bind(9, static_cast<std::int64_t>(sim::kModelVersion))
                        .run();
                },
                [&](const Command& c) {
                    command.bind(1, id)
                        .bind(2, as_int(c.tick))
                        .bind(3, c.seq)
                        .bind(4, c.client)
                        .bind(5, c.command.d_speed)
                        .bind(6, c.command.d_zones)
                        .bind(7, c.command.d_angle_deg);
                    if (c.group)
                        command.bind(8, *c.group);
                    else
                        command.bind_null(8);
                    command.run();
                },
                [&](const Links& l) {
                    write_event(id, l.tick, "links", link_change_payload(l.change));
                },
                [&](const Action& a) {
                    write_event(id, a.tick, event_kind(a.action), mission_action_payload(a.by));
                },
                [&](const Event& e) { write_event(id, e.tick, e.kind, e.payload); },
                [&](const Hash& h) {
                    // SQLite integers are signed: the hash is stored as the same 64 bits.
                    hash.bind(1, id).bind(2, as_int(h.tick)).bind(3, as_int(h.hash)).run();
                    last_hashed[id] = std::max(last_hashed[id], h.tick);
                },
                [&](const Keyframe& k) {
                    keyframe.bind(1, id).bind(2, as_int(k.tick)).bind_blob(3, k.state).run();
                },
                [&](const End& e) { end.bind(1, e.ended_at).bind(2, e.reason).bind(3, id).run(); },
            },
            r.what);
    }
    for (const auto& [session, tick] : last_hashed) {
        const auto t = static_cast<std::int64_t>(tick);
        last.bind(1, t).bind(2, session).bind(3, t).run();
    }
    return last_hashed;
}

}  // namespace db
