#pragma once
// The fast engine's free paths without gas: parabolas (motion::FlightLaw),
// one motion::FreeFlight per grain. One of the two implementations of the
// free-path interface the engine's event loop is written against (the other:
// drag_paths.hpp); see docs/theory/fast-engine.md#free-paths.
//
// Predictions here are exact: a touch is the pair's first overlap on the step
// grid, a path never needs renewing (its horizon is infinite), and pairs are
// compared in the falling frame, where the paths are lines.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "dedstream/core/vec3.hpp"
#include "dedstream/engines/engine.hpp"
#include "dedstream/engines/grid_time.hpp"
#include "dedstream/motion/box.hpp"
#include "dedstream/motion/flight_law.hpp"

namespace dedstream::motion {
class DragFlightLaw;
}

namespace dedstream::engines {

class BallisticPaths {
public:
    static constexpr bool under_drag = false;
    // A queued touch is the touch (no bound to check again).
    static constexpr bool exact_touches = true;
    // Paths are lines in the paths' frame: the cells keep each grain's line
    // beside it (frame_line), and the touch predictions reject on those copies.
    static constexpr bool lines_in_frame = true;

    BallisticPaths(const motion::FlightLaw& law, std::size_t grains, const motion::DomainBox& box)
        : law_(law), box_(box), flight_(grains) {}
    // For the time stepper's forces: none beyond gravity.
    std::shared_ptr<const motion::DragFlightLaw> drag_law() const { return nullptr; }

    // Grain i flies freely from the state (x, v) at t_anchor; it is present from t_now on.
    void start(std::size_t i, double t_anchor, const Vec3& x, const Vec3& v, double /*radius*/, double /*t_now*/,
               EngineWork& /*work*/) {
        flight_[i] = law_.start(t_anchor, x, v);
    }
    // The grain is gone or in contact: a parabola holds nothing to give back.
    void release(std::size_t /*i*/, double /*t*/) {}

    Vec3 position(std::size_t i, double t) const { return law_.position(flight_[i], t); }
    Vec3 velocity(std::size_t i, double t) const { return law_.velocity(flight_[i], t); }
    // Overlaps are compared in the falling frame, where paths are lines
    // (exactly as the touch predictions see them).
    Vec3 frame(const Vec3& x, double t) const { return law_.to_falling_frame(x, t); }
    Vec3 frame_position(std::size_t i, double t) const { return law_.falling_frame_position(flight_[i], t); }

    // How long after t_now the path leaves the run's box, or `box` (infinity if never).
    double time_to_exit(std::size_t i, double t_now) const { return law_.time_to_exit(flight_[i], t_now, box_); }
    double time_to_leave(std::size_t i, double t_now, const motion::DomainBox& box) const {
        return law_.time_to_exit(flight_[i], t_now, box);
    }
    motion::CellExit leave_cell(std::size_t i, double t_now, const Vec3& lo, const Vec3& edge,
                                const Vec3& drift) const {
        return law_.leave_cell(flight_[i], t_now, lo, edge, drift);
    }

    // A parabola is known for ever: no renewal, one generation.
    double horizon_s(std::size_t /*i*/) const { return std::numeric_limits<double>::infinity(); }
    std::uint32_t generation(std::size_t /*i*/) const { return 0; }

    // The step at which grains i and j first overlap (the first step after
    // the exact touch, at once if they overlap now), if before either
    // leaves the box at its exit step (exit_step, by grain).
    std::optional<std::int64_t> touch_step(std::size_t i, std::size_t j, double t_now, std::int64_t first_step,
                                           double reach, const std::vector<std::int64_t>& exit_step, double dt,
                                           EngineWork& /*work*/) const {
        const double s = law_.touch_after(flight_[i], flight_[j], t_now, reach);
        if (s < 0.0) return std::nullopt;
        const std::int64_t k = s == 0.0 ? first_step : std::max(first_step, first_step_after(t_now + s, dt));
        if (k >= std::min(exit_step[i], exit_step[j])) return std::nullopt;
        return k;
    }
    // touch_step's reject against both grains of a pair of the cells' lines
    // (copies of their flights): bit l set when lane l may touch grain i.
    unsigned touch_candidates(std::size_t i, double radius_i, const motion::FlightPair& p, double t_now) const {
        return motion::FlightLaw::touch_candidates(flight_[i], radius_i, p, t_now);
    }
    const motion::FreeFlight& frame_line(std::size_t i) const { return flight_[i]; }

    // The leapfrog's half-step velocity on joining the stepper at t, and
    // the velocity at t of a grain leaving it with half-step velocity vh.
    Vec3 half_step_velocity(std::size_t i, double t, double dt) const {
        return law_.half_step_velocity(flight_[i], t, dt);
    }
    Vec3 velocity_from_half_step(const Vec3& /*x*/, const Vec3& vh, double /*radius*/, double dt) const {
        return law_.velocity_from_half_step(vh, dt);
    }

private:
    motion::FlightLaw law_;
    motion::DomainBox box_;
    std::vector<motion::FreeFlight> flight_;
};

}  // namespace dedstream::engines
