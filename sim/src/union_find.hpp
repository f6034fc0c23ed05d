#pragma once
// Connected components by union-find with path halving and union by size (private to sim/src).
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace sim {

class UnionFind {
public:
    explicit UnionFind(std::size_t n) : parent_(n), size_(n, 1) {
        std::iota(parent_.begin(), parent_.end(), 0u);
    }
    std::uint32_t find(std::uint32_t x) {
        while (parent_[x] != x)
            x = parent_[x] = parent_[parent_[x]];
        return x;
    }
    void unite(std::uint32_t a, std::uint32_t b) {
        a = find(a);
        b = find(b);
        if (a == b)
            return;
        if (size_[a] < size_[b])
            std::swap(a, b);
        parent_[b] = a;
        size_[a] += size_[b];
    }
    // The size of the component whose root is `root`.
    std::uint32_t size_of(std::uint32_t root) const { return size_[root]; }
    std::uint32_t largest() const { return *std::max_element(size_.begin(), size_.end()); }

private:
    std::vector<std::uint32_t> parent_;
    std::vector<std::uint32_t> size_;
};

}  // namespace sim
