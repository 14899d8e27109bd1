#pragma once
// One interface for every way of advancing the model in time. An engine takes
// a validated Case, reports events to an observer, and returns run statistics.
#include <cstdint>
#include <memory>
#include <string>

#include "dedstream/inflow/grain_supply.hpp"
#include "dedstream/inflow/resolved_stream.hpp"
#include "dedstream/model/case.hpp"
#include "dedstream/observe/events.hpp"

namespace dedstream::engines {

// What the fast engine did, counted as it runs (the reference engine leaves
// these zero): what bench/gas_cost --work reports per grain, so that the
// cost of a case can be explained, not only timed. Counting changes no result.
struct EngineWork {
    std::int64_t events[6] = {};  // taken off the queue, by EventKind (insert, exit, touch, step, cross, renew)
    std::int64_t crossings_lateral = 0, crossings_axial = 0;  // cell walls crossed (x or y; z)
    std::int64_t pair_predictions = 0;                        // touch predictions for a pair of free grains
    std::int64_t pairs_apart_by_tubes = 0;                    // under drag: of those, settled by the paths' tubes alone
    std::int64_t touch_bounds = 0;                            // under drag: lower bounds taken from the held pieces
    std::int64_t path_plans = 0;     // under drag: free paths started (entries and contact ends)
    std::int64_t path_renewals = 0;  // under drag: held pieces renewed at their horizon
    std::int64_t pieces = 0;         // under drag: pieces the engine integrated
};

struct RunStats {
    double timestep_s = 0.0;
    double simulated_s = 0.0;
    std::int64_t steps = 0;
    std::int64_t grain_steps = 0;  // sum over steps of grains in flight
    std::int64_t grains_inserted = 0;
    std::int64_t grains_left = 0;
    std::int64_t insertion_redraws = 0;  // positions redrawn because a real grain was in the way
    std::int64_t neighbour_rebuilds = 0;
    std::int64_t events = 0;  // events processed (event-driven engines)
    EngineWork work;
};

// Receives progress from long runs; called from the engine's thread.
class ProgressSink {
public:
    virtual ~ProgressSink() = default;
    // fraction: grains that have left the domain over all grains.
    virtual void update(double fraction, double simulated_s) = 0;
};

class Engine {
public:
    virtual ~Engine() = default;
    virtual std::string name() const = 0;
    // Runs the case with grains from `supply` (normally the case's own
    // inflow), reading the case's derived quantities from `stream` (resolved
    // once by run_case, for the engine and the observers alike).
    virtual RunStats run(const model::Case& c, const inflow::ResolvedStream& stream, inflow::GrainSupply& supply,
                         observe::Observer& observer, ProgressSink* progress) = 0;
    RunStats run(const model::Case& c, inflow::GrainSupply& supply, observe::Observer& observer,
                 ProgressSink* progress) {
        return run(c, inflow::ResolvedStream(c), supply, observer, progress);
    }
    RunStats run(const model::Case& c, observe::Observer& observer, ProgressSink* progress) {
        const inflow::ResolvedStream stream(c);
        inflow::SourceSupply supply(c, stream);
        return run(c, stream, supply, observer, progress);
    }
};

std::unique_ptr<Engine> make_engine(model::EngineKind kind);

}  // namespace dedstream::engines
