#pragma once
// When each member of a cluster (a node, an edge) was last heard from, and who has been silent
// too long. Members say they are alive every second (cluster_subjects.hpp); silence counts only
// while the link is up, so a link that comes back starts everyone's silence anew. A link can look
// up and carry nothing (a stalled NATS server, until the client's pings time out): the owner hears
// its own heartbeat come back over the link (echoed), and the others' silence counts only while
// that echo is recent. Not thread-safe: the owner keeps it under its own lock.
#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace server {

class Liveness {
public:
    using Clock = std::chrono::steady_clock;

    // `start`: when the owner's link came up, as if its own heartbeat had just come back.
    explicit Liveness(Clock::duration silence, Clock::time_point start = Clock::now())
        : silence_(silence), echo_(start) {}

    void heard(const std::string& member, Clock::time_point now) { last_[member] = now; }
    void forget(const std::string& member) { last_.erase(member); }
    // The link is back: whatever was said while it was down is lost, the silence starts now.
    void reconnected(Clock::time_point now) {
        for (auto& [member, at] : last_)
            at = now;
    }
    // The owner's own heartbeat came back. After a gap longer than the limit the link was stalled:
    // what the others said meanwhile is lost, their silence starts now.
    void echoed(Clock::time_point now) {
        if (now - echo_ > silence_)
            reconnected(now);
        echo_ = now;
    }
    // The members silent for longer than the limit, now forgotten; none while the owner's own
    // heartbeat has not come back within the limit (the link, not they, is silent).
    std::vector<std::string> take_silent(Clock::time_point now) {
        std::vector<std::string> silent;
        if (now - echo_ > silence_)
            return silent;
        for (auto it = last_.begin(); it != last_.end();) {
            if (now - it->second > silence_) {
                silent.push_back(it->first);
                it = last_.erase(it);
            } else {
                ++it;
            }
        }
        return silent;
    }

private:
    Clock::duration silence_;
    Clock::time_point echo_;
    std::map<std::string, Clock::time_point> last_;
};

}  // namespace server
