#pragma once
// Wall-clock times as the store keeps them: ISO 8601 in UTC, to the second.
#include <string>

namespace db {

// Now, as "2026-12-22T06:40:00Z".
std::string utc_now();

}  // namespace db
