#pragma once
// The fast engine's free paths under gas drag: each free grain's path
// integrated ahead as held pieces (motion::DragPath), renewed at its horizon,
// their memory pooled. One of the two implementations of the free-path
// interface the engine's event loop is written against (the other:
// ballistic_paths.hpp); see docs/theory/fast-engine.md#free-paths.
//
// A predicted touch is a lower bound here, checked along the held pieces
// (touch_step): a touch queued past max_inline_checks bounds is a check the
// engine makes again (exact_touches is false). Pairs are compared in the lab.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "dedstream/core/vec3.hpp"
#include "dedstream/engines/engine.hpp"
#include "dedstream/engines/grid_time.hpp"
#include "dedstream/motion/box.hpp"
#include "dedstream/motion/drag_flight.hpp"

namespace dedstream::engines {

class DragPaths {
public:
    static constexpr bool under_drag = true;
    // A queued touch may be a bound still to check (see touch_step).
    static constexpr bool exact_touches = false;
    // Paths are pieces, not lines: the cells hold ids only.
    static constexpr bool lines_in_frame = false;

    DragPaths(std::shared_ptr<const motion::DragFlightLaw> law, std::size_t grains, const motion::DomainBox& box)
        : law_(std::move(law)), box_(box), path_(grains) {}
    const std::shared_ptr<const motion::DragFlightLaw>& drag_law() const { return law_; }

    // Each path's pieces go to `sink` (Observer::on_drag_piece, grain i) as
    // they are done with: those start() skips, those renew() drops, those
    // held at release(). The work plane's crossings are found on them, not on
    // a second integration. A flight ends at most `back_s` before the time
    // its pieces are handed over at (a contact found at a step began up to a
    // step before it).
    void report_pieces_to(observe::Observer* sink, double back_s) {
        sink_ = sink;
        back_s_ = back_s;
    }
    // Grain i flies freely from the state (x, v) at t_anchor; it is present
    // from t_now on: its pieces from the one covering t_now are planned.
    void start(std::size_t i, double t_anchor, const Vec3& x, const Vec3& v, double radius, double t_now,
               EngineWork& work);
    // At its horizon: the path is integrated further.
    void renew(std::size_t i, EngineWork& work);
    // The grain is gone or in contact at t (a new path is planned when it flies freely again).
    void release(std::size_t i, double t) {
        if (sink_) hand_over(i, path_[i].size(), t);
        path_[i].release(&pool_);
    }

    Vec3 position(std::size_t i, double t) const { return law_->position(path_[i].piece_at(t), t); }
    Vec3 velocity(std::size_t i, double t) const { return law_->velocity(path_[i].piece_at(t), t); }
    // Overlaps are compared in the lab: the paths are curves in every frame.
    Vec3 frame(const Vec3& x, double /*t*/) const { return x; }
    Vec3 frame_position(std::size_t i, double t) const { return position(i, t); }

    // How long after t_now the path leaves the run's box, or `box`: only
    // within the held pieces (infinity beyond: the renewal looks again).
    double time_to_exit(std::size_t i, double t_now) const { return std::max(path_[i].exit_time_s() - t_now, 0.0); }
    double time_to_leave(std::size_t i, double t_now, const motion::DomainBox& box) const;
    motion::CellExit leave_cell(std::size_t i, double t_now, const Vec3& lo, const Vec3& edge, const Vec3& drift) const;

    // The end of the held pieces (infinity once the exit is among them), and
    // the count of plans and extensions an event predicted on them carries.
    double horizon_s(std::size_t i) const { return path_[i].horizon_s(); }
    std::uint32_t generation(std::size_t i) const { return path_[i].generation(); }

    // The step at which grains i and j are to be looked at next, if before
    // either leaves the box at its exit step (exit_step, by grain): their first overlap along the
    // held pieces, or (a pair that grazes for long) a step to check again.
    std::optional<std::int64_t> touch_step(std::size_t i, std::size_t j, double t_now, std::int64_t first_step,
                                           double reach, const std::vector<std::int64_t>& exit_step, double dt,
                                           EngineWork& work) const;

    // The leapfrog's half-step velocity on joining the stepper at t, and
    // the velocity at t of a grain leaving it with half-step velocity vh.
    Vec3 half_step_velocity(std::size_t i, double t, double dt) const { return velocity(i, t - 0.5 * dt); }
    Vec3 velocity_from_half_step(const Vec3& x, const Vec3& vh, double radius, double dt) const {
        return vh + law_->acceleration(x, vh, radius) * (0.5 * dt);
    }

