// The run driver's checkpoint schedule (issue 28: a run killed after its
// first minute always resumes).
#include "apps/common/driver.hpp"

#include <gtest/gtest.h>

#include <cmath>

TEST(CheckpointSchedule, TheFirstComesAfterAMinuteThenAtTheCadence) {
    EXPECT_EQ(apps::checkpoint_wait_seconds(30, true), 60.0); // the default: not after 30 minutes
    EXPECT_EQ(apps::checkpoint_wait_seconds(30, false), 1800.0);
    EXPECT_EQ(apps::checkpoint_wait_seconds(0.5, true), 30.0); // a shorter cadence from the start
    EXPECT_EQ(apps::checkpoint_wait_seconds(0.5, false), 30.0);
    EXPECT_TRUE(std::isinf(apps::checkpoint_wait_seconds(0, true))); // --checkpoint-every 0
    EXPECT_TRUE(std::isinf(apps::checkpoint_wait_seconds(0, false)));
}
