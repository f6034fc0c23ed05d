#pragma once
// A thin owner of one SQLite connection: open, execute, read `PRAGMA user_version`.
// Errors are thrown as db::DatabaseError with SQLite's message and the statement that failed.
#include <stdexcept>
#include <string>

struct sqlite3;

namespace db {

class DatabaseError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class Database {
public:
    // Opens (creating if missing) the file at `path`; ":memory:" for an in-memory database.
    explicit Database(const std::string& path);
    ~Database();
    Database(const Database&) = delete;
    Database& operator=(const Database&) = delete;

    // Runs one or more SQL statements that return no rows.
    void execute(const std::string& sql);
    int user_version();
    void set_user_version(int version);
    // The raw connection, for db::Statement.
    sqlite3* handle() const { return handle_; }
    // SQLite's message for the last error, with the system's reason when there is one ("disk I/O
    // error (File too large)"), so that a full disk says so.
    std::string last_error() const;

private:
    sqlite3* handle_ = nullptr;
};

}  // namespace db
