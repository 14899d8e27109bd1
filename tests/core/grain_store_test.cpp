#include "dedstream/core/grain_store.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dedstream/core/constants.hpp"

using namespace dedstream;

TEST(GrainStore, AppendComputesMassAndInertiaOfASolidSphere) {
    GrainStore g;
    g.append(3, {1, 2, 3}, {4, 5, 6}, 15e-6, 8170.0);
    const double m = 8170.0 * 4.0 / 3.0 * pi * std::pow(15e-6, 3);
    EXPECT_DOUBLE_EQ(g.mass(0), m);
    EXPECT_DOUBLE_EQ(1.0 / g.inv_inertia[0], 0.4 * m * 15e-6 * 15e-6);
    EXPECT_EQ(g.id[0], 3);
    EXPECT_EQ(g.position(0), (Vec3{1, 2, 3}));
    EXPECT_EQ(g.velocity(0), (Vec3{4, 5, 6}));
}

TEST(GrainStore, CompactKeepsTheOrderOfTheLiving) {
    GrainStore g;
    for (int i = 0; i < 5; ++i) g.append(i, {double(i), 0, 0}, {}, 1e-5, 1000);
    g.alive[1] = 0;
    g.alive[3] = 0;
    const auto moved = g.compact();
    ASSERT_EQ(g.size(), 3u);
    EXPECT_EQ(g.id[0], 0);
    EXPECT_EQ(g.id[1], 2);
    EXPECT_EQ(g.id[2], 4);
    EXPECT_EQ(g.px[2], 4.0);
    EXPECT_EQ(moved[4], 2u);
    EXPECT_EQ(moved[1], SIZE_MAX);
}
