#include "dedstream/engines/drifting_grid.hpp"

#include <algorithm>
#include <bit>

namespace dedstream::engines {

DriftingGrid::DriftingGrid(const Vec3& edge_m, const Vec3& drift_m_s, std::size_t bucket_hint, std::size_t max_grains)
    : edge_(edge_m),
      inv_edge_{1.0 / edge_m.x, 1.0 / edge_m.y, 1.0 / edge_m.z},
      drift_(drift_m_s),
      chain_(max_grains),
      prev_(max_grains, -1),
      cell_of_grain_(max_grains) {
    const std::size_t buckets = std::bit_ceil(std::clamp<std::size_t>(bucket_hint, 1024, std::size_t{1} << 24));
    shift_ = 64 - std::countr_zero(buckets);
    head_.assign(buckets, -1);
}

void DriftingGrid::link(std::int64_t g) {
    const auto i = static_cast<std::size_t>(g);
    chain_[i].key = pack(cell_of_grain_[i]);
    const std::size_t b = bucket(chain_[i].key);
    prev_[i] = -1;
    chain_[i].next = head_[b];
    if (head_[b] >= 0) prev_[static_cast<std::size_t>(head_[b])] = g;
    head_[b] = g;
}

void DriftingGrid::unlink(std::int64_t g) {
    const auto i = static_cast<std::size_t>(g);
    const std::int64_t next = chain_[i].next;
    if (prev_[i] >= 0)
        chain_[static_cast<std::size_t>(prev_[i])].next = next;
    else
        head_[bucket(chain_[i].key)] = next;
    if (next >= 0) prev_[static_cast<std::size_t>(next)] = prev_[i];
    chain_[i].next = prev_[i] = -1;
}

void DriftingGrid::insert(std::int64_t g, const Cell& c) {
    cell_of_grain_[static_cast<std::size_t>(g)] = c;
    link(g);
}

void DriftingGrid::remove(std::int64_t g) { unlink(g); }

void DriftingGrid::step_cell(std::int64_t g, int axis, int direction) {
    unlink(g);
    cell_of_grain_[static_cast<std::size_t>(g)][static_cast<std::size_t>(axis)] += direction;
    link(g);
}

}  // namespace dedstream::engines
