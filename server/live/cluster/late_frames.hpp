#pragma once
// Which frames reach an edge too late to show, per mission. A stalled NATS server, or the client
// library's reconnect buffer, hands an edge seconds-old frames in a burst once it resumes; a
// viewer wants the newest (latest frame wins), not the stall replayed. A frame's delay is its
// arrival on the edge's clock minus its sent_at on the node's, which holds the two clocks' offset
// as well as the transit; the smallest delay seen stands for "on time", and a frame later than
// that by more than kLateBy is dropped. A run of late frames longer than kRecalibrateAfter means
// the node's clock stepped back (or the link got slower for good): they are taken again, and the
// smallest delay starts anew. A frame sent before the edge's link last came back (the node's
// send time brought to this clock by the smallest delay) can only have waited in a buffer
// through the outage, however short: it is dropped too. Not thread-safe: the owner keeps it under
// its own lock.
#include <algorithm>
#include <limits>

namespace server {

class LateFrames {
public:
    static constexpr double kLateBy = 1.0;             // s beyond the smallest delay seen
    static constexpr double kRecalibrateAfter = 10.0;  // s of nothing but late frames

    // True when the frame sent at `sent_at` (the node's clock, s) and arriving at `arrived` (this
    // clock, s) is too late to show.
    bool late(double sent_at, double arrived) {
        const double delay = arrived - sent_at;
        const bool held = sent_at + least_delay_ < link_up_at_;
        if (!held && delay <= least_delay_ + kLateBy) {
            least_delay_ = std::min(least_delay_, delay);
            late_since_ = kNever;
            return false;
        }
        if (late_since_ == kNever)
            late_since_ = arrived;
        if (arrived - late_since_ < kRecalibrateAfter)
            return true;
        least_delay_ = delay;
        late_since_ = kNever;
        return false;
    }

    // The edge's link came back at `at` (this clock, s).
    void link_up(double at) { link_up_at_ = at; }

private:
    static constexpr double kNever = -1;
    double link_up_at_ = -std::numeric_limits<double>::infinity();
    double least_delay_ = std::numeric_limits<double>::infinity();
    double late_since_ = kNever;
};

}  // namespace server
