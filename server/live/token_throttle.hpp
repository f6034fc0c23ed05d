#pragma once
// Slows a client that guesses the operator token: after kMaxWrong wrong tokens from one address
// within kWindow, every token it presents (right or wrong) is refused unread for kLockout. A
// right token from another address is never held up. An address is the client's IP as the
// server saw it, or "edge NAME" for what a cluster's edge relays. Thread-safe; its memory is
// bounded (kMaxAddresses, the stalest forgotten first).
#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <string>

namespace server {

class TokenThrottle {
public:
    using Clock = std::chrono::steady_clock;
    static constexpr int kMaxWrong = 10;
    static constexpr auto kWindow = std::chrono::seconds(60);
    static constexpr auto kLockout = std::chrono::seconds(60);
    static constexpr std::size_t kMaxAddresses = 4096;

    // Zero when `address` may present a token now, else how long until it may (ceil, s).
    int wait_s(const std::string& address, Clock::time_point now);
    // `address` presented a wrong token at `now`.
    void wrong(const std::string& address, Clock::time_point now);

private:
    struct Guesses {
        Clock::time_point first;  // of the window the count is of
        int wrong = 0;
        Clock::time_point locked_until;
    };
    void make_room(Clock::time_point now);

    std::mutex mutex_;
    std::map<std::string, Guesses> by_address_;
};

}  // namespace server
