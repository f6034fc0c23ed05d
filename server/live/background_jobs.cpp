#include "live/background_jobs.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>

namespace server {

struct BackgroundJobs::Impl {
    explicit Impl(int threads) : pool(static_cast<std::size_t>(threads)) {}
    boost::asio::thread_pool pool;
};

BackgroundJobs::BackgroundJobs(int threads) : impl_(std::make_unique<Impl>(threads)) {}

BackgroundJobs::~BackgroundJobs() {
    impl_->pool.join();
}

void BackgroundJobs::post(std::function<void()> job) {
    boost::asio::post(impl_->pool, std::move(job));
}

void BackgroundJobs::stop_and_join() {
    impl_->pool.stop();
    impl_->pool.join();
}

boost::asio::thread_pool& BackgroundJobs::pool() {
    return impl_->pool;
}

}  // namespace server
