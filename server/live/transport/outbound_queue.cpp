#include "live/transport/outbound_queue.hpp"

namespace server {

void OutboundQueue::push_control(SharedBytes message, bool binary) {
    queued_bytes_ += message->size();
    control_.push_back({std::move(message), binary, false});
}

void OutboundQueue::offer_frame(SharedBytes frame) {
    offer_frame(std::vector<SharedBytes>{std::move(frame)});
}

void OutboundQueue::offer_frame(std::vector<SharedBytes> parts) {
    if (!frame_.empty()) {
        for (const auto& part : frame_)
            queued_bytes_ -= part->size();
        ++frames_dropped_;
    }
    for (const auto& part : parts)
        queued_bytes_ += part->size();
    frame_ = std::move(parts);
}

std::optional<Outgoing> OutboundQueue::take() {
    Outgoing next;
    if (!control_.empty()) {
        next = std::move(control_.front());
        control_.pop_front();
    } else if (!frame_rest_.empty()) {
        next = {std::move(frame_rest_.front()), true, false};
        frame_rest_.pop_front();
    } else if (!frame_.empty()) {
        next = {std::move(frame_.front()), true, true};
        frame_rest_.assign(std::make_move_iterator(frame_.begin() + 1),
                           std::make_move_iterator(frame_.end()));
        frame_.clear();
    } else {
        return std::nullopt;
    }
    queued_bytes_ -= next.data->size();
    return next;
}

}  // namespace server
