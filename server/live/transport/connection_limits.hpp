#pragma once
// How many connections the server holds, so that one client cannot take every file descriptor:
// at most --max-http-connections plain HTTP connections (keep-alive ones included; a WebSocket
// stops counting here once upgraded, --max-clients bounds those), and at most --max-per-ip
// connections of any kind from one client address. Thread-safe.
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace server {

class ConnectionLimits {
public:
    enum class Refusal { none, http_full, per_ip };

    // One connection's place; given back when the last copy goes.
    class Place {
    public:
        Place(ConnectionLimits& limits, std::string address);
        ~Place();
        Place(const Place&) = delete;
        Place& operator=(const Place&) = delete;
        // The connection became a WebSocket: it leaves the HTTP count, keeps its address's.
        void upgraded();
        const std::string& address() const { return address_; }  // the client's, as text

    private:
        ConnectionLimits& limits_;
        const std::string address_;
        bool http_ = true;
    };
    using Hold = std::shared_ptr<Place>;

    struct Admission {
        Hold hold;  // null when refused
        Refusal refusal = Refusal::none;
    };

    // Both limits at least 1. `http_gauge` mirrors the HTTP count for /metrics and must outlive
    // the limits.
    ConnectionLimits(std::size_t max_http, std::size_t max_per_ip,
                     std::atomic<std::int64_t>& http_gauge)
        : max_http_(max_http), max_per_ip_(max_per_ip), http_gauge_(http_gauge) {}

    // A new TCP connection from `address` (as text). The limits must outlive every hold.
    Admission admit(const std::string& address);
    std::size_t http_connections() const;

private:
    void release(const std::string& address, bool http);
    void leave_http();

    mutable std::mutex mutex_;
    const std::size_t max_http_, max_per_ip_;
    std::atomic<std::int64_t>& http_gauge_;
    std::size_t http_ = 0;
    std::map<std::string, std::size_t> per_address_;
};

}  // namespace server
