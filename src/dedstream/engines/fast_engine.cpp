#include "dedstream/engines/fast_engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/engines/domain_box.hpp"
#include "dedstream/engines/drifting_grid.hpp"
#include "dedstream/engines/event_queue.hpp"
#include "dedstream/engines/grid_time.hpp"
#include "dedstream/engines/time_stepper.hpp"
#include "dedstream/gas/gas_model.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/inflow/resolved_stream.hpp"
#include "dedstream/model/size_distribution.hpp"
#include "dedstream/motion/flight_law.hpp"

namespace dedstream::engines {

namespace {

enum class GrainState : std::uint8_t { pending, free, stepped, gone };

// A generous estimate of the grains in flight at once, to size the hash table.
std::size_t expected_in_flight(const model::Case& c, const inflow::ResolvedStream& stream) {
    const double speed = stream.speeds.slowest_m_s();
    const double crossing = c.domain.depth_m / std::max(speed * std::cos(c.nozzle.inclination_rad), 1e-3);
    const double rate = stream.insertion_rate_per_s;
    return static_cast<std::size_t>(std::min<double>(static_cast<double>(c.powder.grains), 2.0 * rate * crossing)) + 1;
}

[[noreturn]] [[gnu::cold]] [[gnu::noinline]] void lost_track_of(std::int64_t grain) {
    throw std::logic_error("fast engine: grain " + std::to_string(grain) + " has left its cell unnoticed");
}

// The velocity the cells move at through the lab: the streams' common
// velocity at the outlets, their axial part (the outlets' lateral parts
// cancel). Any value is correct; this one makes grains cross few walls.
Vec3 stream_drift(const model::Case& c, const inflow::ResolvedStream& stream) {
    return Vec3{0.0, 0.0, stream.speeds.typical_m_s() * std::cos(c.nozzle.inclination_rad)};
}

Vec3 cell_edges_in_diameters(const FastEngineTuning& t, bool drag) {
    const double lateral = drag ? t.lateral_edge_diameters_with_drag : t.lateral_edge_diameters;
    return {lateral, lateral, t.axial_edge_diameters};
}

class FastRun {
public:
    FastRun(const model::Case& c, const inflow::ResolvedStream& stream, const FastEngineTuning& tuning,
            inflow::GrainSupply& supply, observe::Observer& observer, ProgressSink* progress)
        : case_(c),
          observer_(observer),
          progress_(progress),
          law_(stream.law),
          drag_(stream.drag),
          config_(stepper_config(c, drag_)),
          dt_(config_.timestep_s),
          box_(domain_box_of(c)),
          source_(supply),
          stepper_(config_, observer),
          grid_(cell_edges_in_diameters(tuning, drag_ != nullptr) *
                    (2.0 * model::SizeDistribution::of(c.powder).max_radius_m()),
                tuning.drift_m_s.value_or(stream_drift(c, stream)),
                2 * std::min<std::size_t>(expected_in_flight(c, stream), static_cast<std::size_t>(supply.total())),
                static_cast<std::size_t>(supply.total())),
          queue_(64.0 * config_.timestep_s),
          total_(supply.total()),
          state_(static_cast<std::size_t>(total_), GrainState::pending),
          counter_(static_cast<std::size_t>(total_), 0),
          flight_(static_cast<std::size_t>(total_)),
          spin_(static_cast<std::size_t>(total_)),
          radius_(static_cast<std::size_t>(total_), 0.0),
          exit_step_(static_cast<std::size_t>(total_), std::numeric_limits<std::int64_t>::max()) {
        if (drag_) path_.resize(static_cast<std::size_t>(total_));
    }

