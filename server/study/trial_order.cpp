#include "study/trial_order.hpp"

#include <numeric>
#include <stdexcept>
#include <string>

namespace server {

namespace {

// SplitMix64: a small, well-mixed generator whose output is the same with every compiler and
// standard library (std::shuffle and the std distributions are not).
std::uint64_t split_mix(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

// 0, 1, n-1, 2, n-2, ...: the first row, from which row r adds r to every entry (mod n).
std::vector<int> first_row(int n) {
    std::vector<int> row{0};
    for (int low = 1, high = n - 1; static_cast<int>(row.size()) < n;) {
        row.push_back(low++);
        if (static_cast<int>(row.size()) < n)
            row.push_back(high--);
    }
    return row;
}

}  // namespace

std::vector<std::vector<int>> williams_rows(int conditions) {
    if (conditions < 1 || conditions > kMaxConditions)
        throw std::invalid_argument("a study has 1 to " + std::to_string(kMaxConditions) +
                                    " conditions a block, not " + std::to_string(conditions));
    const auto first = first_row(conditions);
    std::vector<std::vector<int>> rows;
    for (int r = 0; r < conditions; ++r) {
        std::vector<int> row;
        for (const int c : first)
            row.push_back((c + r) % conditions);
        rows.push_back(std::move(row));
    }
    if (conditions % 2 == 1) {
        for (int r = 0; r < conditions; ++r)
            rows.emplace_back(rows[static_cast<std::size_t>(r)].rbegin(),
                              rows[static_cast<std::size_t>(r)].rend());
    }
    return rows;
}

std::vector<int> participant_order(int conditions, std::int64_t index, std::uint64_t seed) {
    if (index < 0)
        throw std::invalid_argument("a participant's index is 0 or more");
    const auto rows = williams_rows(conditions);
    const auto per_set = static_cast<std::int64_t>(rows.size());
    std::vector<std::size_t> dealt(rows.size());
    std::iota(dealt.begin(), dealt.end(), std::size_t{0});
    std::uint64_t state =
        seed ^ (static_cast<std::uint64_t>(index / per_set) * 0xD1B54A32D192ED03ULL);
    for (std::size_t k = dealt.size(); k > 1; --k)  // Fisher-Yates
        std::swap(dealt[k - 1], dealt[split_mix(state) % k]);
    return rows[dealt[static_cast<std::size_t>(index % per_set)]];
}

int least_filled_group(int groups, const std::vector<ParticipantGroup>& participants) {
    if (groups < 1)
        throw std::invalid_argument("a between-subject factor has at least one group");
    std::vector<int> completed(static_cast<std::size_t>(groups), 0);
    for (const auto& p : participants) {
        if (p.group < 0 || p.group >= groups)
            throw std::invalid_argument("group " + std::to_string(p.group) + " out of range");
        completed[static_cast<std::size_t>(p.group)] += p.completed ? 1 : 0;
    }
    int least = 0;
    for (int g = 1; g < groups; ++g) {
        if (completed[static_cast<std::size_t>(g)] < completed[static_cast<std::size_t>(least)])
            least = g;
    }
    return least;
}

}  // namespace server
