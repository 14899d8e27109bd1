#include "dedstream/engines/event_queue.hpp"

#include <gtest/gtest.h>

#include <queue>
#include <random>
#include <vector>

using namespace dedstream::engines;

namespace {

// The reference path: one binary heap of every event, same total order.
struct Later {
    bool operator()(const Event& x, const Event& y) const {
        if (x.time != y.time) return x.time > y.time;
        return x.order > y.order;
    }
};

struct HeapQueue {
    std::priority_queue<Event, std::vector<Event>, Later> heap;
    std::uint64_t sequence = 0;
    void push(Event e) {
        if (e.kind() != EventKind::touch) e.order |= sequence++;
        heap.push(e);
    }
    Event pop() {
        Event e = heap.top();
        heap.pop();
        return e;
    }
};

void expect_same(const Event& a, const Event& b, int n) {
    ASSERT_EQ(a.time, b.time) << "pop " << n;
    ASSERT_EQ(a.order, b.order) << "pop " << n;
    ASSERT_EQ(a.a, b.a) << "pop " << n;
    ASSERT_EQ(a.b, b.b) << "pop " << n;
}

}  // namespace

// The calendar queue is the fast path of a plain heap: it must pop exactly the
// same sequence, with ties, events in the current bucket, events beyond the
// ring (the overflow heap) and long empty stretches (bucket jumps), whatever
// the ring's size (a word of its occupancy bits, a part of one, several and
// a last part: the skip over empty buckets reads them).
class EventQueueRing : public ::testing::TestWithParam<std::size_t> {};

TEST_P(EventQueueRing, PopsTheSameSequenceAsABinaryHeap) {
    const double width = 1e-7;
    EventQueue calendar(width, GetParam());
    HeapQueue heap;
    std::mt19937_64 rng(7 + GetParam());
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    double now = 0.0;
    int pops = 0;
    for (int round = 0; round < 20000; ++round) {
        const int pushes = static_cast<int>(rng() % 4);
        for (int p = 0; p < pushes; ++p) {
            // Events never lie in the past: the engine predicts from `now` on.
            double t = now;
            switch (rng() % 5) {
                case 0: break;                                         // a tie with the present
                case 1: t += width * unit(rng); break;                 // this bucket or the next
                case 2: t += width * 64.0 * unit(rng); break;          // within the ring
                case 3: t += width * 1e4 * unit(rng); break;           // the overflow heap
                case 4: t = std::floor(t / width + 3) * width; break;  // a bucket edge exactly
            }
            const auto kind = static_cast<EventKind>(rng() % 5);
            const auto a = static_cast<std::int64_t>(rng() % 50), b = static_cast<std::int64_t>(rng() % 50);
            const Event e = make_event(kind, t, a, kind == EventKind::touch ? (a + 1 + b) % 51 : b);
            calendar.push(e);
            heap.push(e);
        }
        const int take = static_cast<int>(rng() % 4);
        for (int q = 0; q < take && !heap.heap.empty(); ++q) {
            ASSERT_FALSE(calendar.empty());
            const Event want = heap.pop();
            const Event got = calendar.pop();
            expect_same(got, want, pops++);
            now = got.time;
        }
        ASSERT_EQ(calendar.size(), heap.heap.size());
    }
    while (!heap.heap.empty()) expect_same(calendar.pop(), heap.pop(), pops++);
    EXPECT_TRUE(calendar.empty());
    EXPECT_GT(pops, 20000);
}

INSTANTIATE_TEST_SUITE_P(Sizes, EventQueueRing, ::testing::Values(1, 3, 64, 100, 4096));

// A sparse agenda, as a small run's: a few events far apart in a large ring, found across its empty buckets
// (and across the ring's end) in time order.
TEST(EventQueue, FindsFewEventsAcrossEmptyBuckets) {
    const double width = 1e-7;
    EventQueue calendar(width, 4096);
    HeapQueue heap;
    std::mt19937_64 rng(11);
    double now = 0.0;
    int pops = 0;
    for (int round = 0; round < 3000; ++round) {
        const double t = now + width * static_cast<double>(rng() % 6000) + width * 0.5;
        const Event e = make_event(EventKind::cross, t, static_cast<std::int64_t>(rng() % 50));
        calendar.push(e);
        heap.push(e);
        if (rng() % 2) {
            const Event want = heap.pop();
            expect_same(calendar.pop(), want, pops++);
            now = want.time;
        }
    }
    while (!heap.heap.empty()) expect_same(calendar.pop(), heap.pop(), pops++);
    EXPECT_TRUE(calendar.empty());
}

// Simultaneous touches are ordered by their grains, not by who predicted
// them: the fast engine's result must not depend on its cells.
TEST(EventQueue, SimultaneousTouchesRunInTheOrderOfTheirGrains) {
    EventQueue q(1e-7);
    q.push(make_event(EventKind::touch, 1e-6, 9, 4));
    q.push(make_event(EventKind::touch, 1e-6, 2, 7));
    q.push(make_event(EventKind::touch, 1e-6, 3, 2));
    q.push(make_event(EventKind::insert, 1e-6, 5));
    q.push(make_event(EventKind::step, 1e-6));
    EXPECT_EQ(q.pop().kind(), EventKind::insert);
    const Event first = q.pop(), second = q.pop(), third = q.pop();
    EXPECT_EQ(std::min(first.a, first.b), 2);
    EXPECT_EQ(std::max(first.a, first.b), 3);
    EXPECT_EQ(std::max(second.a, second.b), 7);
    EXPECT_EQ(std::min(third.a, third.b), 4);
    EXPECT_EQ(q.pop().kind(), EventKind::step);
}
