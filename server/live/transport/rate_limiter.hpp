#pragma once
// A token bucket: `rate` messages a second on average, bursts of up to `burst`.
#include <algorithm>
#include <chrono>

namespace server {

class RateLimiter {
public:
    using Clock = std::chrono::steady_clock;

    // rate > 0 (messages/s), burst >= 1 (messages). Starts full.
    RateLimiter(double rate, double burst) : rate_(rate), burst_(burst), tokens_(burst) {}

    // True when one more message is allowed at `now` (and takes it).
    bool allow(Clock::time_point now) {
        if (started_) {
            const double elapsed = std::chrono::duration<double>(now - last_).count();
            tokens_ = std::min(burst_, tokens_ + std::max(0.0, elapsed) * rate_);
        }
        started_ = true;
        last_ = now;
        if (tokens_ < 1.0)
            return false;
        tokens_ -= 1.0;
        return true;
    }

private:
    double rate_, burst_, tokens_;
    Clock::time_point last_{};
    bool started_ = false;
};

}  // namespace server
