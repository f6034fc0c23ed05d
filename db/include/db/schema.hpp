#pragma once
// The session store's schema and its forward migrations (ARCHITECTURE.md section 5).
//
// `PRAGMA user_version` holds the schema version. Opening an older database applies every
// migration after its version, each in its own transaction; a database from a newer build is
// refused rather than guessed at.
#include "db/database.hpp"

namespace db {

// The version this build writes.
int current_schema_version();

// Brings `database` to current_schema_version(). Throws DatabaseError, leaving the file as it
// was, when the database is newer than this build or a migration fails.
void migrate(Database& database);

// Throws DatabaseError, naming the file, unless `database` is at current_schema_version(): for a
// connection that may only read (and so cannot migrate).
void check_readable(Database& database);

// Brings `database` to `target` (<= current_schema_version()) only: for tests of migrations.
void migrate_to(Database& database, int target);

}  // namespace db
