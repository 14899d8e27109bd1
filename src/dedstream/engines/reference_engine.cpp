#include "dedstream/engines/reference_engine.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/engines/domain_box.hpp"
#include "dedstream/engines/grid_time.hpp"
#include "dedstream/engines/time_stepper.hpp"
#include "dedstream/gas/gas_model.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/motion/flight_law.hpp"

namespace dedstream::engines {

namespace {

// Places a grain that entered at time g.time_s into the stepper at its current
// step: carried ballistically from the disc to t_k, with the half-step velocity
// that makes the subsequent leapfrog drift the exact parabola.
void insert_grain(TimeStepper& stepper, const motion::FlightLaw& law, inflow::GrainSupply& source,
                  inflow::InflowGrain& g, observe::Observer& obs, RunStats& stats) {
    const double dt = stepper.timestep_s();
    const double tau = stepper.time_s() - g.time_s;
    Vec3 p = law.advance_position(g.position, g.velocity, tau);
    while (stepper.overlaps_any(p, g.radius_m)) {
        // A real grain (deflected back towards the outlet) is in the way.
        if (!source.redraw_position(g))
            throw std::runtime_error(
                "grain " + std::to_string(g.id) +
                " cannot enter: its place on the outlet is taken by a grain in flight and no other place can be drawn");
        ++stats.insertion_redraws;
        p = law.advance_position(g.position, g.velocity, tau);
    }
    stepper.add_grain(g.id, p, law.advance_velocity(g.velocity, tau - 0.5 * dt), g.radius_m);
    obs.on_grain_inserted(g.id, g.time_s, g.position, g.velocity, g.radius_m);
    obs.on_free_flight(g.id, g.time_s, g.position, g.velocity);
    ++stats.grains_inserted;
}

// Grains whose contacts all ended fly freely again from this grid point; the
// state reported is the one the fast engine starts its parabola from.
void report_free_flights(const TimeStepper& stepper, const motion::FlightLaw& law, const motion::DragFlightLaw* drag,
                         observe::Observer& obs) {
    for (const std::int64_t grain : stepper.released_in_last_step()) {
        const auto slot = stepper.slot_of_grain(grain);
        if (!slot) continue;  // left the box in the same step
        const GrainStore& g = stepper.grains();
        const Vec3 x = g.position(*slot), vh = g.velocity(*slot);
        // With drag, half a step of drag too (the fast engine's release, exactly).
        const Vec3 v = drag ? vh + drag->acceleration(x, vh, g.radius[*slot]) * (0.5 * stepper.timestep_s())
                            : law.velocity_from_half_step(vh, stepper.timestep_s());
        obs.on_free_flight(grain, stepper.time_s(), x, v);
    }
}

}  // namespace

RunStats ReferenceEngine::run(const model::Case& c, const inflow::ResolvedStream& stream, inflow::GrainSupply& source,
                              observe::Observer& observer, ProgressSink* progress) {
    RunStats stats;
    const motion::FlightLaw& law = stream.law;
    const std::shared_ptr<const motion::DragFlightLaw>& drag = stream.drag;
    const StepperConfig config = stepper_config(c, drag);
    stats.timestep_s = config.timestep_s;
    TimeStepper stepper(config, observer);
    const DomainBox box = domain_box_of(c);
    std::optional<inflow::InflowGrain> pending = source.next();
    std::vector<std::size_t> scratch;
    const auto total = static_cast<double>(source.total());

    while (true) {
        // Grains due in (t_{k-1}, t_k] enter now.
        while (pending && pending->time_s <= stepper.time_s()) {
            insert_grain(stepper, law, source, *pending, observer, stats);
            pending = source.next();
        }
        if (stepper.grains_in_flight() == 0) {
            if (!pending) break;
            // Nothing in flight: jump straight to the step of the next entry.
            stepper.skip_to_step(first_step_at_or_after(pending->time_s, config.timestep_s));
            continue;
        }
        stats.grain_steps += static_cast<std::int64_t>(stepper.grains_in_flight());
        stepper.step();
        ++stats.steps;
        stats.grains_left += remove_escaped_grains(stepper, box, observer, scratch);
        stats.grains_left += static_cast<std::int64_t>(stepper.landed_in_last_step().size());  // the work piece
        report_free_flights(stepper, law, drag.get(), observer);
        if (progress && (stats.steps & 4095) == 0)
            progress->update(static_cast<double>(stats.grains_left) / total, stepper.time_s());
    }
    stats.simulated_s = stepper.time_s();
    stats.neighbour_rebuilds = stepper.neighbour_rebuilds();
    if (progress) progress->update(1.0, stats.simulated_s);
    return stats;
}

}  // namespace dedstream::engines
