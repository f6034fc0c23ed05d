#include "live/token_throttle.hpp"

#include <algorithm>

namespace server {

int TokenThrottle::wait_s(const std::string& address, Clock::time_point now) {
    std::lock_guard lock(mutex_);
    const auto it = by_address_.find(address);
    if (it == by_address_.end() || now >= it->second.locked_until)
        return 0;
    const auto left = std::chrono::ceil<std::chrono::seconds>(it->second.locked_until - now);
    return static_cast<int>(std::max<std::int64_t>(1, left.count()));
}

void TokenThrottle::wrong(const std::string& address, Clock::time_point now) {
    std::lock_guard lock(mutex_);
    if (!by_address_.contains(address))
        make_room(now);
    Guesses& g = by_address_[address];
    if (g.wrong == 0 || now - g.first > kWindow) {
        g.first = now;
        g.wrong = 0;
    }
    if (++g.wrong >= kMaxWrong) {
        g.locked_until = now + kLockout;
        g.wrong = 0;  // the next window starts when the lockout ends
    }
}

// Under the lock: forgets the addresses with nothing left to count, else the stalest one.
void TokenThrottle::make_room(Clock::time_point now) {
    if (by_address_.size() < kMaxAddresses)
        return;
    std::erase_if(by_address_, [&](const auto& entry) {
        const Guesses& g = entry.second;
        return now >= g.locked_until && (g.wrong == 0 || now - g.first > kWindow);
    });
    if (by_address_.size() < kMaxAddresses)
        return;
    const auto stalest =
        std::min_element(by_address_.begin(), by_address_.end(), [](const auto& a, const auto& b) {
            return std::max(a.second.first, a.second.locked_until) <
                   std::max(b.second.first, b.second.locked_until);
        });
    by_address_.erase(stalest);
}

}  // namespace server
