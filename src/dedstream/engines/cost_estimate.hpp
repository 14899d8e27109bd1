#pragma once
// What a run will cost before it starts, and whether it can run at all.
//
// Valid keys can still combine into a run that cannot work or never ends:
// 200 grains at 1e-7 g/min take 1.4e4 s to enter (the fast engine's falling
// frame then loses the precision its cells need), 10^8 grains need more
// memory than a small machine has, f = 0.001 with the reference engine steps
// for years. Front ends (run, sweep, reproduce) estimate every run from the
// case alone and refuse these with the estimate, before any work is done.
//
// The time per event and per grain-step is measured by bench/engine_compare
// on the project's 2-core machine; the estimate is an order of magnitude, not
// a promise. The work is estimated from the case: the number of contacts
// from the streams crossing each other, the steps of each from the contact
// law's duration (tests compare both with counted runs).
#include <cstdint>
#include <string>

#include "dedstream/model/case.hpp"

namespace dedstream::engines {

// What the grain supply will deliver.
struct RunDemand {
    std::int64_t grains = 0;
    double last_entry_s = 0.0;  // the last grain's entry time
    std::string origin;         // for messages: the keys or the file it comes from
    bool listed = false;        // a table read into memory (an inflow.csv), not the case's own inflow
};

// The case's own inflow: G grains at N_dot = m_dot / (rho 4/3 pi r^3).
RunDemand demand_of_case(const model::Case& c);

struct CostEstimate {
    double timestep_s = 0.0;
    double crossing_s = 0.0;  // the slowest undeflected flight through the box
    double end_s = 0.0;       // last entry + crossing: the simulated time
    double grid_steps = 0.0;  // end_s / dt: the step grid's largest index
    double grains_in_flight = 0.0;
    double contacts = 0.0;           // from the jets crossing near the focus (cost_estimate.cpp)
    double events = 0.0;             // fast engine
    double grain_steps = 0.0;        // reference engine: every grain, every step; fast: inside contacts
    double density_samples = 0.0;    // observe.outputs "density": at most every grain in flight at every sampling time
    double bytes = 0.0;              // peak memory
    double seconds = 0.0;            // wall time on one core of the project's machine
    double precision_limit_s = 0.0;  // fast engine: the longest simulated time it resolves
};

CostEstimate estimate_cost(const model::Case& c, const RunDemand& d, bool keep_contacts);

struct MachineLimits {
    double memory_bytes = 0.0;           // what a run may use
    double max_seconds = 7.0 * 86400.0;  // longer estimates are refused
};
// 80 % of this machine's physical memory, a week.
MachineLimits this_machine();

// Throws InputError, naming the keys, the estimate and what is allowed, if
// the run cannot fit the machine, would run for longer than the limit, or
// goes beyond what the step grid or the fast engine's falling frame resolve.
void require_feasible(const model::Case& c, const RunDemand& d, const CostEstimate& e, const MachineLimits& m);

// "~45 min, 14.1 GB" for progress lines.
std::string describe(const CostEstimate& e);

}  // namespace dedstream::engines
