#include "live/cluster/outbox.hpp"

#include <algorithm>

namespace server {

bool Outbox::put(Message message) {
    {
        std::lock_guard lock(mutex_);
        if (closed_)
            return false;
        if (message.latest) {
            const auto same = std::find_if(queue_.begin(), queue_.end(), [&](const Message& m) {
                return m.latest && m.subject == message.subject;
            });
            if (same != queue_.end()) {
                bytes_ = bytes_ - same->data.size() + message.data.size();
                same->data = std::move(message.data);
                return true;
            }
        }
        if (bytes_ + message.data.size() > max_bytes_) {
            ++dropped_;
            return false;
        }
        bytes_ += message.data.size();
        queue_.push_back(std::move(message));
    }
    ready_.notify_one();
    return true;
}

std::vector<Outbox::Message> Outbox::take() {
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [this] { return closed_ || !queue_.empty(); });
    std::vector<Message> taken;
    if (closed_)
        return taken;
    taken.reserve(queue_.size());
    std::move(queue_.begin(), queue_.end(), std::back_inserter(taken));
    queue_.clear();
    bytes_ = 0;
    return taken;
}

void Outbox::close() {
    {
        std::lock_guard lock(mutex_);
        closed_ = true;
        queue_.clear();
        bytes_ = 0;
    }
    ready_.notify_all();
}

std::uint64_t Outbox::dropped() const {
    std::lock_guard lock(mutex_);
    return dropped_;
}

std::size_t Outbox::queued_bytes() const {
    std::lock_guard lock(mutex_);
    return bytes_;
}

}  // namespace server
