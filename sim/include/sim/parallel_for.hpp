#pragma once
// How the simulation spreads a loop over threads without knowing about them (a worker pool is
// injected, see sim/worker_pool.hpp).
#include <cstddef>
#include <functional>

namespace sim {

// Runs body(begin, end) over disjoint ranges covering [0, count), possibly concurrently.
using ParallelFor = std::function<void(std::size_t count,
                                       const std::function<void(std::size_t, std::size_t)>& body)>;

// parallel_for(count, body), or body(0, count) on this thread when parallel_for is empty.
inline void run_ranges(const ParallelFor& parallel_for, std::size_t count,
                       const std::function<void(std::size_t, std::size_t)>& body) {
    if (parallel_for)
        parallel_for(count, body);
    else
        body(0, count);
}

}  // namespace sim
