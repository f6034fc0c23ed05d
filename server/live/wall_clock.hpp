#pragma once
// The server's wall clock, for the timestamps that clients compare with theirs (frame sent_at,
// pong server_time). Never used by the simulation.
#include <chrono>

namespace server {

// Seconds since the Unix epoch.
inline double unix_now() {
    using namespace std::chrono;
    return duration<double>(system_clock::now().time_since_epoch()).count();
}

}  // namespace server
