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
    // About 100 us of a tick's work per robot range (a wake-up costs some 10-50 us).
    static constexpr std::size_t kMinPerThread = 256;

    // `threads` >= 1 (the calling thread counts as one). More threads than the machine has cores
    // would only wait for one another, so the pool holds at most that many; and a range too small
    // to repay waking a thread (fewer than `min_per_thread` items a thread) runs on the caller.
    // Neither changes a result, only the time.
    explicit WorkerPool(int threads, std::size_t min_per_thread = kMinPerThread);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    // A ParallelFor for SimulationOptions; valid while the pool lives.
    ParallelFor parallel_for();

    // Threads that take part in a large range, the caller's included: in [1, cores].
    int threads() const { return static_cast<int>(workers_.size()) + 1; }

private:
    void run(std::size_t count, const std::function<void(std::size_t, std::size_t)>& body);
    void work(std::size_t index);

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    const std::function<void(std::size_t, std::size_t)>* body_ = nullptr;
    const std::size_t min_per_thread_;
    std::size_t count_ = 0;
    std::uint64_t generation_ = 0;
    std::size_t pending_ = 0;
    bool stopping_ = false;
};

}  // namespace sim
