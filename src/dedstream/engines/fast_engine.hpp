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
//
// The free grains are filed in cells that drift with the streams (see
// DriftingGrid); cell shape and drift change only the cost, never the
// result, which the tests check by running with deliberately poor choices.
#include <optional>

#include "dedstream/core/vec3.hpp"
#include "dedstream/engines/engine.hpp"

namespace dedstream::engines {

struct FastEngineTuning {
    // Cell edges in grain diameters, across the nozzle axis (x, y) and along
    // it (z). Each must be at least 1 (a cell edge no shorter than the contact
    // distance). Unset: chosen for the stream (ballistic_cell_edges_diameters;
    // with drag, lateral_edge_diameters_with_drag and 2 along the axis).
    std::optional<double> lateral_edge_diameters;
    std::optional<double> axial_edge_diameters;
    // With gas drag a free path is renewed every few pieces, and each renewal
    // predicts the grain's touches with every grain in the 27 cells around it
    // again: narrower cells (bench/gas_cost, densest point, jets: 8 x 8 x 2
    // 1.06x fewer instructions than 16 x 16 x 2; 6 x 6 x 3, 8 x 8 x 3 and
    // 12 x 12 x 2 between).
    double lateral_edge_diameters_with_drag = 8.0;
    // The cells' velocity through the lab; unset: the streams' common
    // velocity at the outlets (its axial part).
    std::optional<Vec3> drift_m_s;
};

// The cells' edges in grain diameters (x, y across the axis, z along it) for
// free paths without drag, from the stream's line density: the grains per
// grain diameter of stream length, all outlets together (N_dot d / v, d the
// largest grain's diameter, v the grains' typical speed). Among cells that
// move with the stream grains move mostly sideways, so cells that span the
// whole cross-section cross least: columns (infinite edges across the axis),
// 4 diameters thick from 30 grains a diameter on, 6 below. Measured with
// bench/densest_point (docs/notes/2026-12-25-columns.md): 10^4 grains take
// 31-51 % less time than in the cells chosen before (16 x 16 x 2 from 30 on,
// 48 x 48 x 4 below) at every stream from 2.5 to 46 grains a diameter (the
// densest point 32 %), a grain in a contact watching its free neighbours
// (FastRun::Watch) rather than looking them up in the cells every step.
Vec3 ballistic_cell_edges_diameters(double grains_per_diameter);
// N_dot d / v, the argument above.
double stream_grains_per_diameter(double insertion_rate_per_s, double largest_diameter_m, double typical_speed_m_s);

class FastEngine final : public Engine {
public:
    explicit FastEngine(FastEngineTuning tuning = {});
    std::string name() const override { return "fast"; }
    // Memory held for every grain of the supply, in flight or not (the
    // per-grain arrays), for the cost estimate.
    static std::size_t bytes_per_grain();
    using Engine::run;
    RunStats run(const model::Case& c, const inflow::ResolvedStream& stream, inflow::GrainSupply& supply,
                 observe::Observer& observer, ProgressSink* progress) override;

private:
    FastEngineTuning tuning_;
};

}  // namespace dedstream::engines