    // Pieces a free path under drag is integrated ahead by (a flight across
    // the default domain takes 25-100 of up to 0.1 ms): memory per grain in
    // flight (~2.6 kB) and looser bounds (the tubes' error grows as the square
    // of the time ahead) against extensions, each of which predicts the
    // grain's touches again. bench/gas_cost at the densest point with the
    // jets, instructions (callgrind): 8 pieces 1.17x fewer than 16, 1.4x fewer
    // than 24; 6 as 8, 4 1.07x more.
    static constexpr std::size_t path_pieces = 8;
    // Lower bounds of a pair's touch followed along the held paths before one is queued as a check.
    static constexpr int max_inline_checks = 16;
    // Stretches of the two paths' pieces the relative-acceleration bound gathers (at most).
    static constexpr int max_relative_stretches = 4;

private:
    // Pieces [0, n) of grain i's held path to the sink, the flight ending at or after t - back_s_.
    void hand_over(std::size_t i, std::size_t n, double t) const;
    std::optional<std::int64_t> follow_bounds(std::size_t i, std::size_t j, double t_now, std::int64_t first_step,
                                              double reach, std::int64_t k_exit, double until, double dt,
                                              EngineWork& work) const;
    bool tubes_apart_until(std::size_t i, std::size_t j, double t, double reach, double until) const;
    double touch_lower_bound(std::size_t i, std::size_t j, double t, double reach, double until) const;
    static double earliest_touch_under_drag(const Vec3& d, const Vec3& w, double reach,
                                            const motion::AccelerationBox& ai, const motion::AccelerationBox& aj);
    bool overlap_at(std::size_t i, std::size_t j, double t, double reach) const {
        const Vec3 d = position(j, t) - position(i, t);
        return norm2(d) < reach * reach;
    }

    std::shared_ptr<const motion::DragFlightLaw> law_;
    motion::DomainBox box_;
    std::vector<motion::DragPath> path_;  // each free grain's path, integrated ahead
    motion::DragPath::Pool pool_;         // the memory of paths of grains gone or in contact
    observe::Observer* sink_ = nullptr;   // who wants the pieces (none: nobody)
    double back_s_ = 0.0;
};

// Whether grains i and j stay apart from t until `until` by their paths'
// tubes alone (DragPath::Tube): no piece is looked up, so most pairs (those
// receding or far) cost a few multiplications, as without gas. The tubes
// give the separation as a parabola d + w s + a s^2 / 2 in s = time since t,
// off the true one by at most e0 + e1 s + H s^2 / 2; |d + w s| stays above
// |d| + rho s (convexity), so the pair is apart while
// f(s) = |d| - reach - e0 + (rho - e1) s - (|a| + H) s^2 / 2 > 0,
// and f, concave, is least at an end of [0, until - t]. Inline: most pair
// predictions end here.
inline bool DragPaths::tubes_apart_until(std::size_t i, std::size_t j, double t, double reach, double until) const {
    const motion::DragPath::Tube& a = path_[i].tube();
    const motion::DragPath::Tube& b = path_[j].tube();
    const double ta = t - a.t_ref, tb = t - b.t_ref;
    const Vec3 d = (b.x + b.v * tb + b.c * (0.5 * tb * tb)) - (a.x + a.v * ta + a.c * (0.5 * ta * ta));
    const Vec3 w = (b.v + b.c * tb) - (a.v + a.c * ta);
    const double e0 = 0.5 * (a.half * ta * ta + b.half * tb * tb), e1 = a.half * ta + b.half * tb;
    const double curve = norm(b.c - a.c) + a.half + b.half;
    const double dist = norm(d), S = until - t;
    const double f0 = dist - reach * (1.0 + 1e-9) - e0;  // the reach's margin as touch_lower_bound's
    if (!(f0 > 0.0)) return false;
    const double rho = dot(d, w) / dist;
    return f0 + (rho - e1) * S - 0.5 * curve * S * S > 0.0;
}

// Most pairs (receding or far) are settled by the tubes, inline; the
// others follow the lower bounds along the held pieces (follow_bounds). A
// bound beyond the pair's nearer horizon is not followed (the renewal
// predicts again), nor one beyond either exit.
inline std::optional<std::int64_t> DragPaths::touch_step(std::size_t i, std::size_t j, double t_now,
                                                         std::int64_t first_step, double reach,
                                                         const std::vector<std::int64_t>& exit_step, double dt,
                                                         EngineWork& work) const {
    const std::int64_t k_exit = std::min(exit_step[i], exit_step[j]);
    const double until = std::min(
        {path_[i].horizon_s(), path_[j].horizon_s(), step_time(exit_step[i], dt), step_time(exit_step[j], dt)});
    if (!(t_now < until) || tubes_apart_until(i, j, t_now, reach, until)) {  // most pairs
        ++work.pairs_apart_by_tubes;
        return std::nullopt;
    }
    return follow_bounds(i, j, t_now, first_step, reach, k_exit, until, dt, work);
}

}  // namespace dedstream::engines
