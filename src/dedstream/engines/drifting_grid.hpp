#pragma once
// Cells holding the fast engine's free grains. Membership is kept exact by
// cell-crossing events (a free grain's cell changes only at a crossing), so
// any two free grains closer than a cell edge are always in neighbouring
// cells. Buckets are hashed (the frame is unbounded) and each holds an
// intrusive doubly linked list of grain ids, so moving a grain is O(1).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "dedstream/core/vec3.hpp"

namespace dedstream::engines {

using Cell = std::array<std::int64_t, 3>;

class DriftingGrid {
public:
    // Cells are boxes of edge (e.x, e.y, e.z); the smallest edge must be at
    // least the largest contact distance.
    //
    // The cells are at rest in a frame that moves through the lab at the
    // constant velocity `drift`: a cell is a box in Y = x - drift t, x the lab
    // position. With the stream's velocity as drift a free grain moves among
    // the cells only at its velocity relative to the stream plus g times its
    // age, so it crosses few walls however late it entered (the flight law
    // finds the crossings: motion::FlightLaw::leave_cell). Any drift is
    // correct; only the cost changes.
    DriftingGrid(const Vec3& edge_m, const Vec3& drift_m_s, std::size_t bucket_hint, std::size_t max_grains);

    // Memory per grain the grid may hold (next_, prev_, key_, cell_of_grain_).
    static constexpr std::size_t bytes_per_grain = 2 * sizeof(std::int64_t) + sizeof(std::uint64_t) + sizeof(Cell);

    const Vec3& edge() const { return edge_; }
    const Vec3& drift() const { return drift_; }
    // Cell coordinates of lab position x at time t.
    Vec3 cell_coordinates(const Vec3& x, double t) const { return x - drift_ * t; }
    // The lower corner, in cell coordinates, of a cell.
    Vec3 lower_corner(const Cell& c) const {
        return {static_cast<double>(c[0]) * edge_.x, static_cast<double>(c[1]) * edge_.y,
                static_cast<double>(c[2]) * edge_.z};
    }
    // The cell holding lab position x at time t.
    Cell cell_of(const Vec3& x, double t) const {
        const Vec3 Y = cell_coordinates(x, t);
        return {to_cell(Y.x * inv_edge_.x), to_cell(Y.y * inv_edge_.y), to_cell(Y.z * inv_edge_.z)};
    }
    const Cell& cell(std::int64_t grain) const { return cell_of_grain_[static_cast<std::size_t>(grain)]; }

    void insert(std::int64_t grain, const Cell& c);
    void remove(std::int64_t grain);
    // Moves a grain one cell along `axis` (direction +1 or -1).
    void step_cell(std::int64_t grain, int axis, int direction);

    template <typename Visit>
    void for_each_in(const Cell& c, Visit&& visit) const {
        for_each_with_key(pack(c), visit);
    }
    // The 27 cells around c (z, then y, then x outermost to innermost). Their keys are put together from
    // each axis's three fields (a key of a cell near c is one OR of them per axis, not a packing).
    template <typename Visit>
    void for_each_near(const Cell& c, Visit&& visit) const {
        const Fields x = fields_around(c[0], 0), y = fields_around(c[1], 1), z = fields_around(c[2], 2);
        for (const std::uint64_t kz : z)
            for (const std::uint64_t ky : y)
                for (const std::uint64_t kx : x) for_each_with_key(kz | ky | kx, visit);
    }
    // The cells meeting the cube of half-edge `reach` around the lab
    // position X at time t: all that can hold a grain centre within `reach`
    // of X. Usually one cell, as a cell edge is several contact distances.
    template <typename Visit>
    void for_each_within(const Vec3& X, double t, double reach, Visit&& visit) const {
        // Padded by far more than round-off in cell coordinates: a grain
        // within an ulp of a wall may still be filed in the cell behind it.
        // Lab positions come from falling-frame paths whose g t^2 / 2 term
        // rounds off by up to a millionth of a diameter (the limit the cost
        // estimate enforces), hence 1e-6 of an edge (an edge >= a diameter);
        // the drift term grows with t.
        const double terms = std::abs(X.x) + std::abs(X.y) + std::abs(X.z) +
                             std::abs(t) * (std::abs(drift_.x) + std::abs(drift_.y) + std::abs(drift_.z));
        const double padded = reach * (1.0 + 1e-9) + 1e-6 * std::min({edge_.x, edge_.y, edge_.z}) +
                              64.0 * std::numeric_limits<double>::epsilon() * terms;
        const Vec3 r{padded, padded, padded};
        const Cell lo = cell_of(X - r, t), hi = cell_of(X + r, t);
        for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
            for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
                for (std::int64_t x = lo[0]; x <= hi[0]; ++x) for_each_in({x, y, z}, visit);
    }
    // The 9 cells that become neighbours when a grain moves from c one cell
    // along `axis` in `direction`: the far slab of the new cell's stencil.
    template <typename Visit>
    void for_each_in_new_slab(const Cell& moved_to, int axis, int direction, Visit&& visit) const {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        const std::uint64_t slab = field(moved_to[static_cast<std::size_t>(axis)] + direction, axis);
        const Fields fu = fields_around(moved_to[static_cast<std::size_t>(u)], u);
        const Fields fv = fields_around(moved_to[static_cast<std::size_t>(v)], v);
        for (const std::uint64_t ku : fu)
            for (const std::uint64_t kv : fv) for_each_with_key(slab | ku | kv, visit);
    }

private:
    // Clamped before the cast, which is undefined beyond int64 (NaN clamps low).
    static std::int64_t to_cell(double y) {
        constexpr double limit = 0x1p62;
        const double f = std::floor(y);
        const double above = f > -limit ? f : -limit;
        return static_cast<std::int64_t>(above < limit ? above : limit);
    }
    // A cell's key: its three coordinates' low 21 bits side by side (cells 2^21 apart share a key: a grain
    // that far away is visited as a neighbour, and its touch prediction finds it out of reach).
    static std::uint64_t field(std::int64_t coordinate, int axis) {
        constexpr std::uint64_t m = (1ULL << 21) - 1;
        return (static_cast<std::uint64_t>(coordinate) & m) << (21 * axis);
    }
    static std::uint64_t pack(const Cell& c) { return field(c[0], 0) | field(c[1], 1) | field(c[2], 2); }
    using Fields = std::array<std::uint64_t, 3>;  // of coordinates c - 1, c, c + 1 along an axis
    static Fields fields_around(std::int64_t c, int axis) {
        return {field(c - 1, axis), field(c, axis), field(c + 1, axis)};
    }
    template <typename Visit>
    void for_each_with_key(std::uint64_t key, Visit&& visit) const {
        for (std::int64_t g = head_[bucket(key)]; g >= 0; g = chain_[static_cast<std::size_t>(g)].next)
            if (chain_[static_cast<std::size_t>(g)].key == key) visit(g);
    }
    std::size_t bucket(std::uint64_t key) const {
        return static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ULL) >> shift_);
    }
    void link(std::int64_t grain);
    void unlink(std::int64_t grain);

    Vec3 edge_;
    Vec3 inv_edge_;
    Vec3 drift_;
    int shift_;
    std::vector<std::int64_t> head_;
    // A grain's cell key and the next grain of its bucket side by side: a
    // bucket's walk (for_each_in, most of a neighbour search's time) reads
    // one cache line a grain, not two.
    struct Chain {
        std::uint64_t key = 0;
        std::int64_t next = -1;
    };
    std::vector<Chain> chain_;
    std::vector<std::int64_t> prev_;
    std::vector<Cell> cell_of_grain_;
};

}  // namespace dedstream::engines
