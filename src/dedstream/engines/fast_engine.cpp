#include "dedstream/engines/fast_engine.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/engines/ballistic_paths.hpp"
#include "dedstream/engines/domain_box.hpp"
#include "dedstream/engines/drag_paths.hpp"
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

double grains_per_diameter(const model::Case& c, const inflow::ResolvedStream& stream) {
    return stream_grains_per_diameter(stream.insertion_rate_per_s,
                                      2.0 * model::SizeDistribution::of(c.powder).max_radius_m(),
                                      stream.speeds.typical_m_s());
}

Vec3 cell_edges_in_diameters(const FastEngineTuning& t, bool drag, double grains_per_diameter) {
    if (drag) {
        const double lateral = t.lateral_edge_diameters_with_drag;
        return {lateral, lateral, t.axial_edge_diameters.value_or(2.0)};
    }
    const Vec3 chosen = ballistic_cell_edges_diameters(grains_per_diameter);
    const double lateral = t.lateral_edge_diameters.value_or(chosen.x);
    return {lateral, lateral, t.axial_edge_diameters.value_or(chosen.z)};
}

// The event loop, over the grains' free paths: Paths is BallisticPaths
// (parabolas) or DragPaths (under gas drag), one interface chosen once per
// run, at compile time (docs/theory/fast-engine.md#free-paths).
template <typename Paths>
class FastRun {
public:
    FastRun(const model::Case& c, const inflow::ResolvedStream& stream, const FastEngineTuning& tuning,
            inflow::GrainSupply& supply, observe::Observer& observer, ProgressSink* progress, Paths paths)
        : case_(c),
          observer_(observer),
          progress_(progress),
          law_(stream.law),
          paths_(std::move(paths)),
          config_(stepper_config(c, paths_.drag_law())),
          dt_(config_.timestep_s),
          box_(domain_box_of(c)),
          source_(supply),
          stepper_(config_, observer),
          grid_(cell_edges_in_diameters(tuning, Paths::under_drag, grains_per_diameter(c, stream)) *
                    (2.0 * model::SizeDistribution::of(c.powder).max_radius_m()),
                tuning.drift_m_s.value_or(stream_drift(c, stream)),
                2 * std::min<std::size_t>(expected_in_flight(c, stream), static_cast<std::size_t>(supply.total())),
                static_cast<std::size_t>(supply.total()), Paths::lines_in_frame),
          queue_(64.0 * config_.timestep_s),
          total_(supply.total()),
          state_(static_cast<std::size_t>(total_), GrainState::pending),
          counter_(static_cast<std::size_t>(total_), 0),
          spin_(static_cast<std::size_t>(total_)),
          radius_(static_cast<std::size_t>(total_), 0.0),
          exit_step_(static_cast<std::size_t>(total_), std::numeric_limits<std::int64_t>::max()),
          watch_skin_m_(2.0 * model::SizeDistribution::of(c.powder).max_radius_m()),
          gravity_m_s2_(norm(config_.gravity_m_s2)) {
        if constexpr (Paths::lines_in_frame) watch_of_.assign(static_cast<std::size_t>(total_), -1);
        // The pieces to the observers that find the work plane's crossings on them. A flight ends at the
        // latest event for the grain less a step at most (a contact's onset lies within the step it is found
        // at): two steps of margin.
        if constexpr (Paths::under_drag)
            if (observer_.wants_drag_pieces()) paths_.report_pieces_to(&observer_, 2.0 * dt_);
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
    Vec3 position(std::size_t i, double t) const { return paths_.position(i, t); }
    Vec3 velocity(std::size_t i, double t) const { return paths_.velocity(i, t); }
    void predict_exit(std::int64_t g, double t_now, std::int64_t first_step);
    void predict_wall_touch(std::int64_t g, double t_now, std::int64_t first_step);
    void on_wall_touch(const Event& e);
    void forget_landed();
    bool adjacent(std::int64_t i, std::int64_t j) const {
        const Cell& a = grid_.cell(i);
        const Cell& b = grid_.cell(j);
        for (int k = 0; k < 3; ++k)
            if (std::abs(a[static_cast<std::size_t>(k)] - b[static_cast<std::size_t>(k)]) > 1) return false;
        return true;
    }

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
    void check_on_wall(std::int64_t g, double t_now, const Vec3& lo, const motion::CellExit& exit) const;
    void make_free(std::int64_t g, double t_anchor, const Vec3& x, const Vec3& v, std::int64_t first_step);
    void predict_crossing(std::int64_t g, double t_now);
    // Predicts grain i's touches with a cell's grains (ids[0, grains), their lines two by two in lines[]),
    // but for grain `skip`.
    [[gnu::always_inline]] inline void predict_touches(std::int64_t i, const std::int64_t* ids,
                                                       const DriftingGrid::Pair* lines, std::size_t grains,
                                                       std::int64_t skip, double t_now, std::int64_t first_step);
    // Inlined into the loops over a cell's grains, which call it for hundreds of pairs a grain (most
    // rejected in a few multiplications: a call costs as much as the reject).
    [[gnu::always_inline]] inline void predict_touch(std::int64_t i, std::int64_t j, double t_now,
                                                     std::int64_t first_step);
    // The prediction itself, uncounted; predict_candidate is the same out of line, for the pairs the
    // reject loops keep (few: kept out of the loops' code).
    [[gnu::noinline]] void predict_candidate(std::int64_t i, std::int64_t j, double t_now, std::int64_t first_step) {
        predict_pair(i, j, t_now, first_step);
    }
    [[gnu::always_inline]] inline void predict_pair(std::int64_t i, std::int64_t j, double t_now,
                                                    std::int64_t first_step);
    void push_touch(std::int64_t i, std::int64_t j, std::int64_t k);
    void join_stepper(std::int64_t g, std::int64_t k);
    void ensure_step_scheduled(std::int64_t k);
    void release_free_grains_after_step();

    // A stepped grain's watch (paths that are lines only): the free grains near it, listed with their lines,
    // so that each step tests those for overlaps rather than every grain of the cells around it (a column's
    // slab holds a hundred grains and more). Listed: every free grain then within r_s + r_j + skin of it, and
    // every grain made free since within that of it. A grain not listed stays more than r_s + r_j apart while
    // the stepped grain's path since the listing, plus the free grains' greatest speed times the time since,
    // is below the skin; beyond, the watch is listed again (a Verlet list between the stepper and the cells).
    struct Watch {
        std::int64_t grain = -1;  // the stepped grain; -1: unused
        double listed_s = 0.0;
        double path_m = 0.0;  // the stepped grain's path since
        bool listed = false;
        std::vector<std::int64_t> ids;
        std::vector<std::uint32_t> counters;    // each listed grain's at listing: another is a later flight
        std::vector<DriftingGrid::Pair> lines;  // grain k's line in lane k % 2 of lines[k / 2], as the cells hold it
        void clear() {
            ids.clear();
            counters.clear();
            lines.clear();
        }
        void add(std::int64_t id, std::uint32_t counter, const motion::FreeFlight& line, double radius) {
            const std::size_t k = ids.size();
            ids.push_back(id);
            counters.push_back(counter);
            if (k % 2 == 0) lines.emplace_back();
            lines[k / 2].set(static_cast<int>(k % 2), line, radius);
        }
    };
    Watch& watch_of(std::int64_t stepped_grain);
    bool watch_holds(const Watch& w, double t) const;
    void list_free_neighbours(Watch& w, const Vec3& x, double r, double t);
    void find_free_grains_overlapping(std::size_t slot, double t, std::vector<std::int64_t>& found);
    void watch_new_free_grain(std::int64_t g);
    void advance_watches();
    void report_progress(double t);

    const model::Case& case_;
    observe::Observer& observer_;
    ProgressSink* progress_;
    const motion::FlightLaw law_;  // the parabola to a grain's first step (entry)
    Paths paths_;                  // the free grains' paths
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
    std::vector<Vec3> spin_;  // kept through free flight: no torque acts between contacts
    std::vector<double> radius_;
    double max_radius_ = 0.0;  // of the grains inserted so far
    double min_cell_edge_ = std::min({grid_.edge().x, grid_.edge().y, grid_.edge().z});
    std::vector<std::int64_t> exit_step_;
    std::optional<inflow::InflowGrain> pending_;
    std::int64_t scheduled_step_ = -1;  // the grid step a Step event is queued for
    std::vector<std::size_t> scratch_;
    std::vector<std::int64_t> released_;  // the grains a step leaves without contact (reused)
    const double watch_skin_m_;           // a diameter: grains move ~0.06 um a step, so a list holds for hundreds
    const double gravity_m_s2_;
    double fastest_free_frame_speed_m_s_ = 0.0;  // the greatest |U| of any line made free so far
    std::vector<Watch> watches_;
    std::vector<std::int32_t> watch_of_;  // by grain: its watch while stepped (-1: none)
    std::vector<std::int32_t> unused_watches_;
    RunStats stats_;
};

template <typename Paths>
RunStats FastRun<Paths>::run() {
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

template <typename Paths>
void FastRun<Paths>::report_progress(double t) {
    progress_->update(static_cast<double>(stats_.grains_left) / static_cast<double>(total_), t);
}

template <typename Paths>
void FastRun<Paths>::handle(const Event& e) {
    ++stats_.events;
    ++stats_.work.events[static_cast<int>(e.kind())];
    switch (e.kind()) {
        case EventKind::insert: on_insert(e); break;
        case EventKind::exit: on_exit(e); break;
        case EventKind::touch: e.a == e.b ? on_wall_touch(e) : on_touch(e); break;  // a == b: the work piece
        case EventKind::step: on_step(e); break;
        case EventKind::cross: on_cross(e); break;
        case EventKind::renew:
            if constexpr (Paths::under_drag) on_renew(e);  // parabolas are never renewed
            break;
    }
}

template <typename Paths>
void FastRun<Paths>::schedule_next_insertion() {
    pending_ = source_.next();
    if (!pending_) return;
    queue_.push(
        make_event(EventKind::insert, step_time(first_step_at_or_after(pending_->time_s, dt_), dt_), pending_->id));
}

// Compared in the paths' frame (the falling frame for parabolas, where they
// are lines, exactly as the touch predictions see them).
template <typename Paths>
template <typename Found>
bool FastRun<Paths>::overlaps_free_grain(const Vec3& x, double r, double t, Found&& found) const {
    const Vec3 X = paths_.frame(x, t);
    bool hit = false;
    if constexpr (Paths::lines_in_frame) {  // on the cells' lines, two grains at a time
        grid_.for_each_within(x, t, r + max_radius_,
                              [&](const std::int64_t* ids, const DriftingGrid::Pair* lines, std::size_t grains) {
                                  for (std::size_t k = 0; k < grains && !hit; k += 2) {
                                      const unsigned lanes = motion::FlightLaw::overlapping(lines[k / 2], X, r, t) &
                                                             (k + 1 < grains ? 3u : 1u);
                                      if (lanes & 1u) hit = found(ids[k]);
                                      if ((lanes & 2u) && !hit) hit = found(ids[k + 1]);
                                  }
                              });
    } else {
        grid_.for_each_within(x, t, r + max_radius_, [&](std::int64_t j) {
            if (hit) return;
            const auto js = static_cast<std::size_t>(j);
            const double reach = r + radius_[js];
            const Vec3 Xj = paths_.frame_position(js, t);
            if (norm2(Xj - X) < reach * reach) hit = found(j);
        });
    }
    return hit;
}

template <typename Paths>
bool FastRun<Paths>::overlaps_anything(const Vec3& x, double r, double t) const {
    if (!case_.contact.enabled) return false;  // grains pass through each other
    if (stepper_.overlaps_any(x, r)) return true;
    return overlaps_free_grain(x, r, t, [](std::int64_t) { return true; });
}

// A grain enters at the first step at or after its entry time, exactly where
// the reference engine puts it, after the same check for a grain in the way.
template <typename Paths>
void FastRun<Paths>::on_insert(const Event& e) {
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
template <typename Paths>
void FastRun<Paths>::make_free(std::int64_t g, double t_anchor, const Vec3& x, const Vec3& v, std::int64_t first_step) {
    const auto i = static_cast<std::size_t>(g);
    state_[i] = GrainState::free;
    ++counter_[i];
    const double t_now = step_time(first_step, dt_);
    observer_.on_free_flight(g, t_anchor, x, v);  // first: the pieces start() hands over belong to this flight
    paths_.start(i, t_anchor, x, v, radius_[i], t_now, stats_.work);
    const Vec3 x_now = position(i, t_now);
    predict_exit(g, t_now, first_step);
    if (exit_step_[i] == first_step) return;  // already outside: leaves at once
    predict_wall_touch(g, t_now, first_step);
    if (!case_.contact.enabled) return;  // no touches to find: no cells needed

    if constexpr (Paths::lines_in_frame) {
        grid_.insert(g, grid_.cell_of(x_now, t_now), paths_.frame_line(i), radius_[i]);
        watch_new_free_grain(g);
    } else {
        grid_.insert(g, grid_.cell_of(x_now, t_now));
    }
    predict_crossing(g, t_now);
    grid_.for_each_near(grid_.cell(g),
                        [&](const std::int64_t* ids, const DriftingGrid::Pair* lines, std::size_t grains) {
                            predict_touches(g, ids, lines, grains, g, t_now, first_step);
                        });
}

// Exit: the first grid step at which the path is outside the box. With gas
// drag, only within the held pieces (else their end extends the path).
template <typename Paths>
void FastRun<Paths>::predict_exit(std::int64_t g, double t_now, std::int64_t first_step) {
    const auto i = static_cast<std::size_t>(g);
    std::int64_t k_exit = first_step;
    if (box_.contains(position(i, t_now))) {
        const double tau = paths_.time_to_exit(i, t_now);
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
    } else if (std::isfinite(paths_.horizon_s(i))) {  // never for parabolas
        queue_.push(make_event(EventKind::renew, paths_.horizon_s(i), g, -1, counter_[i], paths_.generation(i)));
    } else {
        queue_.push(make_event(EventKind::exit, step_time(k_exit, dt_), g, -1, counter_[i]));
    }
}

// The work piece: the first grid step at which the grain overlaps the wall
// z = s (the stepper's test, z + r > s), i.e. its path leaves the box whose
// bottom is z = s - r through that bottom, before it leaves the real box.
template <typename Paths>
void FastRun<Paths>::predict_wall_touch(std::int64_t g, double t_now, std::int64_t first_step) {
    if (!case_.substrate.enabled()) return;
    const auto i = static_cast<std::size_t>(g);
    const double s = case_.substrate.standoff_m;
    auto overlaps = [&](std::int64_t k) { return position(i, step_time(k, dt_)).z + radius_[i] > s; };
    std::int64_t k = first_step;
    if (!overlaps(k)) {
        DomainBox above = box_;
        above.bottom_m = s - radius_[i];
        const double tau = paths_.time_to_leave(i, t_now, above);
        if (!std::isfinite(tau)) return;  // not on this path, or (drag) not before its horizon: renewal predicts again
        k = std::max(first_step, first_step_after(t_now + tau, dt_));
        // Agree with the stepper's test of the same positions (a step or two of round-off).
        while (k > first_step && overlaps(k - 1)) --k;
        while (k < exit_step_[i] && !overlaps(k)) ++k;
    }
    if (k >= exit_step_[i]) return;  // out of the box first (through a side or the top)
    queue_.push(make_event(EventKind::touch, step_time(k, dt_), g, g, counter_[i], counter_[i]));
}

// A free grain reaches the work piece: the stepper resolves the impact.
template <typename Paths>
void FastRun<Paths>::on_wall_touch(const Event& e) {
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
template <typename Paths>
void FastRun<Paths>::forget_landed() {
    for (const std::int64_t g : stepper_.landed_in_last_step()) {
        state_[static_cast<std::size_t>(g)] = GrainState::gone;
        ++counter_[static_cast<std::size_t>(g)];
        ++stats_.grains_left;
    }
}

// The end of a free path's held pieces under drag: the path is integrated
// further, and its exit, next cell crossing and touches are predicted again
// (those predicted so far were bounds valid only up to here).
template <typename Paths>
void FastRun<Paths>::on_renew(const Event& e) {
    if (!valid(e.a, e.counter_a, GrainState::free)) return;
    const auto i = static_cast<std::size_t>(e.a);
    if (paths_.generation(i) != e.counter_b) return;
    paths_.renew(i, stats_.work);
    const std::int64_t first = first_step_at_or_after(e.time, dt_);
    predict_exit(e.a, e.time, first);
    predict_wall_touch(e.a, e.time, first);
    if (!case_.contact.enabled || exit_step_[i] == first) return;
    predict_crossing(e.a, e.time);
    grid_.for_each_near(grid_.cell(e.a),
                        [&](const std::int64_t* ids, const DriftingGrid::Pair* lines, std::size_t grains) {
                            predict_touches(e.a, ids, lines, grains, e.a, e.time, first);
                        });
}

template <typename Paths>
void FastRun<Paths>::predict_crossing(std::int64_t g, double t_now) {
    const auto i = static_cast<std::size_t>(g);
    const Cell& c = grid_.cell(g);
    const Vec3 lo = grid_.lower_corner(c);
    const motion::CellExit best = paths_.leave_cell(i, t_now, lo, grid_.edge(), grid_.drift());
    const double t = t_now + best.tau;
    if (best.axis < 0 || !(t < step_time(exit_step_[i], dt_))) return;  // leaves the box first
    // A crossing now means the grain sits on (round-off) or beyond the wall it
    // is heading for. Far beyond, the cells have lost track of it: stop,
    // rather than chase it with crossings at one instant for ever.
    if (best.tau == 0.0) [[unlikely]]
        check_on_wall(g, t_now, lo, best);
    queue_.push(make_event(EventKind::cross, t, g, -1, counter_[i], paths_.generation(i), best.axis, best.side));
}

template <typename Paths>
void FastRun<Paths>::check_on_wall(std::int64_t g, double t_now, const Vec3& lo, const motion::CellExit& exit) const {
    const Vec3 Y = grid_.cell_coordinates(position(static_cast<std::size_t>(g), t_now), t_now);
    const double y[3] = {Y.x, Y.y, Y.z}, low[3] = {lo.x, lo.y, lo.z};
    const double edges[3] = {grid_.edge().x, grid_.edge().y, grid_.edge().z};
    const double wall = exit.side > 0 ? low[exit.axis] + edges[exit.axis] : low[exit.axis];
    if ((y[exit.axis] - wall) * exit.side > 1e-6 * edges[exit.axis]) lost_track_of(g);
}

template <typename Paths>
void FastRun<Paths>::on_cross(const Event& e) {
    if (!valid(e.a, e.counter_a, GrainState::free)) return;
    if (paths_.generation(static_cast<std::size_t>(e.a)) != e.counter_b) return;  // an earlier plan's
    const int axis = e.axis();
    const int direction = e.direction();
    ++(axis == 2 ? stats_.work.crossings_axial : stats_.work.crossings_lateral);
    grid_.step_cell(e.a, axis, direction);
    const std::int64_t first = first_step_at_or_after(e.time, dt_);
    grid_.for_each_in_new_slab(grid_.cell(e.a), axis, direction,
                               [&](const std::int64_t* ids, const DriftingGrid::Pair* lines, std::size_t grains) {
                                   predict_touches(e.a, ids, lines, grains, -1, e.time, first);
                               });
    predict_crossing(e.a, e.time);
}

// Predicts when two free grains first overlap on the step grid (or, under
// drag, when to look at them again). Most candidates recede or miss; those
// are rejected with a few multiplications, two pairs at a time on the lines
// the cells hold when the paths are lines (the rest as one pair each).
template <typename Paths>
void FastRun<Paths>::predict_touches(std::int64_t i, const std::int64_t* ids, const DriftingGrid::Pair* lines,
                                     std::size_t grains, std::int64_t skip, double t_now, std::int64_t first_step) {
    if (!case_.contact.enabled) return;  // grains pass through each other: nothing to predict
    if constexpr (Paths::lines_in_frame) {
        const auto ui = static_cast<std::size_t>(i);
        const motion::FreeFlight fi = paths_.frame_line(ui);
        const double ri = radius_[ui];
        auto predicted = static_cast<std::int64_t>(grains);
        for (std::size_t k = 0; k < grains; k += 2) {
            const unsigned candidates =
                motion::FlightLaw::touch_candidates(fi, ri, lines[k / 2], t_now) & (k + 1 < grains ? 3u : 1u);
            if (candidates == 0) [[likely]]
                continue;
            for (unsigned m = candidates; m != 0; m &= m - 1) {
                const std::int64_t j = ids[k + static_cast<std::size_t>(std::countr_zero(m))];
                if (j == skip)  // itself (never rejected: it overlaps itself)
                    --predicted;
                else
                    predict_candidate(i, j, t_now, first_step);
            }
        }
        stats_.work.pair_predictions += predicted;
    } else {
        for (std::size_t k = 0; k < grains; ++k)
            if (ids[k] != skip) predict_touch(i, ids[k], t_now, first_step);
    }
}

template <typename Paths>
void FastRun<Paths>::predict_touch(std::int64_t i, std::int64_t j, double t_now, std::int64_t first_step) {
    if (!case_.contact.enabled) return;  // grains pass through each other: nothing to predict
    ++stats_.work.pair_predictions;
    predict_pair(i, j, t_now, first_step);
}

template <typename Paths>
void FastRun<Paths>::predict_pair(std::int64_t i, std::int64_t j, double t_now, std::int64_t first_step) {
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    const double reach = radius_[ui] + radius_[uj];
    const std::optional<std::int64_t> k =
        paths_.touch_step(ui, uj, t_now, first_step, reach, exit_step_, dt_, stats_.work);
    if (k) push_touch(i, j, *k);
}

template <typename Paths>
void FastRun<Paths>::push_touch(std::int64_t i, std::int64_t j, std::int64_t k) {
    queue_.push(make_event(EventKind::touch, step_time(k, dt_), i, j, counter_[static_cast<std::size_t>(i)],
                           counter_[static_cast<std::size_t>(j)]));
}

template <typename Paths>
void FastRun<Paths>::on_exit(const Event& e) {
    if (!valid(e.a, e.counter_a, GrainState::free)) return;
    const auto i = static_cast<std::size_t>(e.a);
    if (step_of(e) != exit_step_[i]) return;
    if (case_.contact.enabled) grid_.remove(e.a);
    state_[i] = GrainState::gone;
    ++counter_[i];
    const Vec3 x = position(i, e.time), v = velocity(i, e.time);
    paths_.release(i, e.time);  // first: the flight's pieces before its end
    observer_.on_grain_left(e.a, e.time, x, v);
    ++stats_.grains_left;
}

template <typename Paths>
void FastRun<Paths>::on_touch(const Event& e) {
    if (!valid(e.a, e.counter_a, GrainState::free) || !valid(e.b, e.counter_b, GrainState::free)) return;
    if constexpr (!Paths::exact_touches) {  // a lower bound: touching now, or predict again from here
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
template <typename Paths>
void FastRun<Paths>::join_stepper(std::int64_t g, std::int64_t k) {
    const auto i = static_cast<std::size_t>(g);
    const double t = step_time(k, dt_);
    grid_.remove(g);
    state_[i] = GrainState::stepped;
    ++counter_[i];
    const Vec3 half_step = paths_.half_step_velocity(i, t, dt_);
    stepper_.add_grain(g, position(i, t), half_step, radius_[i], spin_[i]);
    paths_.release(i, t);  // in contact now: a new path is planned when it flies freely again
}

template <typename Paths>
void FastRun<Paths>::ensure_step_scheduled(std::int64_t k) {
    if (scheduled_step_ == k) return;
    scheduled_step_ = k;
    queue_.push(make_event(EventKind::step, step_time(k, dt_)));
}

template <typename Paths>
void FastRun<Paths>::on_step(const Event& e) {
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
            if constexpr (Paths::lines_in_frame) {
                find_free_grains_overlapping(s, t, found);
            } else {
                overlaps_free_grain(g.position(s), g.radius[s], t, [&](std::int64_t j) {
                    found.push_back(j);
                    return false;  // go on: every overlapping grain joins
                });
            }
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
    if constexpr (Paths::lines_in_frame) advance_watches();
    // Grains that left the box while stepped are gone, as in the reference engine.
    stats_.grains_left += remove_escaped_grains(stepper_, box_, observer_, scratch_);
    for (std::size_t slot : scratch_) {
        const auto id = static_cast<std::size_t>(stepper_.grains().id[slot]);
        state_[id] = GrainState::gone;
        ++counter_[id];
    }
    forget_landed();
    if constexpr (Paths::lines_in_frame)  // the watches of grains no longer stepped (left, landed, released)
        for (std::size_t w = 0; w < watches_.size(); ++w) {
            Watch& watch = watches_[w];
            if (watch.grain < 0 || state_[static_cast<std::size_t>(watch.grain)] == GrainState::stepped) continue;
            watch_of_[static_cast<std::size_t>(watch.grain)] = -1;
            watch.grain = -1;
            unused_watches_.push_back(static_cast<std::int32_t>(w));
        }
    release_free_grains_after_step();
    if (stepper_.grains_in_flight() > 0) ensure_step_scheduled(stepper_.step_index());
}

// The watch of a stepped grain, a new one (not listed yet) if it has none.
template <typename Paths>
typename FastRun<Paths>::Watch& FastRun<Paths>::watch_of(std::int64_t stepped_grain) {
    std::int32_t& at = watch_of_[static_cast<std::size_t>(stepped_grain)];
    if (at < 0) {
        if (unused_watches_.empty()) {
            at = static_cast<std::int32_t>(watches_.size());
            watches_.emplace_back();
        } else {
            at = unused_watches_.back();
            unused_watches_.pop_back();
        }
        Watch& w = watches_[static_cast<std::size_t>(at)];
        w.grain = stepped_grain;
        w.listed = false;
    }
    return watches_[static_cast<std::size_t>(at)];
}

// Whether no free grain left off w's list can overlap its grain at t (see Watch). The free grains' lab speed is
// at most |U| + |g| t on their lines; the margin covers the round-off of the sums.
template <typename Paths>
bool FastRun<Paths>::watch_holds(const Watch& w, double t) const {
    if (!w.listed) return false;
    const double free_speed = fastest_free_frame_speed_m_s_ + gravity_m_s2_ * std::abs(t);
    return w.path_m + free_speed * (t - w.listed_s) < watch_skin_m_ * (1.0 - 1e-9);
}

// Lists every free grain within r + skin of a sphere at lab position x of radius r at time t, from the cells.
template <typename Paths>
void FastRun<Paths>::list_free_neighbours(Watch& w, const Vec3& x, double r, double t) {
    w.clear();
    w.listed = true;
    w.listed_s = t;
    w.path_m = 0.0;
    const Vec3 X = paths_.frame(x, t);
    const double listed_r = r + watch_skin_m_;
    grid_.for_each_within(x, t, listed_r + max_radius_,
                          [&](const std::int64_t* ids, const DriftingGrid::Pair* lines, std::size_t grains) {
                              for (std::size_t k = 0; k < grains; k += 2) {
                                  const unsigned lanes = motion::FlightLaw::overlapping(lines[k / 2], X, listed_r, t) &
                                                         (k + 1 < grains ? 3u : 1u);
                                  for (unsigned l = 0; l < 2; ++l)
                                      if (lanes & (1u << l)) {
                                          const std::int64_t j = ids[k + l];
                                          w.add(j, counter_[static_cast<std::size_t>(j)],
                                                lines[k / 2].flight(static_cast<int>(l)), lines[k / 2].radius[l]);
                                      }
                              }
                          });
}

// Appends to `found` every free grain overlapping the stepped grain in `slot` at t (its watch's, listed again
// first when it no longer holds): the grains the cells would give, by the same test of the same lines.
template <typename Paths>
void FastRun<Paths>::find_free_grains_overlapping(std::size_t slot, double t, std::vector<std::int64_t>& found) {
    const GrainStore& g = stepper_.grains();
    const Vec3 x = g.position(slot);
    const double r = g.radius[slot];
    Watch& w = watch_of(g.id[slot]);
    if (!watch_holds(w, t)) list_free_neighbours(w, x, r, t);
    const Vec3 X = paths_.frame(x, t);
    const std::size_t n = w.ids.size();
    for (std::size_t k = 0; k < n; k += 2) {
        const unsigned lanes = motion::FlightLaw::overlapping(w.lines[k / 2], X, r, t) & (k + 1 < n ? 3u : 1u);
        for (unsigned l = 0; l < 2; ++l)
            if ((lanes & (1u << l)) && valid(w.ids[k + l], w.counters[k + l], GrainState::free))
                found.push_back(w.ids[k + l]);
    }
}

// A grain just made free (and filed in its cell) joins the list of every stepped grain it is near, by the
// positions at the stepper's time.
template <typename Paths>
void FastRun<Paths>::watch_new_free_grain(std::int64_t g) {
    const auto i = static_cast<std::size_t>(g);
    const motion::FreeFlight& line = paths_.frame_line(i);
    fastest_free_frame_speed_m_s_ = std::max(fastest_free_frame_speed_m_s_, norm(line.U));
    if (stepper_.grains_in_flight() == 0) return;
    const double t = stepper_.time_s();
    const Vec3 Xj = line.frame_position(t);
    for (Watch& w : watches_) {
        if (w.grain < 0 || !w.listed) continue;  // unused, or listed from the cells when next asked
        const std::optional<std::size_t> slot = stepper_.slot_of_grain(w.grain);
        if (!slot) continue;
        const GrainStore& grains = stepper_.grains();
        const double reach = grains.radius[*slot] + radius_[i] + watch_skin_m_;
        if (norm2(Xj - paths_.frame(grains.position(*slot), t)) < reach * reach)
            w.add(g, counter_[i], line, radius_[i]);
    }
}

// After a step: each stepped grain's path grows by the step's drift, |v| dt (its half-step velocity).
template <typename Paths>
void FastRun<Paths>::advance_watches() {
    const GrainStore& g = stepper_.grains();
    for (std::size_t s = 0; s < g.size(); ++s) {
        if (!g.alive[s]) continue;
        const std::int32_t at = watch_of_[static_cast<std::size_t>(g.id[s])];
        if (at >= 0) watches_[static_cast<std::size_t>(at)].path_m += norm(g.velocity(s)) * dt_;
    }
}

// A stepped grain with no contact after a step flies freely again from the
// new grid point: x_{k+1} and the velocity at t_{k+1} (half-step velocity plus
// half a step of gravity).
template <typename Paths>
void FastRun<Paths>::release_free_grains_after_step() {
    const std::int64_t k = stepper_.step_index();
    const double t = stepper_.time_s();
    stepper_.grains_without_contacts(released_);
    for (std::int64_t g : released_) {
        const std::size_t slot = *stepper_.slot_of_grain(g);
        const Vec3 x = stepper_.grains().position(slot);
        const Vec3 vh = stepper_.grains().velocity(slot);
        const Vec3 v = paths_.velocity_from_half_step(x, vh, radius_[static_cast<std::size_t>(g)], dt_);
        spin_[static_cast<std::size_t>(g)] = stepper_.grains().spin[slot];
        stepper_.remove_grain(slot);
        make_free(g, t, x, v, k);
    }
}

}  // namespace

Vec3 ballistic_cell_edges_diameters(double grains_per_diameter) {
    constexpr double dense = 30.0;  // between the measured regimes (23 and 46): see the header
    constexpr double across = std::numeric_limits<double>::infinity();  // columns
    return {across, across, grains_per_diameter >= dense ? 4.0 : 6.0};
}

double stream_grains_per_diameter(double insertion_rate_per_s, double largest_diameter_m, double typical_speed_m_s) {
    return insertion_rate_per_s * largest_diameter_m / std::max(typical_speed_m_s, 1e-9);
}

FastEngine::FastEngine(FastEngineTuning tuning) : tuning_(tuning) {
    auto at_least_one = [](const std::optional<double>& edge) { return !edge || *edge >= 1.0; };
    if (!at_least_one(tuning_.lateral_edge_diameters) ||
        !(tuning_.lateral_edge_diameters_with_drag >= 1.0 && std::isfinite(tuning_.lateral_edge_diameters_with_drag)) ||
        !at_least_one(tuning_.axial_edge_diameters) ||
        (tuning_.axial_edge_diameters && !std::isfinite(*tuning_.axial_edge_diameters)))
        throw std::invalid_argument(
            "fast engine: cell edges must be at least one grain diameter (under drag finite; without, infinite across "
            "the axis for columns)");
    if (tuning_.drift_m_s && !(std::isfinite(tuning_.drift_m_s->x) && std::isfinite(tuning_.drift_m_s->y) &&
                               std::isfinite(tuning_.drift_m_s->z)))
        throw std::invalid_argument("fast engine: the cell drift must be finite");
}

std::size_t FastEngine::bytes_per_grain() {
    // FastRun's arrays state_ ... exit_step_ and watch_of_, and the grid's per-grain links.
    return sizeof(GrainState) + sizeof(std::uint32_t) + sizeof(motion::FreeFlight) + sizeof(Vec3) + sizeof(double) +
           sizeof(std::int64_t) + sizeof(std::int32_t) + DriftingGrid::bytes_per_grain;
}

RunStats FastEngine::run(const model::Case& c, const inflow::ResolvedStream& stream, inflow::GrainSupply& supply,
                         observe::Observer& observer, ProgressSink* progress) {
    if (supply.total() >= (std::int64_t{1} << 29))  // the event queue packs two grain ids into 58 bits
        throw std::invalid_argument("fast engine: at most 2^29 grains per run");
    // The free paths' kind is chosen here, once: the event loop never asks.
    const auto grains = static_cast<std::size_t>(supply.total());
    if (stream.drag) {
        FastRun<DragPaths> run(c, stream, tuning_, supply, observer, progress,
                               DragPaths(stream.drag, grains, domain_box_of(c)));
        return run.run();
    }
    FastRun<BallisticPaths> run(c, stream, tuning_, supply, observer, progress,
                                BallisticPaths(stream.law, grains, domain_box_of(c)));
    return run.run();
}

}  // namespace dedstream::engines
