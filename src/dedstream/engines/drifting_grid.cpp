#include "dedstream/engines/drifting_grid.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace dedstream::engines {

DriftingGrid::DriftingGrid(const Vec3& edge_m, const Vec3& drift_m_s, std::size_t bucket_hint, std::size_t max_grains,
                           bool keep_lines)
    : edge_(edge_m),
      columns_(std::isinf(edge_m.x)),
      inv_edge_{1.0 / edge_m.x, 1.0 / edge_m.y, 1.0 / edge_m.z},
      drift_(drift_m_s),
      keep_lines_(keep_lines),
      in_entry_(keep_lines ? 0 : Entry::near_capacity),
      place_(max_grains),
      cell_of_grain_(max_grains) {
    auto positive = [](double e) { return e > 0.0; };  // NaN fails
    if (!positive(edge_m.x) || !positive(edge_m.y) || !positive(edge_m.z) || !std::isfinite(edge_m.z) ||
        std::isinf(edge_m.x) != std::isinf(edge_m.y))
        throw std::invalid_argument(
            "drifting grid: cell edges must be positive, finite along the axis, and across it both finite or both "
            "infinite (columns)");
    const std::size_t buckets = std::bit_ceil(std::clamp<std::size_t>(bucket_hint, 1024, std::size_t{1} << 24));
    shift_ = 64 - std::countr_zero(buckets);
    head_.assign(buckets, -1);
}

void DriftingGrid::link(std::int64_t g, const Member& member) {
    const auto i = static_cast<std::size_t>(g);
    const std::uint64_t key = pack(cell_of_grain_[i]);
    std::int32_t e = find(key);
    if (e < 0) {  // a cell newly occupied: a free entry, or a new one
        if (free_entry_ >= 0) {
            e = free_entry_;
            free_entry_ = entries_[static_cast<std::size_t>(e)].next;
        } else {
            e = static_cast<std::int32_t>(entries_.size());
            entries_.emplace_back();
        }
        Entry& entry = entries_[static_cast<std::size_t>(e)];
        const std::size_t b = bucket(key);
        entry.key = key;
        entry.next = head_[b];
        head_[b] = e;
    }
    Entry& entry = entries_[static_cast<std::size_t>(e)];
    const std::size_t k = entry.count;
    entry.push(g, in_entry_);
    if (keep_lines_) {
        std::vector<Pair>& lines = entry.lines;
        if (k / 2 == lines.size()) lines.emplace_back();
        lines[k / 2].set(static_cast<int>(k % 2), member.line, member.radius);
    }
    place_[i] = {e, static_cast<std::int32_t>(k)};
}

void DriftingGrid::Entry::push(std::int64_t g, std::uint32_t in_entry) {
    if (count < in_entry) {
        near[count++] = g;
        return;
    }
    if (count == in_entry) spilled.assign(near, near + in_entry);
    spilled.push_back(g);
    ++count;
}

void DriftingGrid::Entry::pop(std::uint32_t in_entry) {
    --count;
    if (count >= in_entry) spilled.pop_back();
    if (count == in_entry) {  // back into the entry
        std::copy(spilled.begin(), spilled.end(), near);
        spilled.clear();
    }
}

DriftingGrid::Member DriftingGrid::unlink(std::int64_t g) {
    const auto i = static_cast<std::size_t>(g);
    const Place p = place_[i];
    Entry& entry = entries_[static_cast<std::size_t>(p.entry)];
    const auto k = static_cast<std::size_t>(p.index);
    const std::size_t last = entry.count - 1;
    Member member{};
    if (keep_lines_) {
        std::vector<Pair>& lines = entry.lines;
        Pair& pair = lines[k / 2];
        const int lane = static_cast<int>(k % 2);
        member = {pair.flight(lane), pair.radius[lane]};
        if (k != last) {  // the cell's last grain takes its place
            const Pair& from = lines[last / 2];
            pair.set(lane, from.flight(static_cast<int>(last % 2)), from.radius[last % 2]);
        }
        lines[last / 2].set(static_cast<int>(last % 2), {}, 0.0);  // an unused lane holds zeros
        if (last % 2 == 0) lines.pop_back();
    }
    std::int64_t* ids = entry.ids(in_entry_);
    if (k != last) {
        ids[k] = ids[last];
        place_[static_cast<std::size_t>(ids[k])].index = p.index;
    }
    entry.pop(in_entry_);
    place_[i] = Place{};
    if (entry.count == 0) {  // the cell is empty: out of its bucket, onto the free list
        std::int32_t* link = &head_[bucket(entry.key)];
        while (*link != p.entry) link = &entries_[static_cast<std::size_t>(*link)].next;
        *link = entry.next;
        entry.next = free_entry_;
        free_entry_ = p.entry;
    }
    return member;
}

void DriftingGrid::insert(std::int64_t g, const Cell& c, const motion::FreeFlight& line, double radius) {
    cell_of_grain_[static_cast<std::size_t>(g)] = c;
    link(g, Member{line, radius});
}

void DriftingGrid::remove(std::int64_t g) {
    if (place_[static_cast<std::size_t>(g)].entry >= 0) unlink(g);  // not in a cell (never filed, or removed): nothing
}

void DriftingGrid::step_cell(std::int64_t g, int axis, int direction) {
    if (columns_ && axis != 2) throw std::logic_error("drifting grid: a grain cannot cross a column's side");
    const Member member = unlink(g);
    cell_of_grain_[static_cast<std::size_t>(g)][static_cast<std::size_t>(axis)] += direction;
    link(g, member);
}

}  // namespace dedstream::engines
