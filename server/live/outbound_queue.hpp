#pragma once
// What one connection still has to send. Control messages (welcome, acks, presence, events,
// errors) queue in order and are never dropped; of the state frames only the newest unsent one is
// kept, because a viewer wants the present, not a backlog. The writer takes control first.
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

namespace server {

// A message to send, shared by every connection it goes to: JSON text or a binary state frame.
using SharedBytes = std::shared_ptr<const std::string>;

inline SharedBytes make_shared_bytes(std::string bytes) {
    return std::make_shared<const std::string>(std::move(bytes));
}

struct Outgoing {
    SharedBytes data;
    bool binary = false;  // a state frame
};

class OutboundQueue {
public:
    void push_control(SharedBytes message);
    // Replaces an unsent older frame, which then counts as dropped.
    void offer_frame(SharedBytes frame);
    // The next message to write, removed from the queue; nullopt when nothing waits.
    std::optional<Outgoing> take();

    std::size_t control_backlog() const { return control_.size(); }
    // Bytes waiting (not counting the write in flight).
    std::size_t queued_bytes() const { return queued_bytes_; }
    std::uint64_t frames_dropped() const { return frames_dropped_; }

private:
    std::deque<SharedBytes> control_;
    SharedBytes frame_;
    std::size_t queued_bytes_ = 0;
    std::uint64_t frames_dropped_ = 0;
};

}  // namespace server
