#include "dedstream/engines/neighbour_grid.hpp"

#include <algorithm>
#include <bit>

namespace dedstream::engines {

void NeighbourGrid::reset(double cell_size_m, std::size_t expected_slots) {
    inv_cell_ = 1.0 / cell_size_m;
    // Twice as many buckets as slots keeps the lists short.
    const std::size_t buckets = std::bit_ceil(std::max<std::size_t>(1024, 2 * expected_slots));
    shift_ = 64 - std::countr_zero(buckets);
    if (head_.size() == buckets && used_.size() < buckets / 16) {
        // A table as large as before, a few of its buckets used (the fast
        // engine's stepper, emptied and refilled thousands of times): unset
        // those rather than the whole table.
        for (const std::size_t b : used_) head_[b] = -1;
    } else {
        head_.assign(buckets, -1);
    }
    used_.clear();
    next_.clear();
    cell_key_.clear();
}

void NeighbourGrid::insert(std::uint32_t slot, const Vec3& p) {
    if (next_.size() <= slot) {
        next_.resize(slot + 1, -1);
        cell_key_.resize(slot + 1, 0);
    }
    const std::uint64_t key = pack(cell(p.x), cell(p.y), cell(p.z));
    const std::size_t b = bucket(key);
    cell_key_[slot] = key;
    if (head_[b] < 0) used_.push_back(b);
    next_[slot] = head_[b];
    head_[b] = static_cast<std::int32_t>(slot);
}

}  // namespace dedstream::engines
