#pragma once
// When each member of a cluster (a node, an edge) was last heard from, and who has been silent
// too long. Members say they are alive every second (cluster_subjects.hpp); silence counts only
// while the link is up, so a link that comes back starts everyone's silence anew. Not
// thread-safe: the owner keeps it under its own lock.
#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace server {

class Liveness {
public:
    using Clock = std::chrono::steady_clock;

    explicit Liveness(Clock::duration silence) : silence_(silence) {}

    void heard(const std::string& member, Clock::time_point now) { last_[member] = now; }
    void forget(const std::string& member) { last_.erase(member); }
    // The link is back: whatever was said while it was down is lost, the silence starts now.
    void reconnected(Clock::time_point now) {
        for (auto& [member, at] : last_)
            at = now;
    }
    // The members silent for longer than the limit, now forgotten.
    std::vector<std::string> take_silent(Clock::time_point now) {
        std::vector<std::string> silent;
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
    std::map<std::string, Clock::time_point> last_;
};

}  // namespace server
