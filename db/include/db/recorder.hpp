#pragma once
// Records live missions into the session store from a writer thread of its own (ARCHITECTURE.md
// section 5): the caller's calls only queue, so the real-time loop never waits for the disk. The
// writer commits what has queued at most every `batch_interval` in one transaction, in WAL mode
// with synchronous=NORMAL: a crashed process loses at most the last batch. Commands, events and
// hashes are never dropped; when the disk falls behind, keyframes are refused (deferred: the
// caller offers the next one later) until the backlog drains.
//
// A write that fails (disk full, file size limit, I/O error) stops the recording of the sessions in
// that batch, never the caller: the batch is rolled back, so what was committed before stays
// whole; those sessions are marked ended with reason "incomplete" (retried every batch interval
// until the mark itself fits) and their later rows are dropped. A session begun afterwards is
// recorded again once writes succeed, without a restart.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "db/recorded_inputs.hpp"
#include "db/retention.hpp"
#include "db/store_lock.hpp"
#include "sim/manual_command.hpp"

namespace db {

class Database;

struct SessionStart {
    std::string mission_name;
    std::string scenario_json;  // the scenario's source text
    std::uint64_t seed = 0;     // the seed the mission runs with (may differ from the text's)
    std::string build_id;
    double tick_hz = 30;
    int robots = 0;
};

// A session whose recording stopped because a write failed.
struct RecordingFailure {
    std::int64_t session = 0;
    std::uint64_t last_stored_tick = 0;  // the last tick whose hash was committed (0: none)
    std::string error;                   // SQLite's message
};

struct RecorderOptions {
    std::chrono::milliseconds batch_interval{250};   // at most this much data per transaction
    std::size_t keyframe_backlog_bytes = 32u << 20;  // unwritten keyframe bytes before deferring
    // Called on the writer thread once per stopped session, e.g. to log it. May be empty.
    std::function<void(const RecordingFailure&)> on_failure;
    // Applied by the writer at start, when a session ends and at least every prune_interval.
    RetentionRule retention;
    std::chrono::seconds prune_interval{60};
    // Called on the writer thread with the sessions retention deleted. May be empty.
    std::function<void(const std::vector<std::int64_t>&)> on_pruned;
};

struct RecorderStats {
    std::uint64_t batches = 0;
    std::uint64_t rows = 0;
    std::uint64_t keyframes_written = 0;
    std::uint64_t keyframes_deferred = 0;  // keyframes refused while the writer was behind
    std::uint64_t queued_rows = 0;         // waiting for the writer now
    double last_commit_s = 0, max_commit_s = 0;
    int sessions_marked_crashed = 0;     // at open: sessions a crash had left open
    std::uint64_t write_errors = 0;      // batches that failed and were rolled back
    std::uint64_t sessions_stopped = 0;  // sessions whose recording a failed write stopped
    std::uint64_t rows_dropped = 0;      // rows lost with a failed batch or after it
    std::uint64_t sessions_pruned = 0;   // deleted by the retention rule
    bool writing = true;                 // false from a failed write until one succeeds
};

class Recorder {
public:
    // Takes the store's lock (db/store_lock.hpp), opens the database (migrated already), switches
    // it to WAL, marks every session that a crash left open as ended with reason "crashed", and
    // starts the writer. Throws StoreBusy when another process records into the store, naming
    // it, and DatabaseError.
    explicit Recorder(const std::string& path, RecorderOptions options = {});
    // Commits everything queued, then stops the writer.
    ~Recorder();
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    // All thread-safe and quick. `tick` is the mission's tick: for a command the tick it acts on
    // (the step that produces it), for the others the tick when it happened.
    std::int64_t begin_session(const SessionStart& start);  // the new session's id, at once
    // `group`: the group the command was addressed to, none for every group.
    void command(std::int64_t session, std::uint64_t tick, std::int64_t seq,
                 const std::string& client, const sim::ManualCommand& command,
                 const std::optional<std::string>& group = std::nullopt);
    void link_change(std::int64_t session, std::uint64_t tick, LinkChange change);
    void mission_action(std::int64_t session, std::uint64_t tick, MissionAction action,
                        std::int64_t by);
    // What changes nothing in the simulation (joins, hand-overs): `payload_json` an object.
    void event(std::int64_t session, std::uint64_t tick, const std::string& kind,
               std::string payload_json);
    void hash(std::int64_t session, std::uint64_t tick, std::uint64_t state_hash);
    // False (nothing queued, counted as deferred) while the writer is behind.
    bool keyframe(std::int64_t session, std::uint64_t tick, std::string state);
    void end_session(std::int64_t session, const std::string& reason);

    // Blocks until everything queued before the call is committed.
    void flush();
    RecorderStats stats() const;

private:
    // One queued write, by what it is.
    struct Begin {
        SessionStart start;
        std::string started_at;
    };
    struct Command {
        std::uint64_t tick;
        std::int64_t seq;
        std::string client;
        sim::ManualCommand command;
        std::optional<std::string> group;
    };
    struct Links {
        std::uint64_t tick;
        LinkChange change;
    };
    struct Action {
        std::uint64_t tick;
        MissionAction action;
        std::int64_t by;
    };
    struct Event {
        std::uint64_t tick;
        std::string kind, payload;
    };
    struct Hash {
        std::uint64_t tick, hash;
    };
    struct Keyframe {
        std::uint64_t tick;
        std::string state;
    };
    struct End {
        std::string reason, ended_at;
    };
    struct Row {
        std::int64_t session;
        std::variant<Begin, Command, Links, Action, Event, Hash, Keyframe, End> what;
    };

    void enqueue(Row row);
    void writer_loop();
    // Writes `rows` in one transaction; false (rolled back, the sessions stopped) on an error.
    bool commit_batch(Database& database, const std::vector<Row>& rows);
    // The batch's statements; returns each session's last hashed tick in it.
    std::map<std::int64_t, std::uint64_t> write_batch(Database& database,
                                                      const std::vector<Row>& rows);
    void stop_sessions(const std::vector<Row>& rows, const std::string& error);
    // Writes the "incomplete" marks still owed; keeps those that do not fit yet.
    void mark_incomplete(Database& database);
    void apply_retention(Database& database);
    static std::size_t keyframe_bytes(const Row& row);

    const std::string path_;
    const StoreLock lock_;  // before the crash recovery, which only the holder may do
    const RecorderOptions options_;
    std::unique_ptr<Database> writer_database_;  // the writer thread's own connection
    mutable std::mutex mutex_;
    std::condition_variable wake_, flushed_;
    std::vector<Row> queue_;
    std::size_t queued_keyframe_bytes_ = 0;
    std::uint64_t enqueued_ = 0, written_ = 0, flush_wanted_ = 0;  // rows, for flush()
    bool stopping_ = false;
    std::int64_t next_session_ = 1;
    RecorderStats stats_;
    // The writer's own: sessions it no longer records, the marks it still owes, and each
    // session's last committed hash tick.
    std::set<std::int64_t> stopped_;
    std::set<std::int64_t> unmarked_;
    std::map<std::int64_t, std::uint64_t> committed_tick_;
    std::thread writer_;
};

}  // namespace db
