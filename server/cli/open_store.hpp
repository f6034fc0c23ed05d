#pragma once
// The session store as the command line opens it (`sessions`, `study`): an existing file,
// migrated first when an older swarmpilot wrote it. Commands that only read open it read-only,
// so that a store the user may not write still serves them.
#include <memory>
#include <string>

#include "db/session_store.hpp"

namespace server {

// nullptr, with the reason on stderr after `who` ("swarmpilot sessions"), when it cannot be.
std::unique_ptr<db::SessionStore> open_store(const std::string& path, db::Database::Access access,
                                             const std::string& who);

}  // namespace server
