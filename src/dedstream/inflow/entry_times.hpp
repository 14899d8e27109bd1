#pragma once
// When grains enter and at which outlet (docs/theory/inflow.md#timing): `regular` (grain n at
// n / N_dot, outlets in turn) or `poisson` (exponential gaps of mean
// 1 / N_dot, a random outlet), from the seed's insertion-timing stream alone.
// The inflow source draws its schedule from here, and so does anything that
// must know the schedule without running it (the steady-state window).
#include <cstdint>

#include "dedstream/core/random.hpp"
#include "dedstream/model/case.hpp"

namespace dedstream::inflow {

// Total grain insertion rate N_dot = m_dot / <m>, all outlets, with <m> the
// number-mean grain mass of the powder's size distribution.
double insertion_rate_per_s(const model::Powder& powder, const model::Process& process);

class EntryTimes {
public:
    EntryTimes(const model::Case& c, double rate_per_s);
    // The entry of grain `index()`; next() moves to the following grain.
    double time_s() const { return time_s_; }
    int outlet() const { return outlet_; }
    std::int64_t index() const { return index_; }
    void next();

private:
    void schedule();
    model::InsertionTiming timing_;
    int outlets_;
    double rate_per_s_;
    RandomGenerator rng_;
    std::int64_t index_ = 0;
    double time_s_ = 0.0;
    int outlet_ = 0;
};

}  // namespace dedstream::inflow
