// Couzin's four collective states from polarization p and angular momentum m.
#include <gtest/gtest.h>

#include "sim/experiments.hpp"

using sim::CollectiveState;

TEST(CollectiveState, PolarizationAndAngularMomentumDecide) {
    EXPECT_EQ(sim::collective_state(0.1, 0.2), CollectiveState::swarm);
    EXPECT_EQ(sim::collective_state(0.1, 0.7), CollectiveState::torus);
    EXPECT_EQ(sim::collective_state(0.6, 0.7), CollectiveState::dynamic_parallel);
    EXPECT_EQ(sim::collective_state(0.95, 0.0), CollectiveState::highly_parallel);
    EXPECT_STREQ(sim::collective_state_name(CollectiveState::dynamic_parallel), "dynamic parallel");
    EXPECT_STREQ(sim::collective_state_name(CollectiveState::highly_parallel), "highly parallel");
}