    RunStats run();

private:
    void schedule_next_insertion();
    void handle(const Event& e);
    void on_insert(const Event& e);
    void on_exit(const Event& e);
    void on_touch(const Event& e);
    void on_cross(const Event& e);
    void on_step(const Event& e);
    void on_renew(const Event& e);
    // Free paths: parabolas, or with gas drag the held pieces of each path.
    Vec3 position(std::size_t i, double t) const {
        return drag_ ? drag_->position(path_[i].piece_at(t), t) : law_.position(flight_[i], t);
    }
    Vec3 velocity(std::size_t i, double t) const {
        return drag_ ? drag_->velocity(path_[i].piece_at(t), t) : law_.velocity(flight_[i], t);
    }
    void predict_exit(std::int64_t g, double t_now, std::int64_t first_step);
    void predict_wall_touch(std::int64_t g, double t_now, std::int64_t first_step);
    double wall_time_on_held_pieces(std::size_t i, double t_now, const DomainBox& above) const;
    void on_wall_touch(const Event& e);
    void forget_landed();
    bool adjacent(std::int64_t i, std::int64_t j) const {
        const Cell& a = grid_.cell(i);
        const Cell& b = grid_.cell(j);
        for (int k = 0; k < 3; ++k)
            if (std::abs(a[static_cast<std::size_t>(k)] - b[static_cast<std::size_t>(k)]) > 1) return false;
        return true;
    }
    double touch_lower_bound(std::int64_t i, std::int64_t j, double t, double reach, double until) const;
    bool tubes_apart_until(std::size_t i, std::size_t j, double t, double reach, double until) const;
    static double earliest_touch_under_drag(const Vec3& d, const Vec3& w, double reach,
                                            const motion::AccelerationBox& ai, const motion::AccelerationBox& aj);
    motion::CellExit leave_cell_under_drag(std::size_t i, double t_now, const Vec3& lo) const;
    // Pieces a free path under drag is integrated ahead by (a flight across
    // the default domain takes 25-100 of up to 0.1 ms): memory per grain in
    // flight (~2.6 kB) and looser bounds (the tubes' error grows as the square
    // of the time ahead) against extensions, each of which predicts the
    // grain's touches again. bench/gas_cost at the densest point with the
    // jets, instructions (callgrind): 8 pieces 1.17x fewer than 16, 1.4x fewer
    // than 24; 6 as 8, 4 1.07x more.
    static constexpr std::size_t path_pieces = 8;

    // Grid events happen at t_k = k dt exactly, so k is recovered from the time.
    std::int64_t step_of(const Event& e) const { return std::llround(e.time / dt_); }
    bool valid(std::int64_t g, std::uint32_t counter, GrainState want) const {
        return state_[static_cast<std::size_t>(g)] == want && counter_[static_cast<std::size_t>(g)] == counter;
    }
    bool overlaps_anything(const Vec3& x, double r, double t) const;
    // Calls found(j) for every free grain j overlapping a sphere at lab
    // position x of radius r at time t, until found returns true; returns
    // whether it did.
    template <typename Found>
    bool overlaps_free_grain(const Vec3& x, double r, double t, Found&& found) const;
    void check_on_wall(std::int64_t g, const motion::FreeFlight& f, double t_now, const Vec3& lo,
                       const motion::CellExit& exit) const;
    void make_free(std::int64_t g, double t_anchor, const Vec3& x, const Vec3& v, std::int64_t first_step);
    void predict_crossing(std::int64_t g, double t_now);
    void predict_touch(std::int64_t i, std::int64_t j, double t_now, std::int64_t first_step);
    void predict_touch_under_drag(std::int64_t i, std::int64_t j, double t_now, std::int64_t first_step, double reach);
    void push_touch(std::int64_t i, std::int64_t j, std::int64_t k);
    bool overlap_at_step(std::int64_t i, std::int64_t j, std::int64_t k, double reach) const;
    // Lower bounds of a pair's touch followed along the held paths before one is queued as a check.
    static constexpr int max_inline_checks = 16;
    // Stretches of the two paths' pieces the relative-acceleration bound gathers (at most).
    static constexpr int max_relative_stretches = 4;
    void join_stepper(std::int64_t g, std::int64_t k);
    void ensure_step_scheduled(std::int64_t k);
    void release_free_grains_after_step();
    void report_progress(double t);

