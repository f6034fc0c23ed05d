#include "sim/worker_pool.hpp"

#include <algorithm>

namespace sim {
namespace {

std::pair<std::size_t, std::size_t> slice(std::size_t count, std::size_t parts, std::size_t k) {
    return {count * k / parts, count * (k + 1) / parts};
}

int usable_threads(int asked) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    return std::clamp(asked, 1, cores);
}

}  // namespace

WorkerPool::WorkerPool(int threads, std::size_t min_per_thread)
    : min_per_thread_(std::max<std::size_t>(1, min_per_thread)) {
    for (int k = 1; k < usable_threads(threads); ++k) {
        workers_.emplace_back([this, k] { work(static_cast<std::size_t>(k)); });
    }
}

WorkerPool::~WorkerPool() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_)
        t.join();
}

ParallelFor WorkerPool::parallel_for() {
    return [this](std::size_t count, const std::function<void(std::size_t, std::size_t)>& body) {
        run(count, body);
    };
}

void WorkerPool::run(std::size_t count, const std::function<void(std::size_t, std::size_t)>& body) {
    if (workers_.empty() || count < 2 * min_per_thread_) {
        body(0, count);
        return;
    }
    {
        std::lock_guard lock(mutex_);
        body_ = &body;
        count_ = count;
        pending_ = workers_.size();
        ++generation_;
    }
    wake_.notify_all();
    const auto [begin, end] = slice(count, workers_.size() + 1, 0);
    body(begin, end);
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return pending_ == 0; });
}

void WorkerPool::work(std::size_t index) {
    std::uint64_t seen = 0;
    for (;;) {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
        if (stopping_)
            return;
        seen = generation_;
        const auto* body = body_;
        const auto [begin, end] = slice(count_, workers_.size() + 1, index);
        lock.unlock();
        (*body)(begin, end);
        lock.lock();
        if (--pending_ == 0)
            done_.notify_one();
    }
}

}  // namespace sim
