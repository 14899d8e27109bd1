#pragma once
// The fast engine's agenda: a binary min-heap of predicted events with lazy
// invalidation (DynamO's scheme). An event carries the trajectory counters of
// its grains at prediction time; a grain's counter changes whenever its
// trajectory does, which silently voids every older event about it.
#include <cstdint>
#include <queue>
#include <vector>

namespace dedstream::engines {

// At equal times events run in this order: a grain enters before anything
// else at its step, an exit happens before the step that would not see the
// grain any more, a predicted touch joins its grains before the step that
// resolves it, and cell crossings (never at grid times by design) come last.
enum class EventKind : std::uint8_t { insert = 0, exit = 1, touch = 2, step = 3, cross = 4 };

// 32 bytes, so that the heap moves little memory. Grid events (insert, exit,
// touch, step) happen at t_k = k dt exactly; their step is recovered from the time.
struct Event {
    double time = 0.0;
    std::uint64_t order = 0;  // kind (top 3 bits), axis (2 bits), then the sequence of prediction
    std::int32_t a = -1, b = -1;  // grains
    std::uint32_t counter_a = 0, counter_b = 0;

    EventKind kind() const { return static_cast<EventKind>(order >> 61); }
    int axis() const { return static_cast<int>((order >> 59) & 3); }
};
static_assert(sizeof(Event) == 32);

inline Event make_event(EventKind kind, double time, std::int64_t a = -1, std::int64_t b = -1,
                        std::uint32_t counter_a = 0, std::uint32_t counter_b = 0, int axis = 0) {
    Event e;
    e.time = time;
    e.order = (static_cast<std::uint64_t>(kind) << 61) | (static_cast<std::uint64_t>(axis) << 59);
    e.a = static_cast<std::int32_t>(a);
    e.b = static_cast<std::int32_t>(b);
    e.counter_a = counter_a;
    e.counter_b = counter_b;
    return e;
}

class EventQueue {
public:
    void push(Event e) {
        e.order |= next_sequence_++;  // ties: kind first, then order of prediction (deterministic)
        heap_.push(e);
    }
    const Event& top() const { return heap_.top(); }
    Event pop() {
        Event e = heap_.top();
        heap_.pop();
        return e;
    }
    bool empty() const { return heap_.empty(); }
    std::size_t size() const { return heap_.size(); }

private:
    struct Later {
        bool operator()(const Event& x, const Event& y) const {
            if (x.time != y.time) return x.time > y.time;
            return x.order > y.order;
        }
    };
    std::priority_queue<Event, std::vector<Event>, Later> heap_;
    std::uint64_t next_sequence_ = 0;
};

}  // namespace dedstream::engines
