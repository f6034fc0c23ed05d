#include "db/recorder.hpp"

#include <ctime>
#include <map>

#include "db/database.hpp"
#include "db/statement.hpp"
#include "sim/simulation.hpp"

namespace db {
namespace {

std::string utc_now() {
    const std::time_t now = std::time(nullptr);
    std::tm parts{};
    gmtime_r(&now, &parts);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &parts);
    return text;
}

}  // namespace

Recorder::Recorder(const std::string& path, RecorderOptions options)
    : path_(path), options_(options) {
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
    Row row{Row::begin, id};
    row.start = start;
    row.text = utc_now();
    enqueue(std::move(row));
    return id;
}

void Recorder::command(std::int64_t session, std::uint64_t tick, std::int64_t seq,
                       const std::string& client, const sim::ManualCommand& c) {
    Row row{Row::command, session, tick, seq};
    row.values[0] = c.d_speed;
    row.values[1] = c.d_zones;
    row.values[2] = c.d_angle_deg;
    row.text = client;
    enqueue(std::move(row));
}

void Recorder::event(std::int64_t session, std::uint64_t tick, const std::string& kind,
                     const std::string& payload_json) {
    Row row{Row::event, session, tick};
    row.text = kind;
    row.text2 = payload_json;
    enqueue(std::move(row));
}

void Recorder::hash(std::int64_t session, std::uint64_t tick, std::uint64_t state_hash) {
    // SQLite integers are signed: the hash is stored as the same 64 bits.
    enqueue(Row{Row::hash, session, tick, static_cast<std::int64_t>(state_hash)});
}

bool Recorder::keyframe(std::int64_t session, std::uint64_t tick, std::string state) {
    std::lock_guard lock(mutex_);
    if (queued_keyframe_bytes_ + state.size() > options_.keyframe_backlog_bytes) {
        ++stats_.keyframes_deferred;
        return false;
    }
    queued_keyframe_bytes_ += state.size();
    Row row{Row::keyframe, session, tick};
    row.text2 = std::move(state);
    queue_.push_back(std::move(row));
    ++enqueued_;
    return true;
}

void Recorder::end_session(std::int64_t session, const std::string& reason) {
    Row row{Row::end, session};
    row.text = reason;
    row.text2 = utc_now();
    enqueue(std::move(row));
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
    Database database(path_);
    database.execute("PRAGMA synchronous=NORMAL");
    std::unique_lock lock(mutex_);
    for (;;) {
        wake_.wait_for(lock, options_.batch_interval,
                       [&] { return stopping_ || flush_wanted_ > written_; });
        std::vector<Row> rows;
        rows.swap(queue_);
        lock.unlock();
        if (!rows.empty()) {
            const auto started = std::chrono::steady_clock::now();
            database.execute("BEGIN");
            write_batch(database, rows);  // prepared per batch: microseconds against a commit
            database.execute("COMMIT");
            const double took =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            lock.lock();
            stats_.last_commit_s = took;
            stats_.max_commit_s = std::max(stats_.max_commit_s, took);
            ++stats_.batches;
            stats_.rows += rows.size();
        } else {
            lock.lock();
        }
        for (const Row& r : rows) {
            if (r.kind == Row::keyframe) {
                queued_keyframe_bytes_ -= r.text2.size();
                ++stats_.keyframes_written;
            }
        }
        written_ += rows.size();
        flushed_.notify_all();
        if (stopping_ && queue_.empty())
            return;
    }
}

void Recorder::write_batch(Database& database, const std::vector<Row>& rows) {
    Statement begin(database,
                    "INSERT INTO sessions (id, mission_name, scenario_json, seed, build_id, "
                    "tick_hz, started_at, robots, model) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    Statement command(database,
                      "INSERT INTO commands (session_id, tick, seq, client, d_speed, d_zones, "
                      "d_angle_deg) VALUES (?, ?, ?, ?, ?, ?, ?)");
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
    for (const Row& r : rows) {
        const auto tick = static_cast<std::int64_t>(r.tick);
        switch (r.kind) {
            case Row::begin:
                begin.bind(1, r.session)
                    .bind(2, r.start.mission_name)
                    .bind(3, r.start.scenario_json)
                    .bind(4, static_cast<std::int64_t>(r.start.seed))
                    .bind(5, r.start.build_id)
                    .bind(6, r.start.tick_hz)
                    .bind(7, r.text)
                    .bind(8, static_cast<std::int64_t>(r.start.robots))
                    .bind(9, static_cast<std::int64_t>(sim::kModelVersion))
                    .run();
                break;
            case Row::command:
                command.bind(1, r.session)
                    .bind(2, tick)
                    .bind(3, r.integer)
                    .bind(4, r.text)
                    .bind(5, r.values[0])
                    .bind(6, r.values[1])
                    .bind(7, r.values[2])
                    .run();
                break;
            case Row::event:
                event.bind(1, r.session).bind(2, tick).bind(3, r.text).bind(4, r.text2).run();
                break;
            case Row::hash:
                hash.bind(1, r.session).bind(2, tick).bind(3, r.integer).run();
                last_hashed[r.session] = std::max(last_hashed[r.session], r.tick);
                break;
            case Row::keyframe:
                keyframe.bind(1, r.session).bind(2, tick).bind_blob(3, r.text2).run();
                break;
            case Row::end:
                end.bind(1, r.text2).bind(2, r.text).bind(3, r.session).run();
                break;
        }
    }
    for (const auto& [session, tick] : last_hashed) {
        const auto t = static_cast<std::int64_t>(tick);
        last.bind(1, t).bind(2, session).bind(3, t).run();
    }
}

}  // namespace db
