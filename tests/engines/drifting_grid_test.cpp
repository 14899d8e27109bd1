#include "dedstream/engines/drifting_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <vector>

#include "dedstream/core/random.hpp"

using namespace dedstream;
using namespace dedstream::engines;

namespace {

const Vec3 edge = Vec3{8, 8, 4} * 30e-6;  // anisotropic: flat cells, as the fast engine uses
const Vec3 drift{0.3, -0.2, 9.4};         // a stream-like drift
constexpr double t0 = 1.3e-3;             // the time of every insertion and query
constexpr std::size_t tiny_hint = 16;     // clamped to the minimum table: many cells per bucket

std::int64_t cheb(const Cell& a, const Cell& b) {
    return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

// The visits, sorted; fails the test if a grain is visited twice.
template <typename Query>
std::vector<std::int64_t> visits(Query&& query) {
    std::vector<std::int64_t> out;
    query([&](std::int64_t g) { out.push_back(g); });
    std::sort(out.begin(), out.end());
    EXPECT_TRUE(std::adjacent_find(out.begin(), out.end()) == out.end()) << "a grain visited twice";
    return out;
}

// Grains at lab positions X, filed in the cells they occupy at t0.
struct Population {
    DriftingGrid grid{edge, drift, tiny_hint, 3000};
    std::vector<Vec3> X;
    std::vector<Cell> cells;

    Population() {
        RandomGenerator rng(21, RandomStream::grain_placement);
        // 16 x 16 x 32 cells around the origin of the drifting cells (negative indices included):
        // 3000 grains in ~2300 occupied cells > 1024 buckets, so buckets are shared.
        for (std::int64_t g = 0; g < 3000; ++g) {
            const Vec3 Y{rng.uniform(-8, 8) * edge.x, rng.uniform(-8, 8) * edge.y, rng.uniform(-16, 16) * edge.z};
            X.push_back(Y + drift * t0);
            cells.push_back(grid.cell_of(X.back(), t0));
            grid.insert(g, cells.back());
        }
    }
    template <typename Keep>
    std::vector<std::int64_t> where(Keep&& keep) const {
        std::vector<std::int64_t> out;
        for (std::int64_t g = 0; g < static_cast<std::int64_t>(cells.size()); ++g)
            if (keep(g)) out.push_back(g);
        return out;
    }
};

}  // namespace

// Cells are boxes of Y = x - drift t (x the lab position): floor((X - drift t) / edge) per axis, flooring (not truncating) below zero.
TEST(DriftingGrid, CellOfSubtractsTheDriftAndFloors) {
    const DriftingGrid grid(edge, drift, tiny_hint, 1);
    // By hand: Y = (-0.3, 0.2, -9.4) mm -> (-1.25, 0.83, -78.3) edges.
    EXPECT_EQ(grid.cell_of({0, 0, 0}, 1e-3), (Cell{-2, 0, -79}));
    EXPECT_EQ(grid.cell_of({-1e-9, 1e-9, 1e-9}, 0.0), (Cell{-1, 0, 0}));
    RandomGenerator rng(22, RandomStream::grain_placement);
    for (int n = 0; n < 10000; ++n) {
        const Vec3 X{rng.uniform(-5e-3, 5e-3), rng.uniform(-5e-3, 5e-3), rng.uniform(-1e-3, 30e-3)};
        const double t = rng.uniform(0.0, 3e-3);
        const Cell c = grid.cell_of(X, t);
        EXPECT_EQ(c[0], static_cast<std::int64_t>(std::floor((X.x - drift.x * t) / edge.x))) << n;
        EXPECT_EQ(c[1], static_cast<std::int64_t>(std::floor((X.y - drift.y * t) / edge.y))) << n;
        EXPECT_EQ(c[2], static_cast<std::int64_t>(std::floor((X.z - drift.z * t) / edge.z))) << n;
    }
}

// for_each_near sees exactly the grains of the 27 cells around c, each once, despite shared hash buckets.
TEST(DriftingGrid, ForEachNearVisitsExactlyTheGrainsOfThe27Cells) {
    const Population pop;
    RandomGenerator rng(23, RandomStream::grain_placement);
    std::size_t seen = 0;
    for (int n = 0; n < 400; ++n) {
        // Half around occupied cells, half anywhere in (and just beyond) the populated block.
        const Cell c = n % 2 == 0 ? pop.cells[rng.below(pop.cells.size())]
                                  : Cell{static_cast<std::int64_t>(rng.below(20)) - 10,
                                         static_cast<std::int64_t>(rng.below(20)) - 10,
                                         static_cast<std::int64_t>(rng.below(36)) - 18};
        const auto got = visits([&](auto f) { pop.grid.for_each_near(c, f); });
        EXPECT_EQ(got, pop.where([&](std::int64_t g) { return cheb(pop.cells[g], c) <= 1; })) << n;
        seen += got.size();
    }
    EXPECT_GT(seen, 2000u);  // the queries were not all empty
}

// for_each_within covers every grain within `reach` and is exactly the grains of the cells meeting the cube.
TEST(DriftingGrid, ForEachWithinCoversTheReachAndOnlyCellsMeetingTheCube) {
    const Population pop;
    RandomGenerator rng(24, RandomStream::grain_placement);
    const double smallest = std::min({edge.x, edge.y, edge.z});
    std::size_t close = 0;
    for (int n = 0; n < 2000; ++n) {
        // Query points near grains, so the reach often holds some.
        const Vec3 offset{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
        const Vec3 X = pop.X[rng.below(pop.X.size())] + offset * smallest;
        const double reach = smallest * rng.uniform_open_zero();
        const auto got = visits([&](auto f) { pop.grid.for_each_within(X, t0, reach, f); });
        const auto within = pop.where([&](std::int64_t g) { return norm(pop.X[g] - X) <= reach; });
        EXPECT_TRUE(std::includes(got.begin(), got.end(), within.begin(), within.end())) << n;
        close += within.size();
        // A cell [c e, (c+1) e) of Y meets [Y - r, Y + r] on every axis.
        const Vec3 Y = X - drift * t0;
        const auto meets = [&](std::int64_t g) {
            const Cell& c = pop.cells[g];
            const double y[3] = {Y.x, Y.y, Y.z}, e[3] = {edge.x, edge.y, edge.z};
            for (int a = 0; a < 3; ++a)
                if (!(c[a] * e[a] <= y[a] + reach && y[a] - reach < (c[a] + 1) * e[a])) return false;
            return true;
        };
        EXPECT_EQ(got, pop.where(meets)) << n;
    }
    EXPECT_GT(close, 800u);  // the reach was not always empty
}

// The new slab after one cell along an axis is exactly what the new 27-cell stencil has and the old one had not.
TEST(DriftingGrid, ForEachInNewSlabVisitsExactlyTheCellsThatBecameNeighbours) {
    const Population pop;
    RandomGenerator rng(25, RandomStream::grain_placement);
    std::size_t seen = 0;
    for (int n = 0; n < 600; ++n) {
        const Cell to = pop.cells[rng.below(pop.cells.size())];
        const int axis = static_cast<int>(rng.below(3)), direction = rng.below(2) == 0 ? -1 : 1;
        Cell from = to;
        from[static_cast<std::size_t>(axis)] -= direction;
        const auto got = visits([&](auto f) { pop.grid.for_each_in_new_slab(to, axis, direction, f); });
        EXPECT_EQ(got, pop.where([&](std::int64_t g) {
            return cheb(pop.cells[g], to) <= 1 && cheb(pop.cells[g], from) > 1;
        })) << n;
        seen += got.size();
    }
    EXPECT_GT(seen, 1000u);
}

// After thousands of random one-cell moves, removals and re-insertions the grid holds what a plain model holds,
// with lines and without (a cell's first three ids then live in its entry: cells here fill and empty across three).
class DriftingGridMembership : public ::testing::TestWithParam<bool> {};

TEST_P(DriftingGridMembership, StepCellAndRemoveKeepMembershipExact) {
    constexpr std::int64_t N = 500;
    DriftingGrid grid(edge, drift, tiny_hint, N, /*keep_lines=*/GetParam());
    std::vector<std::optional<Cell>> model(N);
    RandomGenerator rng(26, RandomStream::grain_placement);
    // A 4 x 4 x 4 block: ~8 grains per cell, so lists are long and removals hit heads, middles and tails.
    auto random_cell = [&] {
        return Cell{static_cast<std::int64_t>(rng.below(4)) - 2, static_cast<std::int64_t>(rng.below(4)) - 2,
                    static_cast<std::int64_t>(rng.below(4)) - 2};
    };
    for (std::int64_t g = 0; g < N; ++g) {
        model[g] = random_cell();
        grid.insert(g, *model[g]);
    }
    auto check = [&](int round) {
        std::set<Cell> cells;
        std::size_t present = 0;
        for (std::int64_t g = 0; g < N; ++g)
            if (model[g]) {
                ++present;
                cells.insert(*model[g]);
                ASSERT_EQ(grid.cell(g), *model[g]) << "round " << round << " grain " << g;
            }
        for (int k = 0; k < 20; ++k) cells.insert(random_cell());  // and some empty or refilled ones
        std::size_t total = 0;
        for (const Cell& c : cells) {
            const auto got = visits([&](auto f) { grid.for_each_in(c, f); });
            std::vector<std::int64_t> want;
            for (std::int64_t g = 0; g < N; ++g)
                if (model[g] && *model[g] == c) want.push_back(g);
            ASSERT_EQ(got, want) << "round " << round;
            total += got.size();
        }
        EXPECT_EQ(total, present) << "round " << round;  // no removed grain lingers anywhere
        const Cell c = random_cell();
        std::vector<std::int64_t> want;
        for (std::int64_t g = 0; g < N; ++g)
            if (model[g] && cheb(*model[g], c) <= 1) want.push_back(g);
        ASSERT_EQ(visits([&](auto f) { grid.for_each_near(c, f); }), want) << "round " << round;
    };
    for (int round = 0; round < 20; ++round) {
        for (int op = 0; op < 1000; ++op) {
            const auto g = static_cast<std::int64_t>(rng.below(N));
            const std::uint64_t kind = rng.below(10);
            if (!model[g]) {  // absent: re-insert somewhere
                model[g] = random_cell();
                grid.insert(g, *model[g]);
            } else if (kind < 8) {
                const int axis = static_cast<int>(rng.below(3)), direction = rng.below(2) == 0 ? -1 : 1;
                grid.step_cell(g, axis, direction);
                (*model[g])[static_cast<std::size_t>(axis)] += direction;
            } else {
                grid.remove(g);
                model[g].reset();
            }
        }
        check(round);
    }
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutLines, DriftingGridMembership, ::testing::Bool());

// A cell's pairs hold each grain's line and radius beside its id, however the
// grain got there: inserted, moved cell by cell, or moved within its cell when
// another grain left (the last of a cell takes the leaver's place).
TEST(DriftingGrid, PairsCarryEachGrainsLineAndRadiusThroughMovesAndRemovals) {
    constexpr std::int64_t N = 300;
    DriftingGrid grid(edge, drift, tiny_hint, N);
    RandomGenerator rng(27, RandomStream::grain_placement);
    auto line_of = [](std::int64_t g) {
        const double s = static_cast<double>(g);
        return motion::FreeFlight{{s, -s, 2 * s}, {s + 0.5, s + 0.25, -s}};
    };
    auto radius_of = [](std::int64_t g) { return 1e-6 * static_cast<double>(g + 1); };
    std::vector<bool> present(N, true);
    for (std::int64_t g = 0; g < N; ++g)
        grid.insert(g,
                    Cell{static_cast<std::int64_t>(rng.below(3)), static_cast<std::int64_t>(rng.below(3)),
                         static_cast<std::int64_t>(rng.below(3))},
                    line_of(g), radius_of(g));
    for (int op = 0; op < 5000; ++op) {
        const auto g = static_cast<std::int64_t>(rng.below(N));
        if (!present[g]) {
            grid.insert(g, Cell{1, 1, 1}, line_of(g), radius_of(g));
            present[g] = true;
        } else if (rng.below(4) == 0) {
            grid.remove(g);
            grid.remove(g);  // a second time, as for a grain never filed (contacts off): nothing
            present[g] = false;
        } else {
            grid.step_cell(g, static_cast<int>(rng.below(3)), rng.below(2) == 0 ? -1 : 1);
        }
    }
    std::vector<int> seen(N, 0);
    for (std::int64_t g = 0; g < N; ++g) {
        if (!present[g]) continue;
        grid.for_each_in(grid.cell(g),
                         [&](const std::int64_t* ids, const DriftingGrid::Pair* lines, std::size_t grains) {
                             for (std::size_t k = 0; k < grains; ++k) {
                                 const DriftingGrid::Pair& p = lines[k / 2];
                                 const int lane = static_cast<int>(k % 2);
                                 const std::int64_t id = ids[k];
                                 ASSERT_GE(id, 0);
                                 EXPECT_EQ(grid.cell(id), grid.cell(g));
                                 EXPECT_EQ(p.flight(lane).P, line_of(id).P) << id;
                                 EXPECT_EQ(p.flight(lane).U, line_of(id).U) << id;
                                 EXPECT_EQ(p.radius[lane], radius_of(id)) << id;
                                 if (id == g) ++seen[g];
                             }
                             if (grains % 2 != 0) {  // the unused lane is empty
                                 EXPECT_EQ(lines[grains / 2].radius[1], 0.0);
                             }
                         });
    }
    for (std::int64_t g = 0; g < N; ++g) EXPECT_EQ(seen[g], present[g] ? 1 : 0) << g;
}

// The cells are at rest in a frame moving at `drift` through the lab: a point
// moving with the drift stays in its cell however long it has moved.
TEST(DriftingGrid, CellsAreAtRestInAFrameMovingThroughTheLab) {
    const DriftingGrid grid(edge, drift, tiny_hint, 1);
    const Vec3 y{1.234e-3, -0.56e-3, 7.89e-3};
    for (double t : {0.0, 1e-3, 0.37, 5.0}) {
        const Cell c = grid.cell_of(y + drift * t, t);
        EXPECT_EQ(c[0], static_cast<std::int64_t>(std::floor(y.x / edge.x))) << t;
        EXPECT_EQ(c[1], static_cast<std::int64_t>(std::floor(y.y / edge.y))) << t;
        EXPECT_EQ(c[2], static_cast<std::int64_t>(std::floor(y.z / edge.z))) << t;
        EXPECT_EQ(grid.lower_corner(c).x, static_cast<double>(c[0]) * edge.x);
    }
}

// A position 1e23 m away cast ~1e27 to an integer (undefined behaviour); it
// is clamped to the outermost cell.
TEST(DriftingGrid, CellOfAHugeCoordinateIsClamped) {
    const DriftingGrid grid({1e-4, 1e-4, 1e-4}, {0, 0, 0}, 1024, 4);
    const Cell c = grid.cell_of({0, -1e23, 1e300}, 0.0);
    EXPECT_EQ(c[0], 0);
    EXPECT_EQ(c[1], -(std::int64_t{1} << 62));
    EXPECT_EQ(c[2], std::int64_t{1} << 62);
}

// Columns (infinite edges across the axis): every grain is in column 0, a cell's neighbours are the slabs below,
// at and above it, a move along the axis brings one new slab, and a column has no side to cross. The grains a
// visit gives are exactly those of 27-cell visits in cells as wide as the whole population.
TEST(DriftingGrid, ColumnsAreSlabsOfTheWholeCrossSection) {
    constexpr double across = std::numeric_limits<double>::infinity();
    const Vec3 slab{across, across, edge.z};
    DriftingGrid columns(slab, drift, tiny_hint, 3000);
    DriftingGrid wide(Vec3{1.0, 1.0, edge.z}, drift, tiny_hint, 3000);  // 1 m: one cell across, offset so
    const Vec3 centred{0.5, 0.5, 0.0};                                  // the population sits inside it
    const Population pop;
    for (std::int64_t g = 0; g < static_cast<std::int64_t>(pop.X.size()); ++g) {
        const Cell c = columns.cell_of(pop.X[g], t0);
        EXPECT_EQ(c[0], 0);
        EXPECT_EQ(c[1], 0);
        columns.insert(g, c);
        wide.insert(g, wide.cell_of(pop.X[g] + centred, t0));
    }
    EXPECT_TRUE(columns.columns());
    EXPECT_FALSE(wide.columns());
    EXPECT_EQ(columns.lower_corner({0, 0, 3}).x, -across);
    EXPECT_EQ(columns.lower_corner({0, 0, 3}).z, 3 * edge.z);
    std::size_t seen = 0;
    for (std::int64_t z = -18; z <= 18; ++z) {
        const Cell c{0, 0, z},
            w = wide.cell_of(Vec3{0, 0, (static_cast<double>(z) + 0.5) * edge.z} + centred + drift * t0, t0);
        const auto near = visits([&](auto f) { columns.for_each_near(c, f); });
        EXPECT_EQ(near, visits([&](auto f) { wide.for_each_near(w, f); })) << z;
        for (const int direction : {-1, 1})
            EXPECT_EQ(visits([&](auto f) { columns.for_each_in_new_slab(c, 2, direction, f); }),
                      visits([&](auto f) { wide.for_each_in_new_slab(w, 2, direction, f); }))
                << z << " " << direction;
        seen += near.size();
    }
    EXPECT_GT(seen, 3000u);
    EXPECT_THROW(columns.step_cell(0, 0, 1), std::logic_error);
    columns.step_cell(0, 2, 1);  // along the axis: fine
    EXPECT_EQ(columns.cell(0)[2], pop.cells[0][2] + 1);
    EXPECT_THROW(DriftingGrid(Vec3{across, 1e-4, 1e-4}, drift, tiny_hint, 1), std::invalid_argument);
    EXPECT_THROW(DriftingGrid(Vec3{1e-4, 1e-4, across}, drift, tiny_hint, 1), std::invalid_argument);
}
