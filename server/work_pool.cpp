#include "work_pool.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>

namespace server {

struct WorkPool::Impl {
    explicit Impl(int threads) : pool(static_cast<std::size_t>(threads)) {}
    boost::asio::thread_pool pool;
};

WorkPool::WorkPool(int threads) : impl_(std::make_unique<Impl>(threads)) {}

WorkPool::~WorkPool() {
    impl_->pool.join();
}

void WorkPool::post(std::function<void()> job) {
    boost::asio::post(impl_->pool, std::move(job));
}

void WorkPool::stop_and_join() {
    impl_->pool.stop();
    impl_->pool.join();
}

boost::asio::thread_pool& WorkPool::pool() {
    return impl_->pool;
}

}  // namespace server