    const model::Case& case_;
    observe::Observer& observer_;
    ProgressSink* progress_;
    const motion::FlightLaw law_;
    const std::shared_ptr<const motion::DragFlightLaw> drag_;  // null without gas
    const StepperConfig config_;
    const double dt_;
    const DomainBox box_;
    inflow::GrainSupply& source_;
    TimeStepper stepper_;
    DriftingGrid grid_;
    EventQueue queue_;
    std::int64_t total_;
    std::vector<GrainState> state_;
    std::vector<std::uint32_t> counter_;
    std::vector<motion::FreeFlight> flight_;
    std::vector<motion::DragPath> path_;  // with gas drag: each free grain's path, integrated ahead
    motion::DragPath::Pool path_pool_;    // the memory of paths of grains gone or in contact
    std::vector<Vec3> spin_;              // kept through free flight: no torque acts between contacts
    std::vector<double> radius_;
    double max_radius_ = 0.0;  // of the grains inserted so far
    double min_cell_edge_ = std::min({grid_.edge().x, grid_.edge().y, grid_.edge().z});
    std::vector<std::int64_t> exit_step_;
    std::optional<inflow::InflowGrain> pending_;
    std::int64_t scheduled_step_ = -1;  // the grid step a Step event is queued for
    std::vector<std::size_t> scratch_;
    RunStats stats_;
};

RunStats FastRun::run() {
    stats_.timestep_s = dt_;
    schedule_next_insertion();
    double last_time = 0.0;
    while (!queue_.empty()) {
        const Event e = queue_.pop();
        last_time = e.time;
        handle(e);
        if (progress_ && (stats_.events & 0xffff) == 0) report_progress(e.time);
    }
    if (stepper_.grains_in_flight() != 0) throw std::logic_error("fast engine: grains left in the stepper");
    stats_.simulated_s = std::max(last_time, stepper_.time_s());
    stats_.neighbour_rebuilds = stepper_.neighbour_rebuilds();
    if (progress_) progress_->update(1.0, stats_.simulated_s);
    return stats_;
}

void FastRun::report_progress(double t) {
    progress_->update(static_cast<double>(stats_.grains_left) / static_cast<double>(total_), t);
}

void FastRun::handle(const Event& e) {
    ++stats_.events;
    ++stats_.work.events[static_cast<int>(e.kind())];
    switch (e.kind()) {
        case EventKind::insert: on_insert(e); break;
        case EventKind::exit: on_exit(e); break;
        case EventKind::touch: e.a == e.b ? on_wall_touch(e) : on_touch(e); break;  // a == b: the work piece
        case EventKind::step: on_step(e); break;
        case EventKind::cross: on_cross(e); break;
        case EventKind::renew: on_renew(e); break;
    }
}

void FastRun::schedule_next_insertion() {
    pending_ = source_.next();
    if (!pending_) return;
    queue_.push(
        make_event(EventKind::insert, step_time(first_step_at_or_after(pending_->time_s, dt_), dt_), pending_->id));
}

// Compared in the falling frame, where free paths are lines (exactly as the
// touch predictions see them).
template <typename Found>
bool FastRun::overlaps_free_grain(const Vec3& x, double r, double t, Found&& found) const {
    const Vec3 X = drag_ ? x : law_.to_falling_frame(x, t);
    bool hit = false;
    grid_.for_each_within(x, t, r + max_radius_, [&](std::int64_t j) {
        if (hit) return;
        const auto js = static_cast<std::size_t>(j);
        const double reach = r + radius_[js];
        const Vec3 Xj = drag_ ? position(js, t) : law_.falling_frame_position(flight_[js], t);
        if (norm2(Xj - X) < reach * reach) hit = found(j);
    });
    return hit;
}

bool FastRun::overlaps_anything(const Vec3& x, double r, double t) const {
    if (!case_.contact.enabled) return false;  // grains pass through each other
    if (stepper_.overlaps_any(x, r)) return true;
    return overlaps_free_grain(x, r, t, [](std::int64_t) { return true; });
}

// A grain enters at the first step at or after its entry time, exactly where
// the reference engine puts it, after the same check for a grain in the way.
void FastRun::on_insert(const Event& e) {
    inflow::InflowGrain& g = *pending_;
    const double t = e.time;
    auto at_step = [&] { return law_.advance_position(g.position, g.velocity, t - g.time_s); };
    while (overlaps_anything(at_step(), g.radius_m, t)) {
        if (!source_.redraw_position(g))
            throw std::runtime_error(
                "grain " + std::to_string(g.id) +
                " cannot enter: its place on the outlet is taken by a grain in flight and no other place can be drawn");
        ++stats_.insertion_redraws;
    }
    radius_[static_cast<std::size_t>(g.id)] = g.radius_m;
    max_radius_ = std::max(max_radius_, g.radius_m);
    // The cells were sized for the case's largest grain: two grains must not
    // reach further than one cell edge (the neighbour invariant).
    if (2.0 * max_radius_ > min_cell_edge_ * (1.0 + 1e-12))
        throw std::invalid_argument("fast engine: grain " + std::to_string(g.id) + " of radius " +
                                    std::to_string(g.radius_m) + " m is too large for cells sized for the case's " +
                                    std::to_string(model::SizeDistribution::of(case_.powder).max_radius_m()) +
                                    " m grains");
    observer_.on_grain_inserted(g.id, g.time_s, g.position, g.velocity, g.radius_m);
    ++stats_.grains_inserted;
    make_free(g.id, g.time_s, g.position, g.velocity, step_of(e));
    schedule_next_insertion();
}

// Puts a grain into free flight from the state (x, v) at t_anchor, present
// from grid step `first_step` on: files it in its cell, and predicts its exit,
// its next cell crossing and its touches with the free grains around it.
void FastRun::make_free(std::int64_t g, double t_anchor, const Vec3& x, const Vec3& v, std::int64_t first_step) {
    const auto i = static_cast<std::size_t>(g);
    state_[i] = GrainState::free;
    ++counter_[i];
    const double t_now = step_time(first_step, dt_);
    if (drag_) {
        motion::DragPiece first = drag_->first_piece(t_anchor, x, v, radius_[i]);
        while (first.t1() < t_now) first = drag_->next_piece(first);
        path_[i].plan(*drag_, first, t_now, box_, path_pieces, &path_pool_);
        ++stats_.work.path_plans;
        stats_.work.pieces += static_cast<std::int64_t>(first.index) + static_cast<std::int64_t>(path_[i].size());
    } else {
        flight_[i] = law_.start(t_anchor, x, v);
    }
    observer_.on_free_flight(g, t_anchor, x, v);
    const Vec3 x_now = position(i, t_now);
    predict_exit(g, t_now, first_step);
    if (exit_step_[i] == first_step) return;  // already outside: leaves at once
    predict_wall_touch(g, t_now, first_step);
    if (!case_.contact.enabled) return;  // no touches to find: no cells needed

    grid_.insert(g, grid_.cell_of(x_now, t_now));
    predict_crossing(g, t_now);
    grid_.for_each_near(grid_.cell(g), [&](std::int64_t j) {
        if (j != g) predict_touch(g, j, t_now, first_step);
    });
}

// Exit: the first grid step at which the path is outside the box. With gas
// drag, only within the held pieces (else their end extends the path).
void FastRun::predict_exit(std::int64_t g, double t_now, std::int64_t first_step) {
    const auto i = static_cast<std::size_t>(g);
    std::int64_t k_exit = first_step;
    if (box_.contains(position(i, t_now))) {
        const double tau =
            drag_ ? std::max(path_[i].exit_time_s() - t_now, 0.0) : law_.time_to_exit(flight_[i], t_now, box_);
        if (std::isfinite(tau)) {
            k_exit = first_step_after(t_now + tau, dt_);
            // Agree with the stepper's test of the same positions (a step or two of round-off).
            while (k_exit > first_step && !box_.contains(position(i, step_time(k_exit - 1, dt_)))) --k_exit;
            while (box_.contains(position(i, step_time(k_exit, dt_)))) ++k_exit;
        } else {
            k_exit = std::numeric_limits<std::int64_t>::max() / 2;  // never leaves (no gravity, at rest)
        }
    }
    exit_step_[i] = k_exit;
    if (k_exit < std::numeric_limits<std::int64_t>::max() / 2) {
        queue_.push(make_event(EventKind::exit, step_time(k_exit, dt_), g, -1, counter_[i]));
    } else if (drag_ && std::isfinite(path_[i].horizon_s())) {
        queue_.push(make_event(EventKind::renew, path_[i].horizon_s(), g, -1, counter_[i], path_[i].generation()));
    } else {
        queue_.push(make_event(EventKind::exit, step_time(k_exit, dt_), g, -1, counter_[i]));
    }
}

// The work piece: the first grid step at which the grain overlaps the wall
// z = s (the stepper's test, z + r > s), i.e. its path leaves the box whose
// bottom is z = s - r through that bottom, before it leaves the real box.
void FastRun::predict_wall_touch(std::int64_t g, double t_now, std::int64_t first_step) {
    if (!case_.substrate.enabled()) return;
    const auto i = static_cast<std::size_t>(g);
    const double s = case_.substrate.standoff_m;
    auto overlaps = [&](std::int64_t k) { return position(i, step_time(k, dt_)).z + radius_[i] > s; };
    std::int64_t k = first_step;
    if (!overlaps(k)) {
        DomainBox above = box_;
        above.bottom_m = s - radius_[i];
        const double tau =
            drag_ ? wall_time_on_held_pieces(i, t_now, above) : law_.time_to_exit(flight_[i], t_now, above);
        if (!std::isfinite(tau)) return;  // not on this path, or (drag) not before its horizon: renewal predicts again
        k = std::max(first_step, first_step_after(t_now + tau, dt_));
        // Agree with the stepper's test of the same positions (a step or two of round-off).
        while (k > first_step && overlaps(k - 1)) --k;
        while (k < exit_step_[i] && !overlaps(k)) ++k;
    }
    if (k >= exit_step_[i]) return;  // out of the box first (through a side or the top)
    queue_.push(make_event(EventKind::touch, step_time(k, dt_), g, g, counter_[i], counter_[i]));
}

// Under drag: the first time after t_now that the held pieces leave `above`
// (infinity if they do not before the path's horizon).
double FastRun::wall_time_on_held_pieces(std::size_t i, double t_now, const DomainBox& above) const {
    const motion::DragPath& path = path_[i];
    for (std::size_t k = path.index_at(t_now); k < path.size(); ++k) {
        const double tau = drag_->time_to_exit(path.piece(k), t_now, above);
        if (tau < std::numeric_limits<double>::infinity()) return tau;
    }
    return std::numeric_limits<double>::infinity();
}

// A free grain reaches the work piece: the stepper resolves the impact.
void FastRun::on_wall_touch(const Event& e) {
    if (!valid(e.a, e.counter_a, GrainState::free)) return;
    std::int64_t k = step_of(e);
    if (stepper_.grains_in_flight() == 0)
        stepper_.skip_to_step(k);
    else
        k = stepper_.step_index();
    join_stepper(e.a, k);
    ensure_step_scheduled(k);
}

// Grains that landed on the work piece (the stepper removed them) are gone.
void FastRun::forget_landed() {
    for (const std::int64_t g : stepper_.landed_in_last_step()) {
        state_[static_cast<std::size_t>(g)] = GrainState::gone;
        ++counter_[static_cast<std::size_t>(g)];
        ++stats_.grains_left;
    }
}

// The end of a free path's held pieces under drag: the path is integrated
// further, and its exit, next cell crossing and touches are predicted again
// (those predicted so far were bounds valid only up to here).
void FastRun::on_renew(const Event& e) {
    if (!valid(e.a, e.counter_a, GrainState::free)) return;
    const auto i = static_cast<std::size_t>(e.a);
    if (path_[i].generation() != e.counter_b) return;
    path_[i].extend(*drag_, box_, path_pieces);
    ++stats_.work.path_renewals;
    stats_.work.pieces += static_cast<std::int64_t>(path_[i].size()) - 1;  // the first is the one kept
    const std::int64_t first = first_step_at_or_after(e.time, dt_);
    predict_exit(e.a, e.time, first);
    predict_wall_touch(e.a, e.time, first);
    if (!case_.contact.enabled || exit_step_[i] == first) return;
    predict_crossing(e.a, e.time);
    grid_.for_each_near(grid_.cell(e.a), [&](std::int64_t j) {
        if (j != e.a) predict_touch(e.a, j, e.time, first);
    });
}

// A time before which grains i and j cannot touch, from their held pieces:
// each path departs from its tangent parabola at t (acceleration: the centre
// c of the box its x'' keeps to from now to its horizon) by at most
// |half extent| s^2 / 2, so the pair's separation departs from the line
// d + w s by at most A s^2 / 2, A = |c_j - c_i| + |h_i + h_j|.
// Bounds beyond `until` (the pair's nearer horizon or exit) are not needed
// exactly: most pairs are done with the first, cheapest one.
double FastRun::touch_lower_bound(std::int64_t i, std::int64_t j, double t, double reach, double until) const {
    const motion::DragPath& pi = path_[static_cast<std::size_t>(i)];
    const motion::DragPath& pj = path_[static_cast<std::size_t>(j)];
    const std::size_t ki = pi.index_at(t), kj = pj.index_at(t);
    const Vec3 d = drag_->position(pj.piece(kj), t) - drag_->position(pi.piece(ki), t);
    const Vec3 w = drag_->velocity(pj.piece(kj), t) - drag_->velocity(pi.piece(ki), t);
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
        relative.include(drag_->relative_acceleration_box(pi.piece(pa), pj.piece(qa), from, to));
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
double FastRun::earliest_touch_under_drag(const Vec3& d, const Vec3& w, double reach, const motion::AccelerationBox& ai,
                                          const motion::AccelerationBox& aj) {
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

// Whether grains i and j stay apart from t until `until` by their paths'
// tubes alone (DragPath::Tube): no piece is looked up, so most pairs (those
// receding or far) cost a few multiplications, as without gas. The tubes
// give the separation as a parabola d + w s + a s^2 / 2 in s = time since t,
// off the true one by at most e0 + e1 s + H s^2 / 2; |d + w s| stays above
// |d| + rho s (convexity), so the pair is apart while
// f(s) = |d| - reach - e0 + (rho - e1) s - (|a| + H) s^2 / 2 > 0,
// and f, concave, is least at an end of [0, until - t].
bool FastRun::tubes_apart_until(std::size_t i, std::size_t j, double t, double reach, double until) const {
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

// The next cell crossing along the held pieces (none beyond the horizon: the extension looks again).
motion::CellExit FastRun::leave_cell_under_drag(std::size_t i, double t_now, const Vec3& lo) const {
    const motion::DragPath& path = path_[i];
    for (std::size_t k = path.index_at(t_now); k < path.size(); ++k) {
        const motion::CellExit out = drag_->leave_cell(path.piece(k), t_now, lo, grid_.edge(), grid_.drift());
        if (out.axis >= 0) return out;
    }
    return {};
}

void FastRun::predict_crossing(std::int64_t g, double t_now) {
    const auto i = static_cast<std::size_t>(g);
    const motion::FreeFlight& f = flight_[i];
    const Cell& c = grid_.cell(g);
    const Vec3 lo = grid_.lower_corner(c);
    const motion::CellExit best =
        drag_ ? leave_cell_under_drag(i, t_now, lo) : law_.leave_cell(f, t_now, lo, grid_.edge(), grid_.drift());
    const double t = t_now + best.tau;
    if (best.axis < 0 || !(t < step_time(exit_step_[i], dt_))) return;  // leaves the box first
    // A crossing now means the grain sits on (round-off) or beyond the wall it
    // is heading for. Far beyond, the cells have lost track of it: stop,
    // rather than chase it with crossings at one instant for ever.
    if (best.tau == 0.0) [[unlikely]]
        check_on_wall(g, f, t_now, lo, best);
    queue_.push(
        make_event(EventKind::cross, t, g, -1, counter_[i], drag_ ? path_[i].generation() : 0, best.axis, best.side));
}

void FastRun::check_on_wall(std::int64_t g, const motion::FreeFlight& f, double t_now, const Vec3& lo,
                            const motion::CellExit& exit) const {
    const Vec3 Y =
        grid_.cell_coordinates(drag_ ? position(static_cast<std::size_t>(g), t_now) : law_.position(f, t_now), t_now);
    const double y[3] = {Y.x, Y.y, Y.z}, low[3] = {lo.x, lo.y, lo.z};
    const double edges[3] = {grid_.edge().x, grid_.edge().y, grid_.edge().z};
    const double wall = exit.side > 0 ? low[exit.axis] + edges[exit.axis] : low[exit.axis];
    if ((y[exit.axis] - wall) * exit.side > 1e-6 * edges[exit.axis]) lost_track_of(g);
}

void FastRun::on_cross(const Event& e) {
    if (!valid(e.a, e.counter_a, GrainState::free)) return;
    if (drag_ && path_[static_cast<std::size_t>(e.a)].generation() != e.counter_b) return;  // an earlier plan's
    const int axis = e.axis();
    const int direction = e.direction();
    ++(axis == 2 ? stats_.work.crossings_axial : stats_.work.crossings_lateral);
    grid_.step_cell(e.a, axis, direction);
    const std::int64_t first = first_step_at_or_after(e.time, dt_);
    grid_.for_each_in_new_slab(grid_.cell(e.a), axis, direction,
                               [&](std::int64_t j) { predict_touch(e.a, j, e.time, first); });
    predict_crossing(e.a, e.time);
}

// Predicts when two free grains first overlap on the step grid. Most
// candidates recede or miss; those are rejected with a few multiplications.
void FastRun::predict_touch(std::int64_t i, std::int64_t j, double t_now, std::int64_t first_step) {
    if (!case_.contact.enabled) return;  // grains pass through each other: nothing to predict
    ++stats_.work.pair_predictions;
    const double reach = radius_[static_cast<std::size_t>(i)] + radius_[static_cast<std::size_t>(j)];
    if (drag_) return predict_touch_under_drag(i, j, t_now, first_step, reach);
    const double s =
        law_.touch_after(flight_[static_cast<std::size_t>(i)], flight_[static_cast<std::size_t>(j)], t_now, reach);
    if (s < 0.0) return;
    // Overlap is seen at the first step after the touch (at once if they overlap now).
    const std::int64_t k = s == 0.0 ? first_step : std::max(first_step, first_step_after(t_now + s, dt_));
    if (k >= std::min(exit_step_[static_cast<std::size_t>(i)], exit_step_[static_cast<std::size_t>(j)])) return;
    push_touch(i, j, k);
}

void FastRun::push_touch(std::int64_t i, std::int64_t j, std::int64_t k) {
    queue_.push(make_event(EventKind::touch, step_time(k, dt_), i, j, counter_[static_cast<std::size_t>(i)],
                           counter_[static_cast<std::size_t>(j)]));
}

bool FastRun::overlap_at_step(std::int64_t i, std::int64_t j, std::int64_t k, double reach) const {
    const double t = step_time(k, dt_);
    const Vec3 d = position(static_cast<std::size_t>(j), t) - position(static_cast<std::size_t>(i), t);
    return norm2(d) < reach * reach;
}

// Under drag a prediction is a lower bound s (no touch before t + s), to be
// checked at the first step at or after t + s: the pair overlaps there (the
// touch) or it does not, and the bound is taken again from that step. The
// paths are held up to their horizons, so these checks are made here, along
// them, rather than each queued as an event (most find the pair apart): only
// the step of the first overlap is queued, or, after max_inline_checks
// bounds (a pair that grazes for long), a check as before (on_touch). A bound
// beyond the pair's nearer horizon is not followed (the renewal predicts
// again), nor one beyond either exit (a pair that drifts apart slowly can get
// one of 1e9 s), which is no touch.
void FastRun::predict_touch_under_drag(std::int64_t i, std::int64_t j, double t_now, std::int64_t first_step,
                                       double reach) {
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    const std::int64_t k_exit = std::min(exit_step_[ui], exit_step_[uj]);
    const double until = std::min(
        {path_[ui].horizon_s(), path_[uj].horizon_s(), step_time(exit_step_[ui], dt_), step_time(exit_step_[uj], dt_)});
    if (!(t_now < until) || tubes_apart_until(ui, uj, t_now, reach, until)) {  // most pairs
        ++stats_.work.pairs_apart_by_tubes;
        return;
    }
    double t = t_now;
    std::int64_t k_from = first_step;
    for (int checks = 0;; ++checks) {
        ++stats_.work.touch_bounds;
        const double s = touch_lower_bound(i, j, t, reach, until);
        if (!(t + s < until)) return;
        const std::int64_t k = s == 0.0 ? k_from : std::max(k_from, first_step_at_or_after(t + s, dt_));
        if (k >= k_exit) return;
        if (checks == max_inline_checks || overlap_at_step(i, j, k, reach)) return push_touch(i, j, k);
        t = step_time(k, dt_);
        k_from = k + 1;
    }
}

void FastRun::on_exit(const Event& e) {
    if (!valid(e.a, e.counter_a, GrainState::free)) return;
    const auto i = static_cast<std::size_t>(e.a);
    if (step_of(e) != exit_step_[i]) return;
    if (case_.contact.enabled) grid_.remove(e.a);
    state_[i] = GrainState::gone;
    ++counter_[i];
    observer_.on_grain_left(e.a, e.time, position(i, e.time), velocity(i, e.time));
    ++stats_.grains_left;
    if (drag_) path_[i].release(&path_pool_);
}

void FastRun::on_touch(const Event& e) {
    if (!valid(e.a, e.counter_a, GrainState::free) || !valid(e.b, e.counter_b, GrainState::free)) return;
    if (drag_) {  // the prediction was a lower bound: touching now, or predict again from here
        const double reach = radius_[static_cast<std::size_t>(e.a)] + radius_[static_cast<std::size_t>(e.b)];
        const Vec3 d =
            position(static_cast<std::size_t>(e.b), e.time) - position(static_cast<std::size_t>(e.a), e.time);
        if (norm2(d) >= reach * reach) {  // a check left queued by predict_touch_under_drag
            // Out of each other's cells: a crossing that brings them back predicts again.
            if (adjacent(e.a, e.b)) predict_touch(e.a, e.b, e.time, step_of(e) + 1);
            return;
        }
    }
    // The stepper sits at the next step it will compute; an empty one jumps ahead.
    std::int64_t k = step_of(e);
    if (stepper_.grains_in_flight() == 0)
        stepper_.skip_to_step(k);
    else
        k = stepper_.step_index();
    join_stepper(std::min(e.a, e.b), k);  // in the order of ids, whoever predicted the touch
    join_stepper(std::max(e.a, e.b), k);
    ensure_step_scheduled(k);
}

// Hands a free grain to the stepper at step k: position on the grid, and the
// half-step velocity the leapfrog would hold there.
void FastRun::join_stepper(std::int64_t g, std::int64_t k) {
    const auto i = static_cast<std::size_t>(g);
    const double t = step_time(k, dt_);
    grid_.remove(g);
    state_[i] = GrainState::stepped;
    ++counter_[i];
    const Vec3 half_step = drag_ ? velocity(i, t - 0.5 * dt_) : law_.half_step_velocity(flight_[i], t, dt_);
    stepper_.add_grain(g, position(i, t), half_step, radius_[i], spin_[i]);
    if (drag_) path_[i].release(&path_pool_);  // in contact now: a new path is planned when it flies freely again
}

void FastRun::ensure_step_scheduled(std::int64_t k) {
    if (scheduled_step_ == k) return;
    scheduled_step_ = k;
    queue_.push(make_event(EventKind::step, step_time(k, dt_)));
}

void FastRun::on_step(const Event& e) {
    const std::int64_t k = step_of(e);
    if (k != scheduled_step_ || stepper_.grains_in_flight() == 0) return;
    if (stepper_.step_index() != k) throw std::logic_error("fast engine: stepper out of step with the grid");
    const double t = e.time;

    // Every free grain overlapping a stepped grain joins before the step, as
    // the reference engine would see it in the same force loop. Repeat: a
    // grain that joins may overlap further free grains.
    for (bool joined = true; joined;) {
        joined = false;
        const GrainStore& g = stepper_.grains();
        std::vector<std::int64_t> found;
        for (std::size_t s = 0; s < g.size(); ++s) {
            if (!g.alive[s]) continue;
            overlaps_free_grain(g.position(s), g.radius[s], t, [&](std::int64_t j) {
                found.push_back(j);
                return false;  // go on: every overlapping grain joins
            });
        }
        std::sort(found.begin(), found.end());  // join in the order of ids, whatever the cells
        for (std::int64_t j : found)
            if (state_[static_cast<std::size_t>(j)] == GrainState::free) {
                join_stepper(j, k);
                joined = true;
            }
    }

    stats_.grain_steps += static_cast<std::int64_t>(stepper_.grains_in_flight());
    stepper_.step();
    ++stats_.steps;
    // Grains that left the box while stepped are gone, as in the reference engine.
    stats_.grains_left += remove_escaped_grains(stepper_, box_, observer_, scratch_);
    for (std::size_t slot : scratch_) {
        const auto id = static_cast<std::size_t>(stepper_.grains().id[slot]);
        state_[id] = GrainState::gone;
        ++counter_[id];
    }
    forget_landed();
    release_free_grains_after_step();
    if (stepper_.grains_in_flight() > 0) ensure_step_scheduled(stepper_.step_index());
}

// A stepped grain with no contact after a step flies freely again from the
// new grid point: x_{k+1} and the velocity at t_{k+1} (half-step velocity plus
// half a step of gravity).
void FastRun::release_free_grains_after_step() {
    const std::int64_t k = stepper_.step_index();
    const double t = stepper_.time_s();
    for (std::int64_t g : stepper_.grains_without_contacts()) {
        const std::size_t slot = *stepper_.slot_of_grain(g);
        const Vec3 x = stepper_.grains().position(slot);
        const Vec3 vh = stepper_.grains().velocity(slot);
        const Vec3 v = drag_ ? vh + drag_->acceleration(x, vh, radius_[static_cast<std::size_t>(g)]) * (0.5 * dt_)
                             : law_.velocity_from_half_step(vh, dt_);
        spin_[static_cast<std::size_t>(g)] = stepper_.grains().spin[slot];
        stepper_.remove_grain(slot);
        make_free(g, t, x, v, k);
    }
}

}  // namespace

FastEngine::FastEngine(FastEngineTuning tuning) : tuning_(tuning) {
    if (!(tuning_.lateral_edge_diameters >= 1.0) || !(tuning_.lateral_edge_diameters_with_drag >= 1.0) ||
        !(tuning_.axial_edge_diameters >= 1.0))
        throw std::invalid_argument("fast engine: cell edges must be at least one grain diameter");
    if (tuning_.drift_m_s && !(std::isfinite(tuning_.drift_m_s->x) && std::isfinite(tuning_.drift_m_s->y) &&
                               std::isfinite(tuning_.drift_m_s->z)))
        throw std::invalid_argument("fast engine: the cell drift must be finite");
}

std::size_t FastEngine::bytes_per_grain() {
    // FastRun's arrays state_ ... exit_step_, and the grid's per-grain links.
    return sizeof(GrainState) + sizeof(std::uint32_t) + sizeof(motion::FreeFlight) + sizeof(Vec3) + sizeof(double) +
           sizeof(std::int64_t) + DriftingGrid::bytes_per_grain;
}

RunStats FastEngine::run(const model::Case& c, const inflow::ResolvedStream& stream, inflow::GrainSupply& supply,
                         observe::Observer& observer, ProgressSink* progress) {
    if (supply.total() >= (std::int64_t{1} << 29))  // the event queue packs two grain ids into 58 bits
        throw std::invalid_argument("fast engine: at most 2^29 grains per run");
    FastRun run(c, stream, tuning_, supply, observer, progress);
    return run.run();
}

}  // namespace dedstream::engines
