#pragma once
// A hashed uniform cell grid: cells of a fixed edge length, stored in a
// power-of-two bucket table (a dense grid of the 20 mm box in 60 um cells
// would need 10^8 cells). Each slot remembers its exact cell so that hash
// collisions never produce a pair twice.
#include <cmath>
#include <cstdint>
#include <vector>

#include "dedstream/core/vec3.hpp"

namespace dedstream::engines {

class NeighbourGrid {
public:
    void reset(double cell_size_m, std::size_t expected_slots);
    void insert(std::uint32_t slot, const Vec3& p);
    std::size_t bucket_count() const { return head_.size(); }

    // Calls visit(slot) for every slot in the 27 cells around p.
    template <typename Visit>
    void for_each_near(const Vec3& p, Visit&& visit) const {
        const std::int64_t cx = cell(p.x), cy = cell(p.y), cz = cell(p.z);
        for (std::int64_t dz = -1; dz <= 1; ++dz)
            for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dx = -1; dx <= 1; ++dx) {
                    const std::uint64_t key = pack(cx + dx, cy + dy, cz + dz);
                    for (std::int32_t s = head_[bucket(key)]; s >= 0; s = next_[static_cast<std::size_t>(s)])
                        if (cell_key_[static_cast<std::size_t>(s)] == key) visit(static_cast<std::uint32_t>(s));
                }
    }

private:
    // Clamped before the cast (a float beyond int64 is undefined behaviour; a
    // NaN clamps to the low end): far-away cells share a key, which only
    // costs distance checks, as hash collisions do.
    std::int64_t cell(double x) const { return static_cast<std::int64_t>(clamp_cell(std::floor(x * inv_cell_))); }
    static double clamp_cell(double c) {
        constexpr double limit = 0x1p62;
        const double above = c > -limit ? c : -limit;  // maxsd/minsd, no branch
        return above < limit ? above : limit;
    }
    static std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
        constexpr std::uint64_t m = (1ULL << 21) - 1;
        return (static_cast<std::uint64_t>(x) & m) | ((static_cast<std::uint64_t>(y) & m) << 21) |
               ((static_cast<std::uint64_t>(z) & m) << 42);
    }
    std::size_t bucket(std::uint64_t key) const {
        return static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ULL) >> shift_);
    }

    double inv_cell_ = 1.0;
    int shift_ = 52;
    std::vector<std::int32_t> head_;
    std::vector<std::int32_t> next_;
    std::vector<std::uint64_t> cell_key_;
    std::vector<std::size_t> used_;  // the buckets made non-empty since the reset
};

}  // namespace dedstream::engines
