#pragma once
// The order in which a participant of an operator study flies its conditions, and the group a
// new participant joins. Pure functions of their arguments (no clock, no global random state), so
// an order is the same on every machine and can be stored, shown and overridden.
//
// Within-subject: a balanced Latin square (Williams design). Over one full set of rows, every
// condition stands in every position equally often and follows every other condition (directly)
// equally often, which balances first-order carry-over effects. For n conditions a set is n rows
// when n is even and 2n when n is odd (the square and its mirror).
//
// Between-subject: a new participant joins the group with the fewest *completed* participants,
// so that those who started and left do not skew the groups (the rule study tools' users ask
// for).
#include <cstdint>
#include <vector>

namespace server {

inline constexpr int kMaxConditions = 26;

// The rows of the Williams design for `conditions` conditions (1 .. kMaxConditions), each a
// permutation of 0 .. conditions-1. Throws std::invalid_argument outside that range.
std::vector<std::vector<int>> williams_rows(int conditions);

// The order for the participant with 0-based `index` (the order in which they joined): within
// each full set of rows, the rows are dealt in an order drawn from `seed` and the set's number,
// so that every full set of participants stays balanced and the study's seed decides which
// participant gets which row.
std::vector<int> participant_order(int conditions, std::int64_t index, std::uint64_t seed);

struct ParticipantGroup {
    int group = 0;           // 0 .. groups-1
    bool completed = false;  // finished every trial
};

// The group (0 .. groups-1) a new participant joins: the one with the fewest completed
// participants, the first such one in the protocol's order on a tie. Throws std::invalid_argument
// when groups < 1 or a participant's group is out of range.
int least_filled_group(int groups, const std::vector<ParticipantGroup>& participants);

}  // namespace server
