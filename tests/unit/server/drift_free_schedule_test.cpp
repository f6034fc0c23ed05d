// The tick timer's expiries, without a timer: a fixed rate whatever a tick costs, lateness
// judged by the period, and no burst after a long stall.
#include <gtest/gtest.h>

#include "live/missions/drift_free_schedule.hpp"

using namespace std::chrono_literals;
using server::DriftFreeSchedule;

TEST(DriftFreeSchedule, EachExpiryIsThePreviousPlusThePeriodHoweverLongATickTook) {
    DriftFreeSchedule schedule(33ms);
    const DriftFreeSchedule::Clock::time_point start{};
    schedule.restart(start);
    EXPECT_EQ(schedule.next(), start + 33ms);
    // The tick that fired then took 20 ms: the next expiry is still one period after the last.
    schedule.catch_up(start + 53ms);
    EXPECT_EQ(schedule.next(), start + 66ms);
    EXPECT_EQ(schedule.next(), start + 99ms);
}

TEST(DriftFreeSchedule, ATickMoreThanAPeriodLateIsLateAndOneFarBehindStartsAfresh) {
    DriftFreeSchedule schedule(33ms);
    const DriftFreeSchedule::Clock::time_point start{};
    schedule.restart(start);
    const auto due = schedule.next();
    EXPECT_FALSE(schedule.late(due + 10ms));
    EXPECT_TRUE(schedule.late(due + 40ms));
    schedule.catch_up(due + 500ms);  // behind, not far: the schedule keeps its times
    EXPECT_EQ(schedule.next(), due + 33ms);
    schedule.catch_up(due + 5s);  // far behind: from now, no catch-up burst
    EXPECT_EQ(schedule.next(), due + 5s + 33ms);
}
