#include "db/database.hpp"

#include <sqlite3.h>

#include <cstring>

namespace db {
namespace {

// " (File too large)" after an I/O error, a full disk or a file that cannot be opened; "" for
// other errors, where the system's last errno says nothing about this one.
std::string system_reason(sqlite3* handle) {
    const int primary = sqlite3_errcode(handle) & 0xff;
    if (primary != SQLITE_IOERR && primary != SQLITE_FULL && primary != SQLITE_CANTOPEN)
        return "";
    const int errno_value = sqlite3_system_errno(handle);
    return errno_value != 0 ? std::string(" (") + std::strerror(errno_value) + ")" : "";
}

// `path` as an SQLite URI filename (file:...): '%', '?' and '#' percent-encoded.
std::string uri_of(const std::string& path) {
    std::string uri = "file:";
    for (const char c : path) {
        if (c == '%' || c == '?' || c == '#') {
            static constexpr char kHex[] = "0123456789ABCDEF";
            uri += '%';
            uri += kHex[(c >> 4) & 0xf];
            uri += kHex[c & 0xf];
        } else {
            uri += c;
        }
    }
    return uri;
}

// SQLite reads a file's header only when it is first used: read the schema now, so that a file
// that is not a database (or cannot be read) is found at open rather than at the first query.
int probe(sqlite3* handle) {
    return sqlite3_exec(handle, "SELECT 1 FROM sqlite_master LIMIT 1", nullptr, nullptr, nullptr);
}

}  // namespace

Database::Database(const std::string& path, Access access) : path_(path) {
    int rc = SQLITE_OK;
    if (access == Access::read_write) {
        open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
        rc = probe(handle_);
    } else {
        open(uri_of(path) + "?mode=ro", SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
        rc = probe(handle_);
        // A WAL store needs its shared-memory file, which a reader who may not write the folder
        // cannot create once the server has gone (a clean shutdown removes it): with no server
        // there is nothing to share, so read the file as it stands.
        if ((rc & 0xff) == SQLITE_CANTOPEN || (rc & 0xff) == SQLITE_READONLY) {
            sqlite3_close(handle_);
            handle_ = nullptr;
            open(uri_of(path) + "?immutable=1", SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
            rc = probe(handle_);
        }
    }
    if (rc != SQLITE_OK) {
        const std::string message = last_error();
        sqlite3_close(handle_);
        handle_ = nullptr;
        throw DatabaseError((rc & 0xff) == SQLITE_NOTADB
                                ? "'" + path + "' is not a SQLite database (" + message + ")"
                                : "cannot read database '" + path + "': " + message);
    }
}

void Database::open(const std::string& filename, int flags) {
    const int rc = sqlite3_open_v2(filename.c_str(), &handle_, flags, nullptr);
    if (rc != SQLITE_OK) {
        std::string message = handle_ ? last_error() : sqlite3_errstr(rc);
        sqlite3_close(handle_);
        handle_ = nullptr;
        throw DatabaseError("cannot open database '" + path_ + "': " + message);
    }
    sqlite3_busy_timeout(handle_, 5000);  // before the first read: a writer may hold the file
}

Database::~Database() {
    sqlite3_close(handle_);
}

void Database::execute(const std::string& sql) {
    char* error = nullptr;
    if (sqlite3_exec(handle_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
        std::string message = error ? error : "unknown error";
        sqlite3_free(error);
        message += system_reason(handle_);
        throw DatabaseError("SQL failed on '" + path_ + "' (" + message +
                            "): " + sql.substr(0, 200));
    }
}

std::string Database::last_error() const {
    return sqlite3_errmsg(handle_) + system_reason(handle_);
}

int Database::user_version() {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(handle_, "PRAGMA user_version", -1, &statement, nullptr) != SQLITE_OK) {
        throw DatabaseError("cannot read the schema version of '" + path_ + "': " + last_error());
    }
    int version = 0;
    if (sqlite3_step(statement) == SQLITE_ROW) {
        version = sqlite3_column_int(statement, 0);
    }
    sqlite3_finalize(statement);
    return version;
}

void Database::set_user_version(int version) {
    execute("PRAGMA user_version = " + std::to_string(version));
}

}  // namespace db
