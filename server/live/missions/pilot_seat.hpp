#pragma once
// Who may steer a mission: at most one pilot at a time, always an operator. Taking the seat
// replaces the pilot there (hand-over needs no consent: the operator token is the trust); the
// pilot gives it up by release or by leaving. Commands, link changes and pause/resume/reset are
// the pilot's alone. Plain rules, no I/O: the mission announces what changes.
#include <cstdint>
#include <optional>

#include "proto/messages.hpp"

namespace server {

class PilotSeat {
public:
    enum class Take {
        taken,           // the client is the pilot now; `previous` says whom it replaced
        already_pilot,   // nothing changed
        needs_operator,  // refused: observers and replay viewers never steer
    };
    struct TakeResult {
        Take outcome;
        std::optional<std::int64_t> previous;  // the pilot before, when taken
    };

    TakeResult take(std::int64_t client, proto::Role role);
    // False (and nothing changes) when `client` is not the pilot.
    bool release(std::int64_t client);
    // A client left the mission: true when it was the pilot, whose seat is free now.
    bool leave(std::int64_t client);

    bool may_steer(std::int64_t client) const { return pilot_ == client; }
    std::optional<std::int64_t> pilot() const { return pilot_; }

private:
    std::optional<std::int64_t> pilot_;
};

}  // namespace server
