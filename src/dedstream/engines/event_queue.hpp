#pragma once
// The fast engine's agenda: predicted events with lazy invalidation
// (DynamO's scheme). An event carries the trajectory counters of
// its grains at prediction time; a grain's counter changes whenever its
// trajectory does, which silently voids every older event about it.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace dedstream::engines {

// At equal times events run in this order: a grain enters before anything
// else at its step, an exit happens before the step that would not see the
// grain any more, a predicted touch joins its grains before the step that
// resolves it, and cell crossings (never at grid times by design) come last.
// A free path's next piece under gas drag (renew) comes after everything else at its instant.
enum class EventKind : std::uint8_t { insert = 0, exit = 1, touch = 2, step = 3, cross = 4, renew = 5 };

// 32 bytes, so that the heap moves little memory. Grid events (insert, exit,
// touch, step) happen at t_k = k dt exactly; their step is recovered from the time.
struct Event {
    double time = 0.0;
    // kind (top 3 bits), axis (2 bits), direction (1 bit: 1 for -1), then a
    // tie-break in the low 58 bits: for touches the two
    // grains (so that simultaneous touches are taken in an order that does not
    // depend on which cell or event found them first), for the rest the
    // sequence of prediction.
    std::uint64_t order = 0;
    std::int32_t a = -1, b = -1;  // grains
    std::uint32_t counter_a = 0, counter_b = 0;

    EventKind kind() const { return static_cast<EventKind>(order >> 61); }
    int axis() const { return static_cast<int>((order >> 59) & 3); }
    int direction() const { return (order >> 58) & 1 ? -1 : +1; }  // of a cell crossing
};
static_assert(sizeof(Event) == 32);

inline Event make_event(EventKind kind, double time, std::int64_t a = -1, std::int64_t b = -1,
                        std::uint32_t counter_a = 0, std::uint32_t counter_b = 0, int axis = 0, int direction = 1) {
    Event e;
    e.time = time;
    e.order = (static_cast<std::uint64_t>(kind) << 61) | (static_cast<std::uint64_t>(axis) << 59) |
              (static_cast<std::uint64_t>(direction < 0 ? 1 : 0) << 58);
    if (kind == EventKind::touch) {  // grain ids are below 2^29 (case files allow 1e8 grains)
        const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
        e.order |= (lo << 29) | hi;
    }
    e.a = static_cast<std::int32_t>(a);
    e.b = static_cast<std::int32_t>(b);
    e.counter_a = counter_a;
    e.counter_b = counter_b;
    return e;
}

// A calendar queue (Brown 1988): events fall into buckets of `width` seconds;
// only the current bucket is kept as a (small, cache-resident) binary heap,
// the next few thousand buckets are lists in arrival order, and events beyond
// them wait in an overflow heap. Push and pop cost O(1) on average instead of
// O(log n) on a heap of every grain's next crossing. The order of events is the
// same total order as a single heap's: (time, kind, tie-break).
//
// The buckets' lists are threaded through one pool of nodes with a free list:
// a vector per bucket had cost every bucket its own allocations as it filled
// (a 1000-grain run pushes ~60 000 events into ~15 000 buckets: a malloc or a
// reallocation for most of them, and 1 MiB of buffers touched once).
class EventQueue {
public:
    explicit EventQueue(double bucket_width_s = 1e-7, std::size_t buckets = 4096)
        : width_(bucket_width_s), ring_(std::max<std::size_t>(buckets, 1)), occupied_((ring_.size() + 63) / 64, 0) {}

    void push(Event e) {
        if (e.kind() != EventKind::touch) e.order |= next_sequence_++;  // ties: order of prediction
        ++size_;
        const std::int64_t b = bucket_of(e.time);
        if (b <= current_) {
            current_heap_.push_back(e);
            std::push_heap(current_heap_.begin(), current_heap_.end(), Later{});
        } else if (b < current_ + static_cast<std::int64_t>(ring_.size())) {
            append_to_ring(b, e);
        } else {
            overflow_.push_back(e);
            std::push_heap(overflow_.begin(), overflow_.end(), Later{});
        }
    }
    bool empty() const { return size_ == 0; }
    std::size_t size() const { return size_; }
    // Inlined into the event loop whatever the caller's size (out of line it
    // costs 0.8 % more instructions at the densest point, bench/gas_cost).
    [[gnu::always_inline]] Event pop() {
        while (current_heap_.empty()) advance();
        std::pop_heap(current_heap_.begin(), current_heap_.end(), Later{});
        Event e = current_heap_.back();
        current_heap_.pop_back();
        --size_;
        return e;
    }

private:
    struct Later {
        bool operator()(const Event& x, const Event& y) const {
            if (x.time != y.time) return x.time > y.time;
            return x.order > y.order;
        }
    };
    std::int64_t bucket_of(double t) const { return static_cast<std::int64_t>(std::floor(t / width_)); }

