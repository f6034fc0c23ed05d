#include "live/transport/connection_limits.hpp"

namespace server {

ConnectionLimits::Place::Place(ConnectionLimits& limits, std::string address)
    : limits_(limits), address_(std::move(address)) {}

ConnectionLimits::Place::~Place() {
    limits_.release(address_, http_);
}

void ConnectionLimits::Place::upgraded() {
    if (!http_)
        return;
    http_ = false;
    limits_.leave_http();
}

ConnectionLimits::Admission ConnectionLimits::admit(const std::string& address) {
    {
        std::lock_guard lock(mutex_);
        if (http_ >= max_http_)
            return {nullptr, Refusal::http_full};
        auto& from_address = per_address_[address];  // max_per_ip_ >= 1: never left at 0
        if (from_address >= max_per_ip_)
            return {nullptr, Refusal::per_ip};
        ++from_address;
        http_gauge_.store(static_cast<std::int64_t>(++http_));
    }
    return {std::make_shared<Place>(*this, address), Refusal::none};
}

std::size_t ConnectionLimits::http_connections() const {
    std::lock_guard lock(mutex_);
    return http_;
}

void ConnectionLimits::release(const std::string& address, bool http) {
    std::lock_guard lock(mutex_);
    if (http)
        http_gauge_.store(static_cast<std::int64_t>(--http_));
    const auto it = per_address_.find(address);
    if (it != per_address_.end() && --it->second == 0)
        per_address_.erase(it);
}

void ConnectionLimits::leave_http() {
    std::lock_guard lock(mutex_);
    http_gauge_.store(static_cast<std::int64_t>(--http_));
}

}  // namespace server
