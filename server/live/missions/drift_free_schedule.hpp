#pragma once
// The expiries of a periodic timer that keeps its rate (ARCHITECTURE.md section 6): each expiry
// is the previous one plus the period, never "now plus the period", so the time each tick takes
// does not slow the rate; and one that has fallen far behind (a suspended process, an overloaded
// machine) takes up from now rather than firing a burst of catch-up ticks. The live missions and
// the replay viewers both tick by it. No Asio here: the caller's timer waits for `next()`.
#include <chrono>

namespace server {

class DriftFreeSchedule {
public:
    using Clock = std::chrono::steady_clock;

    // `period` > 0.
    explicit DriftFreeSchedule(Clock::duration period) : period_(period) {}

    // From `now` on: the next expiry is one period after it.
    void restart(Clock::time_point now) { due_ = now; }

    // The expiry to wait for next (and the one `late` and `catch_up` judge from then on).
    Clock::time_point next() {
        due_ += period_;
        return due_;
    }

    // True when the expiry that fired at `now` is more than a period late.
    bool late(Clock::time_point now) const { return now - due_ > period_; }

    // Far behind (more than `far`): take up the schedule from `now`.
    void catch_up(Clock::time_point now, Clock::duration far = std::chrono::seconds(1)) {
        if (now - due_ > far)
            due_ = now;
    }

private:
    Clock::duration period_;
    Clock::time_point due_{};
};

}  // namespace server