    // Makes the next non-empty bucket current (straight to it: a sparse run's buckets are mostly empty, and
    // stepping through them one at a time was 7 % of a 1000-grain run).
    void advance() {
        if (in_ring_ == 0 && !overflow_.empty())
            current_ = std::max(current_ + 1, bucket_of(overflow_.front().time));  // jump over empty time
        else if (in_ring_ == 0)
            ++current_;
        else
            current_ += 1 + empty_buckets_after(current_);
        take_bucket(current_);
        // Overflow events that now fall within reach of the ring.
        const std::int64_t horizon = current_ + static_cast<std::int64_t>(ring_.size());
        while (!overflow_.empty() && bucket_of(overflow_.front().time) < horizon) {
            std::pop_heap(overflow_.begin(), overflow_.end(), Later{});
            const Event e = overflow_.back();
            overflow_.pop_back();
            const std::int64_t b = bucket_of(e.time);
            if (b <= current_)
                current_heap_.push_back(e);
            else
                append_to_ring(b, e);
        }
        std::make_heap(current_heap_.begin(), current_heap_.end(), Later{});
    }

    // How many empty buckets follow `bucket` in the ring before an occupied one (one is: in_ring_ > 0). Every
    // overflow event lies a whole ring beyond the current bucket, so none can fall into the buckets skipped.
    std::int64_t empty_buckets_after(std::int64_t bucket) const {
        const std::size_t n = ring_.size();
        const std::size_t from = static_cast<std::size_t>(bucket + 1) % n;
        // The ring's occupancy read from `from` on, a word at a time, wrapping once.
        for (std::size_t at = from, scanned = 0; scanned < n + 64;) {
            const std::size_t word = at / 64, bit = at % 64;
            const std::uint64_t bits = occupied_[word] >> bit;
            if (bits != 0) {
                const std::size_t found = at + static_cast<std::size_t>(std::countr_zero(bits));
                return static_cast<std::int64_t>((found + n - from) % n);
            }
            const std::size_t next = (word + 1) * 64;
            scanned += next - at;
            at = next >= n ? 0 : next;
        }
        return 0;  // not reached while in_ring_ > 0
    }
    void mark(std::size_t slot, bool occupied) {
        const std::uint64_t bit = std::uint64_t{1} << (slot % 64);
        occupied_[slot / 64] = occupied ? occupied_[slot / 64] | bit : occupied_[slot / 64] & ~bit;
    }

    // A bucket of the ring: its events' nodes in arrival order (none: -1).
    struct Bucket {
        std::int32_t head = -1, tail = -1;
    };
    struct Node {
        Event event;
        std::int32_t next = -1;
    };

    void append_to_ring(std::int64_t bucket, const Event& e) {
        std::int32_t n = free_;
        if (n >= 0) {
            free_ = nodes_[static_cast<std::size_t>(n)].next;
        } else {
            n = static_cast<std::int32_t>(nodes_.size());
            nodes_.emplace_back();
        }
        nodes_[static_cast<std::size_t>(n)] = {e, -1};
        const std::size_t at = static_cast<std::size_t>(bucket) % ring_.size();
        Bucket& slot = ring_[at];
        (slot.tail >= 0 ? nodes_[static_cast<std::size_t>(slot.tail)].next : slot.head) = n;
        slot.tail = n;
        mark(at, true);
        ++in_ring_;
    }
    // Moves a bucket's events, in arrival order, onto the (empty) current heap, and its nodes to the free list.
    void take_bucket(std::int64_t bucket) {
        const std::size_t at = static_cast<std::size_t>(bucket) % ring_.size();
        Bucket& slot = ring_[at];
        mark(at, false);
        for (std::int32_t n = slot.head; n >= 0;) {
            Node& node = nodes_[static_cast<std::size_t>(n)];
            current_heap_.push_back(node.event);
            const std::int32_t next = node.next;
            node.next = free_;
            free_ = n;
            n = next;
            --in_ring_;
        }
        slot = Bucket{};
    }

    double width_;
    std::vector<Bucket> ring_;
    std::vector<std::uint64_t> occupied_;  // a bit per bucket of the ring: it holds events
    std::vector<Node> nodes_;              // the ring's events, and free nodes chained from free_
    std::int32_t free_ = -1;
    std::vector<Event> current_heap_;
    std::vector<Event> overflow_;  // a heap
    std::int64_t current_ = -1;
    std::size_t in_ring_ = 0;
    std::size_t size_ = 0;
    std::uint64_t next_sequence_ = 0;
};

}  // namespace dedstream::engines
