// The order of a participant's trials (Williams design) and the group a new participant joins.
#include "study/trial_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>

using namespace server;

namespace {

// For a set of orders of n conditions: how often each condition stands at each position, and how
// often each condition directly follows each other one.
struct Tally {
    std::vector<std::vector<int>> at, after;
    explicit Tally(int n) : at(n, std::vector<int>(n, 0)), after(n, std::vector<int>(n, 0)) {}
    void add(const std::vector<int>& order) {
        for (std::size_t k = 0; k < order.size(); ++k) {
            ++at[order[k]][k];
            if (k > 0)
                ++after[order[k - 1]][order[k]];
        }
    }
};

void expect_balanced(const Tally& t, int n, int per_position, int per_pair,
                     const std::string& what) {
    for (int c = 0; c < n; ++c) {
        for (int k = 0; k < n; ++k)
            EXPECT_EQ(t.at[c][k], per_position) << what << ": condition " << c << " at " << k;
        for (int d = 0; d < n; ++d) {
            if (d != c) {
                EXPECT_EQ(t.after[c][d], per_pair) << what << ": " << d << " after " << c;
            }
        }
        EXPECT_EQ(t.after[c][c], 0) << what << ": " << c << " after itself";
    }
}

}  // namespace

TEST(TrialOrder, WilliamsRowsAreBalancedForPositionAndForWhatFollowsWhat) {
    for (int n = 1; n <= 10; ++n) {
        const auto rows = williams_rows(n);
        ASSERT_EQ(rows.size(), static_cast<std::size_t>(n % 2 == 0 ? n : 2 * n)) << n;
        Tally t(n);
        for (const auto& row : rows) {
            ASSERT_EQ(std::set<int>(row.begin(), row.end()).size(), static_cast<std::size_t>(n))
                << "not a permutation";
            t.add(row);
        }
        const int sets = n % 2 == 0 ? 1 : 2;
        expect_balanced(t, n, sets, n == 1 ? 0 : sets, "n = " + std::to_string(n));
    }
    EXPECT_EQ(williams_rows(4), (std::vector<std::vector<int>>{
                                    {0, 1, 3, 2}, {1, 2, 0, 3}, {2, 3, 1, 0}, {3, 0, 2, 1}}));
}

TEST(TrialOrder, EveryFullSetOfParticipantsIsBalancedAndTheSeedDecidesWhoGetsWhichRow) {
    for (const int n : {4, 5}) {
        const int per_set = n % 2 == 0 ? n : 2 * n;
        Tally t(n);
        for (int p = 0; p < 3 * per_set; ++p)  // three full sets of participants
            t.add(participant_order(n, p, 1234));
        expect_balanced(t, n, 3 * per_set / n, 3 * per_set / n, "n = " + std::to_string(n));
    }
    std::vector<std::vector<int>> a, b;
    for (int p = 0; p < 8; ++p) {
        a.push_back(participant_order(4, p, 1));
        b.push_back(participant_order(4, p, 2));
    }
    EXPECT_NE(a, b) << "the seed changes who gets which row";
    EXPECT_EQ(participant_order(4, 5, 1), participant_order(4, 5, 1)) << "and nothing else does";
    EXPECT_THROW(participant_order(4, -1, 1), std::invalid_argument);
    EXPECT_THROW(williams_rows(0), std::invalid_argument);
    EXPECT_THROW(williams_rows(kMaxConditions + 1), std::invalid_argument);
}

TEST(TrialOrder, ANewParticipantJoinsTheGroupWithFewestCompletedOnesIgnoringUnfinishedOnes) {
    EXPECT_EQ(least_filled_group(2, {}), 0) << "a tie goes to the first group";
    // Group 0 has two who finished; group 1 one who finished and three who left halfway.
    const std::vector<ParticipantGroup> so_far = {{0, true},  {0, true},  {1, true},
                                                  {1, false}, {1, false}, {1, false}};
    EXPECT_EQ(least_filled_group(2, so_far), 1);
    EXPECT_EQ(least_filled_group(3, so_far), 2);
    EXPECT_THROW(least_filled_group(0, {}), std::invalid_argument);
    EXPECT_THROW(least_filled_group(2, {{2, true}}), std::invalid_argument);
}
