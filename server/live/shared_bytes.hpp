#pragma once
// A message to send, shared by every connection it goes to: JSON text or binary. What a mission
// hands its members and a connection queues (outbound_queue.hpp), made once however many get it.
#include <memory>
#include <string>

namespace server {

using SharedBytes = std::shared_ptr<const std::string>;

inline SharedBytes make_shared_bytes(std::string bytes) {
    return std::make_shared<const std::string>(std::move(bytes));
}

}  // namespace server
