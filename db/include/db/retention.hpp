#pragma once
// Retention and backup of the session store, so that a server left running for months does not
// fill its disk (1,000 robots record about 34 MB an hour) and its recordings can be copied while
// it runs.
//
// Only finished sessions (ended_at set) are ever deleted, oldest first; a session still being
// recorded never is. Deleted rows free pages that later sessions reuse: the file stops growing
// rather than shrinking (VACUUM would shrink it, but rewrites the whole file).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace db {

class Database;

struct RetentionRule {
    // Keep the newest N sessions (live ones count, and are never deleted): 0 keeps no finished
    // one; nullopt keeps all.
    std::optional<std::int64_t> keep_sessions;
    std::uint64_t max_bytes = 0;  // delete until the stored data is at most this; 0: no cap
    bool any() const { return keep_sessions || max_bytes > 0; }
};

// The bytes the database's data takes: its pages less the free ones (the write-ahead log not
// counted; it is folded in at checkpoints).
std::uint64_t stored_bytes(Database& database);

// Deletes what `rule` says, each session with its commands, events, keyframes, hashes and series
// in one transaction; returns the ids deleted, oldest first. `keep_sessions` < 0 is not allowed.
std::vector<std::int64_t> prune_sessions(Database& database, const RetentionRule& rule);
// By hand: the finished sessions other than the newest `keep` (0: every finished one).
std::vector<std::int64_t> prune_to(Database& database, std::int64_t keep);

// Copies the database at `from` into a new file `to` with SQLite's online backup, in one step so
// that a server writing meanwhile neither waits nor forces a restart of the copy; the copy is
// written beside `to` and renamed into place when whole. Throws DatabaseError (also when `to`
// exists). Returns the bytes copied.
std::uint64_t backup_database(const std::string& from, const std::string& to);

}  // namespace db
