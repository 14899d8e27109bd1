#include "dedstream/engines/drag_paths.hpp"

#include <cmath>
#include <limits>

namespace dedstream::engines {

void DragPaths::start(std::size_t i, double t_anchor, const Vec3& x, const Vec3& v, double radius, double t_now,
                      EngineWork& work) {
    motion::DragPiece first = law_->first_piece(t_anchor, x, v, radius);
    while (first.t1() < t_now) {
        if (sink_) sink_->on_drag_piece(static_cast<std::int64_t>(i), first, t_now - back_s_);
        first = law_->next_piece(first);
    }
    path_[i].plan(*law_, first, t_now, box_, path_pieces, &pool_);
    ++work.path_plans;
    work.pieces += static_cast<std::int64_t>(first.index) + static_cast<std::int64_t>(path_[i].size());
}

void DragPaths::renew(std::size_t i, EngineWork& work) {
    if (sink_) hand_over(i, path_[i].size() - 1, path_[i].horizon_s());  // all but the last, which is kept
    path_[i].extend(*law_, box_, path_pieces);
    ++work.path_renewals;
    work.pieces += static_cast<std::int64_t>(path_[i].size()) - 1;  // the first is the one kept
}

void DragPaths::hand_over(std::size_t i, std::size_t n, double t) const {
    const motion::DragPath& path = path_[i];
    for (std::size_t k = 0; k < n; ++k) sink_->on_drag_piece(static_cast<std::int64_t>(i), path.piece(k), t - back_s_);
}

// The first time after t_now that the held pieces leave `box` (infinity if
// they do not before the path's horizon).
double DragPaths::time_to_leave(std::size_t i, double t_now, const motion::DomainBox& box) const {
    const motion::DragPath& path = path_[i];
    for (std::size_t k = path.index_at(t_now); k < path.size(); ++k) {
        const double tau = law_->time_to_exit(path.piece(k), t_now, box);
        if (tau < std::numeric_limits<double>::infinity()) return tau;
    }
    return std::numeric_limits<double>::infinity();
}

// The next cell crossing along the held pieces (none beyond the horizon: the extension looks again).
motion::CellExit DragPaths::leave_cell(std::size_t i, double t_now, const Vec3& lo, const Vec3& edge,
                                       const Vec3& drift) const {
    const motion::DragPath& path = path_[i];
    for (std::size_t k = path.index_at(t_now); k < path.size(); ++k) {
        const motion::CellExit out = law_->leave_cell(path.piece(k), t_now, lo, edge, drift);
        if (out.axis >= 0) return out;
    }
    return {};
}

// Under drag a prediction is a lower bound s (no touch before t + s), to be
// checked at the first step at or after t + s: the pair overlaps there (the
// touch) or it does not, and the bound is taken again from that step. The
// paths are held up to their horizons, so these checks are made here, along
// them, rather than each queued as an event (most find the pair apart): only
// the step of the first overlap is returned, or, after max_inline_checks
// bounds (a pair that grazes for long), a check as before (the engine's
// on_touch). A bound beyond `until` (the pair's nearer horizon or exit:
// a pair that drifts apart slowly can get one of 1e9 s) is no touch.
std::optional<std::int64_t> DragPaths::follow_bounds(std::size_t i, std::size_t j, double t_now,
                                                     std::int64_t first_step, double reach, std::int64_t k_exit,
                                                     double until, double dt, EngineWork& work) const {
    double t = t_now;
    std::int64_t k_from = first_step;
    for (int checks = 0;; ++checks) {
        ++work.touch_bounds;
        const double s = touch_lower_bound(i, j, t, reach, until);
        if (!(t + s < until)) return std::nullopt;
        const std::int64_t k = s == 0.0 ? k_from : std::max(k_from, first_step_at_or_after(t + s, dt));
        if (k >= k_exit) return std::nullopt;
        if (checks == max_inline_checks || overlap_at(i, j, step_time(k, dt), reach)) return k;
        t = step_time(k, dt);
        k_from = k + 1;
    }
}

// A time before which grains i and j cannot touch, from their held pieces:
// each path departs from its tangent parabola at t (acceleration: the centre
// c of the box its x'' keeps to from now to its horizon) by at most
// |half extent| s^2 / 2, so the pair's separation departs from the line
// d + w s by at most A s^2 / 2, A = |c_j - c_i| + |h_i + h_j|.
// Bounds beyond `until` (the pair's nearer horizon or exit) are not needed
// exactly: most pairs are done with the first, cheapest one.
double DragPaths::touch_lower_bound(std::size_t i, std::size_t j, double t, double reach, double until) const {
    const motion::DragPath& pi = path_[i];
    const motion::DragPath& pj = path_[j];
    const std::size_t ki = pi.index_at(t), kj = pj.index_at(t);
    const Vec3 d = law_->position(pj.piece(kj), t) - law_->position(pi.piece(ki), t);
    const Vec3 w = law_->velocity(pj.piece(kj), t) - law_->velocity(pi.piece(ki), t);
    reach *= 1.0 + 1e-9;  // the polynomials' round-off (~1e-18 m) is far inside this
    // Over the rest of the held paths, and (tighter, as the gas changes
    // little over a few pieces) over the near pieces only: both are bounds,
    // the later one holds.
    const double far = earliest_touch_under_drag(d, w, reach, pi.ahead(ki), pj.ahead(kj));
    if (!(t + far < until)) return far;
    const double near_end = std::min(pi.near_end_s(ki), pj.near_end_s(kj)) - t;
    const double near = earliest_touch_under_drag(d, w, reach, pi.near(ki), pj.near(kj));
    double bound = std::max(far, std::min(near, near_end));
    // And (tighter) from the hull of the pair's relative acceleration over
    // the stretches both paths' pieces cover from t on, gathered over 1, 2,
    // 4, ... of them: the curving two neighbours share (the same gas, nearly
    // the same velocity) cancels there. Each is a bound up to its stretch's end.
    static const motion::AccelerationBox zero{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    motion::AccelerationBox relative;
    std::size_t pa = ki, qa = kj;
    double from = t;
    for (int stretches = 1, level = 1; stretches <= max_relative_stretches; ++stretches) {
        const double to = std::min(pi.piece(pa).t1(), pj.piece(qa).t1());
        if (!(to > from)) break;
        relative.include(law_->relative_acceleration_box(pi.piece(pa), pj.piece(qa), from, to));
        if (stretches == level) {
            const double s = earliest_touch_under_drag(d, w, reach, zero, relative);
            bound = std::max(bound, std::min(s, to - t));
            if (s < to - t || !(t + bound < until)) break;  // a longer stretch only widens the box
            level *= 2;
        }
        if (pi.piece(pa).t1() == to && ++pa == pi.size()) break;
        if (pj.piece(qa).t1() == to && ++qa == pj.size()) break;
        from = to;
    }
    return bound;
}

// No touch before this. |d + w s| is convex in s, so it stays above its
// tangent |d| + rho s (rho = d.w / |d|, the rate the gap opens at now), and
// the curving takes at most A s^2 / 2 off it: no touch before
// gap + rho s - A s^2 / 2 reaches 0. (A receding pair, rho > 0, is safe for
// about 2 rho / A: most pairs, for longer than their flight.) Nor before
// the line's closest approach minus the curving can close the gap.
double DragPaths::earliest_touch_under_drag(const Vec3& d, const Vec3& w, double reach,
                                            const motion::AccelerationBox& ai, const motion::AccelerationBox& aj) {
    const double A = norm(aj.centre() - ai.centre()) + norm(ai.half_extent() + aj.half_extent());
    const double dist = norm(d), gap = dist - reach;
    if (!(gap > 0.0)) return 0.0;
    const double rho = dot(d, w) / dist, root = std::sqrt(rho * rho + 2.0 * A * gap);
    double s = rho > 0.0 ? (rho + root) / A : 2.0 * gap / (root - rho);  // without cancellation
    const double w2 = norm2(w);
    const double t_min = w2 > 0.0 ? std::max(-dot(d, w) / w2, 0.0) : 0.0;
    const double closest = norm(d + w * t_min);
    if (closest > reach) s = std::max(s, std::sqrt(2.0 * (closest - reach) / A));
    return s;
}

}  // namespace dedstream::engines
