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

}  // namespace

Database::Database(const std::string& path) {
    const int rc = sqlite3_open_v2(path.c_str(), &handle_,
                                   SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
    if (rc != SQLITE_OK) {
        std::string message = handle_ ? sqlite3_errmsg(handle_) : sqlite3_errstr(rc);
        sqlite3_close(handle_);
        handle_ = nullptr;
        throw DatabaseError("cannot open database '" + path + "': " + message);
    }
    sqlite3_busy_timeout(handle_, 5000);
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
        throw DatabaseError("SQL failed (" + message + "): " + sql.substr(0, 200));
    }
}

std::string Database::last_error() const {
    return sqlite3_errmsg(handle_) + system_reason(handle_);
}

int Database::user_version() {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(handle_, "PRAGMA user_version", -1, &statement, nullptr) != SQLITE_OK) {
        throw DatabaseError(std::string("cannot read user_version: ") + sqlite3_errmsg(handle_));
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
