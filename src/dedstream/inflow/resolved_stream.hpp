#pragma once
// The case's derived quantities, resolved once (docs/theory/index.md#the-resolved-stream).
//
// A run needs the same few quantities derived from its case in many places:
// the carrier gas's speed at the outlets, the grains' launch speeds, the
// outlets' frames, the insertion rate, the steady-state window's flight time
// T_f and the gas's drag flight law. run_case resolves them here once, from
// the validated case, and hands this object to the inflow, the engine, the
// observers and the report, which read it instead of deriving each again
// from the raw case. Each formula still has one home (speed.cpp,
// nozzle_geometry.cpp, entry_times.cpp, steady_state.cpp, gas/); this is
// where a run calls them.
#include <memory>
#include <vector>

#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/inflow/speed.hpp"
#include "dedstream/model/case.hpp"
#include "dedstream/motion/flight_law.hpp"

namespace dedstream::motion {
class DragFlightLaw;
}

namespace dedstream::inflow {

struct ResolvedStream {
    explicit ResolvedStream(const model::Case& c);

    LaunchSpeeds speeds;                // v_g, each size's launch speed, the typical and slowest
    std::vector<OutletFrame> outlets;   // outlet_frames: the discs (an annular gap's one frame)
    double insertion_rate_per_s = 0.0;  // N_dot
    double spawn_height_m = 0.0;        // the highest spawn point above z = 0
    double flight_time_s = 0.0;         // T_f of the steady-state window
    motion::FlightLaw law;              // free flight between contacts
    // The gas's drag flight law, null without gas (gas.model = "none"): one
    // flow, shared by the engine and every observer that walks a path.
    std::shared_ptr<const motion::DragFlightLaw> drag;
};

}  // namespace dedstream::inflow
