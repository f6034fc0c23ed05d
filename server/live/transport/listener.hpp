#pragma once
// The accept loop: takes TCP connections on one endpoint and hands each over. An accept error
// other than the listener's own close does not end the loop: out of file descriptors (EMFILE,
// ENFILE; reachable, since keep-alive HTTP connections do not count against --max-clients) or of
// kernel memory, it logs, waits kAcceptBackoff and accepts again, while the waiting clients stay
// in the kernel's backlog. Included by http_server.cpp only.
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace server {

class Listener {
public:
    using Handler = std::function<void(boost::asio::ip::tcp::socket)>;
    static constexpr std::chrono::milliseconds kAcceptBackoff{100};

    // Binds and listens; throws std::runtime_error naming `host`:`port` when it cannot.
    Listener(boost::asio::io_context& io, const std::string& host, std::uint16_t port);

    std::uint16_t port() const;
    // Accepts until close(); each connection goes to `handler` on a strand of its own. `errors`
    // counts the failed accepts (for /metrics) and must outlive the listener.
    void start(Handler handler, std::atomic<std::uint64_t>& errors);
    // Stops accepting (the pending accept completes with operation_aborted). Thread-safe.
    void close();

private:
    void accept();
    void on_error(const boost::system::error_code& ec);

    boost::asio::io_context& io_;
    // The loop's steps, its backoff and close() run on this strand, one at a time.
    boost::asio::strand<boost::asio::io_context::executor_type> strand_;
    boost::asio::ip::tcp::acceptor acceptor_;
    boost::asio::steady_timer backoff_;
    Handler handler_;
    std::atomic<std::uint64_t>* errors_ = nullptr;
    std::uint64_t failures_in_a_row_ = 0;
    bool closed_ = false;
};

}  // namespace server
