#pragma once
// Threads for work that would hold a socket thread too long: loading and re-simulating recorded
// sessions (replay, series, export). Jobs run in the order posted when there is one thread.
#include <functional>
#include <memory>

namespace boost::asio {
class thread_pool;
}

namespace server {

class BackgroundJobs {
public:
    explicit BackgroundJobs(int threads);
    ~BackgroundJobs();  // runs what is still queued (nothing after stop_and_join), then joins
    BackgroundJobs(const BackgroundJobs&) = delete;
    BackgroundJobs& operator=(const BackgroundJobs&) = delete;

    void post(std::function<void()> job);
    // Abandons the jobs not yet started and waits for the running ones. Call before the
    // io_context goes away: a job that finished later could drop the last reference to a
    // session or mission whose sockets and timers belong to it.
    void stop_and_join();
    // For strands and timers that should run on the pool (in .cpp files).
    boost::asio::thread_pool& pool();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace server
