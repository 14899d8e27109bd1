#include "dedstream/engines/neighbour_grid.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <set>

using namespace dedstream;
using namespace dedstream::engines;

namespace {
std::set<std::uint32_t> near(const NeighbourGrid& g, const Vec3& p) {
    std::set<std::uint32_t> out;
    g.for_each_near(p, [&](std::uint32_t s) { out.insert(s); });
    return out;
}
}  // namespace

TEST(NeighbourGrid, FindsSlotsInTheTwentySevenCellsAround) {
    NeighbourGrid g;
    g.reset(1e-4, 4);
    g.insert(0, {0, 0, 0});
    g.insert(1, {1.5e-4, 0, 0});  // the next cell
    g.insert(2, {5e-4, 0, 0});    // four cells away
    EXPECT_EQ(near(g, {0, 0, 0}), (std::set<std::uint32_t>{0, 1}));
}

// y = -1e23 m made NeighbourGrid::cell cast ~1e27 to an integer (undefined
// behaviour, seen by UBSan's float-cast-overflow). Such coordinates are
// clamped: the grid stays defined and still finds what is there. (Run by the
// dev preset, whose UBSan flags the cast; without it the overflow is silent.)
TEST(NeighbourGrid, CoordinatesBeyondTheIntegerRangeAreClamped) {
    NeighbourGrid g;
    g.reset(1e-4, 4);
    g.insert(0, {0, -1e23, 0});
    g.insert(1, {0, 1e300, 0});
    g.insert(2, {0, 0, 0});
    EXPECT_EQ(near(g, {0, -1e23, 0}).count(0), 1u);
    EXPECT_EQ(near(g, {0, 1e300, 0}).count(1), 1u);
    EXPECT_EQ(near(g, {0, 0, 0}).count(2), 1u);  // (keys wrap every 2^21 cells: far slots may share them)
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NO_FATAL_FAILURE(near(g, {nan, nan, nan}));  // dead slots hold NaN positions
}

// A reset of a table of the same size unsets only the buckets its inserts
// used (the fast engine's stepper resets it thousands of times): nothing of
// before the reset may be found after it, however the reset went.
TEST(NeighbourGrid, AResetForgetsEverySlotOfBefore) {
    for (const std::size_t slots_before : {std::size_t{3}, std::size_t{400}}) {  // partial and whole-table resets
        NeighbourGrid g;
        g.reset(1e-4, 4);  // 1024 buckets
        for (std::uint32_t s = 0; s < slots_before; ++s) g.insert(s, {1e-4 * (s + 0.5), 0, 0});
        g.reset(1e-4, 4);
        g.insert(0, {5.5e-4, 0, 0});  // cell 5
        for (std::uint32_t s = 0; s < slots_before; ++s) {
            const std::set<std::uint32_t> found = near(g, {1e-4 * (s + 0.5), 0, 0});
            const bool near_new = s >= 4 && s <= 6;  // the new slot 0's cell and its neighbours
            EXPECT_EQ(found, near_new ? std::set<std::uint32_t>{0} : std::set<std::uint32_t>{})
                << "at the old slot " << s << " of " << slots_before;
        }
    }
}
