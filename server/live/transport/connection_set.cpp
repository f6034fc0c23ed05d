#include "live/transport/connection_set.hpp"

namespace server {

bool ConnectionSet::add(std::int64_t id, std::weak_ptr<Closable> connection) {
    std::lock_guard lock(mutex_);
    if (closed_ || connections_.size() >= capacity_)
        return false;
    connections_.emplace(id, std::move(connection));
    return true;
}

void ConnectionSet::remove(std::int64_t id) {
    std::lock_guard lock(mutex_);
    connections_.erase(id);
}

std::size_t ConnectionSet::size() const {
    std::lock_guard lock(mutex_);
    return connections_.size();
}

void ConnectionSet::close_all() {
    std::vector<std::shared_ptr<Closable>> open;
    {
        std::lock_guard lock(mutex_);
        closed_ = true;
        for (auto& [id, weak] : connections_) {
            if (auto connection = weak.lock())
                open.push_back(std::move(connection));
        }
    }
    for (auto& connection : open)  // outside the lock: shut_down may call back into remove()
        connection->shut_down();
}

}  // namespace server
