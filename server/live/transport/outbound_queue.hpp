#pragma once
// What one connection still has to send. Control messages (welcome, acks, presence, events,
// errors; for Foxglove also the world on subscribe) queue in order and are never dropped; of
// the state frames only the newest unsent one is kept, because a viewer wants the present, not a
// backlog. A frame may be several messages that go together (a Foxglove tick: time, robots,
// figures): once its first part is taken the rest follow it, and only a frame not yet begun is
// replaced. The writer takes control first.
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "live/shared_bytes.hpp"

namespace server {

struct Outgoing {
    SharedBytes data;
    bool binary = false;       // a binary WebSocket message
    bool frame_start = false;  // the first (or only) part of a state frame
};

class OutboundQueue {
public:
    void push_control(SharedBytes message, bool binary = false);
    // Replaces an unsent older frame, which then counts as dropped. Frames are binary.
    void offer_frame(SharedBytes frame);
    void offer_frame(std::vector<SharedBytes> parts);  // not empty
    // The next message to write, removed from the queue; nullopt when nothing waits.
    std::optional<Outgoing> take();

    std::size_t control_backlog() const { return control_.size(); }
    // Bytes waiting (not counting the write in flight).
    std::size_t queued_bytes() const { return queued_bytes_; }
    std::uint64_t frames_dropped() const { return frames_dropped_; }

private:
    std::deque<Outgoing> control_;
    std::vector<SharedBytes> frame_;      // the newest frame, not begun
    std::deque<SharedBytes> frame_rest_;  // the parts left of the frame being written
    std::size_t queued_bytes_ = 0;
    std::uint64_t frames_dropped_ = 0;
};

}  // namespace server
