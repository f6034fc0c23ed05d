#include "cli/open_store.hpp"

#include <filesystem>
#include <iostream>

#include "db/schema.hpp"

namespace server {
namespace {

// A store written by an older swarmpilot is migrated first, which needs write access once;
// throws, naming the file, when that cannot be done.
void migrate_if_older(const std::string& path) {
    int found = 0;
    {
        db::Database peek(path, db::Database::Access::read_only);
        found = peek.user_version();
    }
    if (found >= db::current_schema_version())
        return;  // current, or newer: SessionStore's reads refuse what they cannot read
    try {
        db::Database writable(path);
        db::migrate(writable);
    } catch (const std::exception& e) {
        throw db::DatabaseError(
            "'" + path + "' was written by an older swarmpilot (schema " + std::to_string(found) +
            ", this one reads " + std::to_string(db::current_schema_version()) +
            ") and must be opened once with write access to migrate it: " + e.what());
    }
}

}  // namespace

std::unique_ptr<db::SessionStore> open_store(const std::string& path, db::Database::Access access,
                                             const std::string& who) {
    if (!std::filesystem::is_regular_file(path)) {
        std::cerr << who << ": no session store at " << path << " (see --db)\n";
        return nullptr;
    }
    try {
        if (access == db::Database::Access::read_only) {
            migrate_if_older(path);
            auto store = std::make_unique<db::SessionStore>(path, access);
            db::check_readable(store->database());
            return store;
        }
        auto store = std::make_unique<db::SessionStore>(path, access);
        db::migrate(store->database());
        return store;
    } catch (const std::exception& e) {
        std::cerr << who << ": " << e.what() << "\n";
        return nullptr;
    }
}

}  // namespace server
