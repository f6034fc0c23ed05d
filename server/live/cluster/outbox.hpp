#pragma once
// What a cluster member has to send over NATS, queued for a thread of its own, so that a stalled
// NATS server (whose socket takes nothing) holds up that thread alone and never a mission's tick
// or a socket thread. In order, bounded in bytes; a message put as `latest` (a frame) takes the
// place of a queued one of its subject, so a stall leaves one frame a mission to send, not every
// frame since. Thread-safe.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

namespace server {

class Outbox {
public:
    struct Message {
        std::string subject, data, reply;  // reply: "" when none
        bool latest = false;
    };

    // max_bytes: the payloads queued at once (>= 1); a message beyond is dropped.
    explicit Outbox(std::size_t max_bytes) : max_bytes_(max_bytes) {}

    // False when the message was dropped: the queue is full, or closed.
    bool put(Message message);
    // Waits until something is queued or the outbox is closed, then takes everything queued, in
    // order; empty once closed.
    std::vector<Message> take();
    void close();
    std::uint64_t dropped() const;
    std::size_t queued_bytes() const;

private:
    mutable std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<Message> queue_;
    const std::size_t max_bytes_;
    std::size_t bytes_ = 0;
    std::uint64_t dropped_ = 0;
    bool closed_ = false;
};

}  // namespace server
