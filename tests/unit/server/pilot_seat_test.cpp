// The pilot seat's rules, without a socket: one pilot, an operator, hand-over by taking.
#include "live/missions/pilot_seat.hpp"

#include <gtest/gtest.h>

using proto::Role;
using server::PilotSeat;

TEST(PilotSeat, OnlyAnOperatorMayTakeTheSeat) {
    PilotSeat seat;
    EXPECT_EQ(seat.take(1, Role::observer).outcome, PilotSeat::Take::needs_operator);
    EXPECT_EQ(seat.take(2, Role::replay).outcome, PilotSeat::Take::needs_operator);
    EXPECT_FALSE(seat.pilot());
    const auto taken = seat.take(3, Role::operator_);
    EXPECT_EQ(taken.outcome, PilotSeat::Take::taken);
    EXPECT_FALSE(taken.previous);
    EXPECT_EQ(seat.pilot(), 3);
    EXPECT_EQ(seat.take(3, Role::operator_).outcome, PilotSeat::Take::already_pilot);
}

TEST(PilotSeat, TakingReplacesThePilotAndSaysWhom) {
    PilotSeat seat;
    seat.take(1, Role::operator_);
    const auto handover = seat.take(2, Role::operator_);
    EXPECT_EQ(handover.outcome, PilotSeat::Take::taken);
    EXPECT_EQ(handover.previous, 1);
    EXPECT_TRUE(seat.may_steer(2));
    EXPECT_FALSE(seat.may_steer(1));
}

TEST(PilotSeat, OnlyThePilotSteersReleasesOrFreesTheSeatByLeaving) {
    PilotSeat seat;
    EXPECT_FALSE(seat.may_steer(1));  // an empty seat: nobody steers
    seat.take(1, Role::operator_);
    EXPECT_FALSE(seat.release(2));
    EXPECT_FALSE(seat.leave(2));
    EXPECT_EQ(seat.pilot(), 1);
    EXPECT_TRUE(seat.leave(1));
    EXPECT_FALSE(seat.pilot());
    seat.take(4, Role::operator_);
    EXPECT_TRUE(seat.release(4));
    EXPECT_FALSE(seat.may_steer(4));
}
