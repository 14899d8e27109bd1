#include "dedstream/core/vec3.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace dedstream;

TEST(Vec3, AlgebraMatchesHandComputation) {
    const Vec3 a{1, 2, 3}, b{-2, 0.5, 4};
    EXPECT_DOUBLE_EQ(dot(a, b), -2 + 1 + 12);
    EXPECT_EQ(cross(a, b), (Vec3{2 * 4 - 3 * 0.5, 3 * -2 - 1 * 4, 1 * 0.5 - 2 * -2}));
    EXPECT_DOUBLE_EQ(norm(Vec3{3, 4, 12}), 13.0);
}

TEST(Vec3, AngleBetweenIsAccurateNearZeroAndPi) {
    EXPECT_NEAR(angle_between({1, 0, 0}, {1, 1e-9, 0}), 1e-9, 1e-20);
    EXPECT_NEAR(angle_between({1, 0, 0}, {-1, 1e-9, 0}), M_PI - 1e-9, 1e-15);
    EXPECT_NEAR(angle_between({1, 0, 0}, {0, 2, 0}), M_PI / 2, 1e-15);
}
