#pragma once
// One store, one recorder: the process that records into a session store holds an advisory lock
// (flock(2)) on a file beside it, PATH.lock, that names the holder (process id, host, since when).
// A second server on the same store is refused at start with the holder named, and the crash
// recovery that marks sessions left open as "crashed" runs only under the lock, so it never marks
// a session that another live process is recording. The kernel drops the lock when its holder
// exits, a crash included; a clean exit also removes the file.
//
// Readers (sessions list/show/export/verify, `sessions prune` and backups, all in SQLite
// transactions) need no lock.
#include <string>

#include "db/database.hpp"

namespace db {

// The store is held by another live process; what() names it.
class StoreBusy : public DatabaseError {
public:
    using DatabaseError::DatabaseError;
};

class StoreLock {
public:
    // Takes the lock of the store at `database_path` (none for ":memory:"). Throws StoreBusy when
    // another process holds it, DatabaseError when the lock file cannot be made.
    explicit StoreLock(const std::string& database_path);
    ~StoreLock();
    StoreLock(const StoreLock&) = delete;
    StoreLock& operator=(const StoreLock&) = delete;

    // "process 1234 on host lab-3 since 2026-12-19T03:41:00Z": what a refused second server says.
    const std::string& holder() const { return holder_; }

private:
    bool try_lock(const std::string& database_path);

    std::string path_;  // PATH.lock, "" when nothing is locked
    std::string holder_;
    int fd_ = -1;
};

}  // namespace db
