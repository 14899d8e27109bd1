#pragma once
// Cells holding the fast engine's free grains. Membership is kept exact by
// cell-crossing events (a free grain's cell changes only at a crossing), so
// any two free grains closer than a cell edge are always in neighbouring
// cells. Cells are hashed (the frame is unbounded); each holds its grains'
// ids side by side and, for paths that are lines in their frame (no gas),
// each grain's line and radius beside them, so that a touch prediction's
// reject (most of the engine's time) streams through a cell instead of
// chasing a list of ids through three arrays. Moving a grain is O(1): it
// swaps places with its cell's last.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "dedstream/core/vec3.hpp"
#include "dedstream/motion/free_flight.hpp"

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
    //
    // With keep_lines, a cell holds beside its grains' ids their lines in the
    // paths' frame and their radii, two by two (motion::FlightPair): the touch
    // predictions' data, for paths that are lines there. Other paths look
    // their grains up by id.
    //
    // Columns: with infinite edges across the axis (e.x and e.y both
    // infinite) a cell is a slab of the whole cross-section, e.z thick, and
    // its neighbours are the slabs above and below: a grain crosses only the
    // slabs' walls, and a visit reads 3 cells (9 for a new slab's) fewer than
    // 27 hash lookups (docs/theory/fast-engine.md, "Drifting cells").
    DriftingGrid(const Vec3& edge_m, const Vec3& drift_m_s, std::size_t bucket_hint, std::size_t max_grains,
                 bool keep_lines = true);

    using Pair = motion::FlightPair;

    // Memory per grain the grid may hold (its id, half a pair, its place, its cell).
    static constexpr std::size_t bytes_per_grain =
        sizeof(std::int64_t) + sizeof(Pair) / 2 + 2 * sizeof(std::int32_t) + sizeof(Cell);

    const Vec3& edge() const { return edge_; }
    bool columns() const { return columns_; }
    const Vec3& drift() const { return drift_; }
    // Cell coordinates of lab position x at time t.
    Vec3 cell_coordinates(const Vec3& x, double t) const { return x - drift_ * t; }
    // The lower corner, in cell coordinates, of a cell (across the axis -infinity, for columns).
    Vec3 lower_corner(const Cell& c) const {
        const double z = static_cast<double>(c[2]) * edge_.z;
        if (columns_) return {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), z};
        return {static_cast<double>(c[0]) * edge_.x, static_cast<double>(c[1]) * edge_.y, z};
    }
    // The cell holding lab position x at time t.
    Cell cell_of(const Vec3& x, double t) const {
        const Vec3 Y = cell_coordinates(x, t);
        return {to_cell(Y.x * inv_edge_.x), to_cell(Y.y * inv_edge_.y), to_cell(Y.z * inv_edge_.z)};
    }
    const Cell& cell(std::int64_t grain) const { return cell_of_grain_[static_cast<std::size_t>(grain)]; }

    void insert(std::int64_t grain, const Cell& c, const motion::FreeFlight& line = {}, double radius = 0.0);
    void remove(std::int64_t grain);  // a grain in no cell: nothing to do
    // Moves a grain one cell along `axis` (direction +1 or -1).
    void step_cell(std::int64_t grain, int axis, int direction);

    // The visits below call visit(ids, lines, grains) once for each cell when visit takes a (const
    // std::int64_t*, const Pair*, std::size_t) (the cell's grains ids[0, grains), grain k's line in lane
    // k % 2 of lines[k / 2]; only with keep_lines), else visit(grain id) for each grain.
    template <typename Visit>
    void for_each_in(const Cell& c, Visit&& visit) const {
        for_each_with_key(pack(c), visit);
    }
    // The 27 cells around c (z, then y, then x outermost to innermost). Their keys are put together from
    // each axis's three fields (a key of a cell near c is one OR of them per axis, not a packing).
    template <typename Visit>
    void for_each_near(const Cell& c, Visit&& visit) const {
        if (columns_) {  // the slabs below, at and above c (every grain is in column 0 across the axis)
            for (const std::uint64_t kz : fields_around(c[2], 2)) for_each_with_key(kz, visit);
            return;
        }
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
    // For columns (where a grain moves only along the axis) that is the one slab beyond.
    template <typename Visit>
    void for_each_in_new_slab(const Cell& moved_to, int axis, int direction, Visit&& visit) const {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        const std::uint64_t slab = field(moved_to[static_cast<std::size_t>(axis)] + direction, axis);
        if (columns_) {
            for_each_with_key(slab, visit);
            return;
        }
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
        const std::int32_t e = find(key);
        if (e < 0) return;
        const Entry& entry = entries_[static_cast<std::size_t>(e)];
        if constexpr (std::is_invocable_v<Visit&, const std::int64_t*, const Pair*, std::size_t>) {
            visit(entry.ids(in_entry_), entry.lines.data(), entry.count);
        } else {
            const std::int64_t* ids = entry.ids(in_entry_);
            for (std::size_t k = 0; k < entry.count; ++k) visit(ids[k]);
        }
    }
    std::size_t bucket(std::uint64_t key) const {
        return static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ULL) >> shift_);
    }
    // The entry of the cell of this key (-1: empty).
    std::int32_t find(std::uint64_t key) const {
        for (std::int32_t e = head_[bucket(key)]; e >= 0; e = entries_[static_cast<std::size_t>(e)].next)
            if (entries_[static_cast<std::size_t>(e)].key == key) return e;
        return -1;
    }
    struct Member {
        motion::FreeFlight line;
        double radius;
    };
    void link(std::int64_t grain, const Member& member);
    Member unlink(std::int64_t grain);

    Vec3 edge_;
    bool columns_;  // infinite edges across the axis: cells are slabs (x and y coordinates always 0)
    Vec3 inv_edge_;
    Vec3 drift_;
    int shift_;
    bool keep_lines_;
    std::uint32_t in_entry_;  // ids kept in a cell's entry at most (0 with lines)
    // An occupied cell: its key, the next cell of its bucket, its grains' ids
    // (and lines). Without lines, up to three ids are kept in the entry
    // itself, more in `spilled`: a cell under drag holds one to three grains,
    // whose ids then share the entry's cache line (reading them from a
    // vector of their own had made runs under drag 3-7 % slower). With
    // lines, a cell holds tens of grains and every id is in `spilled`. An
    // emptied cell's entry goes to a free list with its storage, so a stream
    // that moves on through the cells reuses entries rather than allocating.
    struct Entry {
        static constexpr std::uint32_t near_capacity = 3;
        std::uint64_t key = 0;
        std::int32_t next = -1;
        std::uint32_t count = 0;
        std::int64_t near[near_capacity] = {};
        std::vector<std::int64_t> spilled;  // every id, while count > the grid's in_entry_
        std::vector<Pair> lines;            // with keep_lines: grain k's in lane k % 2 of lines[k / 2]

        const std::int64_t* ids(std::uint32_t in_entry) const { return count <= in_entry ? near : spilled.data(); }
        std::int64_t* ids(std::uint32_t in_entry) { return count <= in_entry ? near : spilled.data(); }
        void push(std::int64_t g, std::uint32_t in_entry);
        void pop(std::uint32_t in_entry);
    };
    std::vector<std::int32_t> head_;  // by bucket: its first cell's entry
    std::vector<Entry> entries_;
    std::int32_t free_entry_ = -1;  // chained through Entry::next
    struct Place {
        std::int32_t entry = -1, index = -1;
    };
    std::vector<Place> place_;  // by grain: its cell's entry and its index there
    std::vector<Cell> cell_of_grain_;
};

}  // namespace dedstream::engines
