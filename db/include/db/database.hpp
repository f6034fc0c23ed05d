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
    // How a connection may use its file. read_only never writes (no journal, no migration), so
    // that a store the user may only read can be listed, exported and verified.
    enum class Access { read_write, read_only };

    // Opens the file at `path` (read_write creates it when missing); ":memory:" for an in-memory
    // database. Throws, naming the file, when it cannot be opened or is not a SQLite database.
    explicit Database(const std::string& path, Access access = Access::read_write);
    ~Database();
    Database(const Database&) = delete;
    Database& operator=(const Database&) = delete;

    // Runs one or more SQL statements that return no rows.
    void execute(const std::string& sql);
    int user_version();
    void set_user_version(int version);
    // The raw connection, for db::Statement.
    sqlite3* handle() const { return handle_; }
    // The file as given, for messages that name it.
    const std::string& path() const { return path_; }
    // SQLite's message for the last error, with the system's reason when there is one ("disk I/O
    // error (File too large)"), so that a full disk says so.
    std::string last_error() const;

private:
    void open(const std::string& filename, int flags);

    std::string path_;
    sqlite3* handle_ = nullptr;
};

}  // namespace db
