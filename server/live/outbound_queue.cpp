#include "live/outbound_queue.hpp"

namespace server {

void OutboundQueue::push_control(SharedBytes message) {
    queued_bytes_ += message->size();
    control_.push_back(std::move(message));
}

void OutboundQueue::offer_frame(SharedBytes frame) {
    if (frame_) {
        queued_bytes_ -= frame_->size();
        ++frames_dropped_;
    }
    queued_bytes_ += frame->size();
    frame_ = std::move(frame);
}

std::optional<Outgoing> OutboundQueue::take() {
    Outgoing next;
    if (!control_.empty()) {
        next = {std::move(control_.front()), false};
        control_.pop_front();
    } else if (frame_) {
        next = {std::move(frame_), true};
        frame_.reset();
    } else {
        return std::nullopt;
    }
    queued_bytes_ -= next.data->size();
    return next;
}

}  // namespace server
