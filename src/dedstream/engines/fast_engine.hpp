#pragma once
// The fast engine: exact free flight between contacts, time stepping only
// where grains touch.
//
// Free grains fly on exact parabolas (straight lines in the falling frame,
// see free_flight.hpp). Their touches are predicted exactly and kept in an
// event queue with cell-crossing, entry and exit events (event-driven
// dynamics as in DynamO). A predicted touch is resolved on the reference
// step grid t_k = k dt: the grains join a TimeStepper (the reference engine's
// own stepper and contact law) at the first step at which they overlap, every
// free grain that overlaps a stepped grain joins too (so three-grain and
// longer contacts are resolved together), and a grain leaves the stepper, back
// to free flight, at the first step at which it has no contact. On the grid
// free flight and the leapfrog coincide, so every contact is resolved exactly
// as the reference engine resolves it; only the steps where nothing touches
// are skipped.
#include "dedstream/engines/engine.hpp"

namespace dedstream::engines {

class FastEngine final : public Engine {
public:
    std::string name() const override { return "fast"; }
    using Engine::run;
    RunStats run(const model::Case& c, inflow::GrainSupply& supply, observe::Observer& observer,
                 ProgressSink* progress) override;
};

}  // namespace dedstream::engines
