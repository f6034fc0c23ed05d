#pragma once
// A fixed set of threads that runs phase 1 and 2 of a tick in parallel. Each range is computed
// from robot indices alone, and every robot's result from the previous state alone, so results
// are identical for any number of threads.
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "sim/simulation.hpp"

namespace sim {

class WorkerPool {
public:
    // `threads` >= 1 (the calling thread counts as one).
    explicit WorkerPool(int threads);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    // A ParallelFor for SimulationOptions; valid while the pool lives.
    ParallelFor parallel_for();

private:
    void run(std::size_t count, const std::function<void(std::size_t, std::size_t)>& body);
    void work(std::size_t index);

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    const std::function<void(std::size_t, std::size_t)>* body_ = nullptr;
    std::size_t count_ = 0;
    std::uint64_t generation_ = 0;
    std::size_t pending_ = 0;
    bool stopping_ = false;
};

}  // namespace sim
