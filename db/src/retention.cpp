#include "db/retention.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <optional>

#include "db/database.hpp"
#include "db/statement.hpp"

namespace db {
namespace {

std::int64_t pragma_value(Database& database, const char* pragma) {
    Statement statement(database, std::string("PRAGMA ") + pragma);
    return statement.step() ? statement.int64(0) : 0;
}

// The oldest finished session, skipping the newest `keep` sessions (0: none skipped) and every
// session that a study's trial flew (a study's data is deleted with the study, never by age).
std::optional<std::int64_t> oldest_deletable(Database& database, std::int64_t keep) {
    Statement oldest(database,
                     "SELECT id FROM sessions WHERE ended_at IS NOT NULL AND id NOT IN "
                     "(SELECT id FROM sessions ORDER BY id DESC LIMIT ?) AND id NOT IN "
                     "(SELECT session_id FROM study_trials WHERE session_id IS NOT NULL) "
                     "ORDER BY id LIMIT 1");
    oldest.bind(1, keep);
    if (!oldest.step())
        return std::nullopt;
    return oldest.int64(0);
}

std::int64_t session_count(Database& database) {
    Statement count(database, "SELECT COUNT(*) FROM sessions");
    count.step();
    return count.int64(0);
}

void delete_session(Database& database, std::int64_t id) {
    database.execute("BEGIN");
    try {
        for (const char* table : {"commands", "events", "keyframes", "hashes", "series"}) {
            Statement rows(database, std::string("DELETE FROM ") + table + " WHERE session_id = ?");
            rows.bind(1, id).run();
        }
        Statement session(database, "DELETE FROM sessions WHERE id = ?");
        session.bind(1, id).run();
        database.execute("COMMIT");
    } catch (...) {
        database.execute("ROLLBACK");
        throw;
    }
}

}  // namespace

std::uint64_t stored_bytes(Database& database) {
    const auto pages = pragma_value(database, "page_count");
    const auto free_pages = pragma_value(database, "freelist_count");
    return static_cast<std::uint64_t>((pages - free_pages) * pragma_value(database, "page_size"));
}

std::vector<std::int64_t> prune_sessions(Database& database, const RetentionRule& rule) {
    std::vector<std::int64_t> deleted;
    auto over_count = [&] {
        return rule.keep_sessions && session_count(database) > *rule.keep_sessions;
    };
    auto over = [&] {
        return over_count() || (rule.max_bytes > 0 && stored_bytes(database) > rule.max_bytes);
    };
    while (over()) {
        // Over the byte cap every finished session may go; over the count, the newest N stay.
        const std::int64_t keep = over_count() ? *rule.keep_sessions : 0;
        const auto id = oldest_deletable(database, keep);
        if (!id)
            break;  // only live sessions left
        delete_session(database, *id);
        deleted.push_back(*id);
    }
    return deleted;
}

std::vector<std::int64_t> prune_to(Database& database, std::int64_t keep) {
    std::vector<std::int64_t> deleted;
    while (const auto id = oldest_deletable(database, keep)) {
        delete_session(database, *id);
        deleted.push_back(*id);
    }
    return deleted;
}

std::uint64_t backup_database(const std::string& from, const std::string& to) {
    if (!std::filesystem::is_regular_file(from))
        throw DatabaseError("backup: no session store at " + from);
    if (std::filesystem::exists(to))
        throw DatabaseError("backup: " + to + " exists already; choose a new name");
    const std::string partial = to + ".partial";
    std::filesystem::remove(partial);
    Database source(from, Database::Access::read_only);  // a copy needs no write to the original
    std::uint64_t bytes = 0;
    {
        Database target(partial);
        sqlite3_backup* backup =
            sqlite3_backup_init(target.handle(), "main", source.handle(), "main");
        if (!backup)
            throw DatabaseError("backup: " + std::string(sqlite3_errmsg(target.handle())));
        const int rc = sqlite3_backup_step(backup, -1);
        const auto pages = static_cast<std::uint64_t>(sqlite3_backup_pagecount(backup));
        sqlite3_backup_finish(backup);
        if (rc != SQLITE_DONE) {
            const std::string message = sqlite3_errstr(rc);
            std::filesystem::remove(partial);
            throw DatabaseError("backup of " + from + " failed: " + message);
        }
        bytes = pages * static_cast<std::uint64_t>(pragma_value(target, "page_size"));
    }
    std::filesystem::rename(partial, to);
    return bytes;
}

}  // namespace db
