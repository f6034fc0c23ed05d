#pragma once
// The live WebSocket connections: a bounded set, so that the server can refuse the one too many
// and close everyone on shutdown. Thread-safe.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

namespace server {

class Closable {
public:
    virtual ~Closable() = default;
    // Starts a close with 1001 (going away); thread-safe, returns at once.
    virtual void shut_down() = 0;
};

class ConnectionSet {
public:
    explicit ConnectionSet(std::size_t capacity) : capacity_(capacity) {}

    // False, and nothing is added, when the set is full or closed for shutdown.
    bool add(std::int64_t id, std::weak_ptr<Closable> connection);
    void remove(std::int64_t id);
    std::size_t size() const;
    // Refuses further adds and asks every connection to close.
    void close_all();

private:
    mutable std::mutex mutex_;
    std::map<std::int64_t, std::weak_ptr<Closable>> connections_;
    std::size_t capacity_;
    bool closed_ = false;
};

}  // namespace server
