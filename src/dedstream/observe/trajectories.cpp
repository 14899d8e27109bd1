#include "dedstream/observe/trajectories.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dedstream/core/parallel.hpp"

namespace dedstream::observe {

namespace {
constexpr double never = std::numeric_limits<double>::infinity();
}

TrajectoryRecorder::TrajectoryRecorder(const motion::FlightLaw& law, std::int64_t grains, std::vector<double> planes_m,
                                       std::shared_ptr<const motion::DragFlightLaw> drag,
                                       std::vector<double> full_planes_m)
    : law_(law),
      drag_(std::move(drag)),
      planes_(std::move(planes_m)),
      entry_time_s_(static_cast<std::size_t>(grains), -1.0),
      radius_m_(static_cast<std::size_t>(grains), 0.0),
      last_(static_cast<std::size_t>(grains), -1),
      open_(static_cast<std::size_t>(grains), 0),
      onset_pending_(static_cast<std::size_t>(grains), 0),
      onset_position_(static_cast<std::size_t>(grains)),
      onset_time_(static_cast<std::size_t>(grains), 0.0),
      onsets_(static_cast<std::size_t>(grains)),
      next_plane_(static_cast<std::size_t>(grains), 0),
      onset_known_(static_cast<std::size_t>(grains), 0) {
    std::sort(planes_.begin(), planes_.end());
    planes_.erase(std::unique(planes_.begin(), planes_.end()), planes_.end());
    full_index_.assign(planes_.size(), no_index);
    std::size_t rows = 0;
    for (std::size_t k = 0; k < planes_.size(); ++k)
        if (std::find(full_planes_m.begin(), full_planes_m.end(), planes_[k]) != full_planes_m.end())
            full_index_[k] = rows++;
    if (drag_) {
        online_.assign(static_cast<std::size_t>(grains), Online::untried);
        walk_.assign(static_cast<std::size_t>(grains), Walk::done);
        next_kept_.assign(static_cast<std::size_t>(grains), 0);
        open_flight_.assign(static_cast<std::size_t>(grains), -1);
    }
    follow_engine_pieces(true);
    // Room for two free flights a grain (one without contacts, a few with):
    // the list then grows once or never, where doubling from empty copied it
    // ~20 times and page-faulted each new copy in (reserved pages cost nothing
    // until written).
    pieces_.reserve(2 * static_cast<std::size_t>(grains));
}

void TrajectoryRecorder::on_grain_inserted(std::int64_t grain, double time_s, const Vec3&, const Vec3&,
                                           double radius_m) {
    entry_time_s_[static_cast<std::size_t>(grain)] = time_s;
    radius_m_[static_cast<std::size_t>(grain)] = radius_m;
}

TrajectoryRecorder::~TrajectoryRecorder() = default;

void TrajectoryRecorder::on_free_flight(std::int64_t grain, double time_s, const Vec3& position, const Vec3& velocity) {
    const auto g = static_cast<std::size_t>(grain);
    close_free_flight(grain, time_s);
    onset_pending_[g] = 0;
    last_[g] = static_cast<std::int32_t>(pieces_.size());
    pieces_.push_back({time_s, never, position, velocity, grain, std::numeric_limits<double>::quiet_NaN()});
    open_[g] = 1;
    if (online_wanted_) begin_online_flight(g, position);
}

void TrajectoryRecorder::close_free_flight(std::int64_t grain, double t, bool by_onset) {
    const auto g = static_cast<std::size_t>(grain);
    if (!open_[g]) return;
    pieces_[static_cast<std::size_t>(last_[g])].t1 = t;
    open_[g] = 0;
    if (drag_) onset_known_[g] = open_flight_[g] >= 0 && end_online_flight(g, t, by_onset) && by_onset;
}

void TrajectoryRecorder::on_contact_began(const ContactRecord& c) {
    for (const std::int64_t grain : {c.grain_i, c.grain_j}) {
        const auto g = static_cast<std::size_t>(grain);
        if (open_[g]) {
            // The free flight ends at the onset; the drift from here to the
            // first overlapping step is checked with the first reported drift
            // (under drag in finish(), where the onset's position is found).
            // (Under drag: from the engine's pieces if they were followed, else in finish().)
            const Piece& p = pieces_[static_cast<std::size_t>(last_[g])];
            if (!drag_) onset_position_[g] = free_position(p, c.onset_time_s - p.t0);
            onset_time_[g] = c.onset_time_s;
            onset_pending_[g] = 1;
            close_free_flight(grain, c.onset_time_s, true);
        }
        onsets_[g].push_back(c.onset_time_s);
    }
}

void TrajectoryRecorder::on_contact_motion(std::int64_t grain, double t0_s, const Vec3& x0, double t1_s,
                                           const Vec3& x1) {
    const auto g = static_cast<std::size_t>(grain);
    if (onset_pending_[g]) {
        onset_pending_[g] = 0;
        if (t0_s > onset_time_[g]) onset_drift(grain, t0_s, x0);
    }
    check_drift(grain, t0_s, x0, t1_s, x1);
}

// The drift from a contact's onset (where the free flight ended) to (t1, x1).
void TrajectoryRecorder::onset_drift(std::int64_t grain, double t1, const Vec3& x1) {
    const auto g = static_cast<std::size_t>(grain);
    if (!drag_ || onset_known_[g]) {
        check_drift(grain, onset_time_[g], onset_position_[g], t1, x1);
        return;
    }
    deferred_onsets_.push_back({grain, static_cast<std::size_t>(last_[g]), onset_time_[g], t1, x1});
}

// Every deferred onset drift, checked as it would have been during the run:
// check_drift's crossings depend on the contacts begun before each crossing,
// and any contact recorded later began later than the drift's end.
void TrajectoryRecorder::resolve_deferred_onsets() {
    std::vector<Vec3> onset(deferred_onsets_.size());
    parallel_for(static_cast<std::int64_t>(onset.size()), [&](std::int64_t k) {
        const DeferredOnsetDrift& d = deferred_onsets_[static_cast<std::size_t>(k)];
        const Piece& p = pieces_[d.piece];
        onset[static_cast<std::size_t>(k)] = free_position(p, d.onset_time_s - p.t0);
    });
    for (std::size_t k = 0; k < onset.size(); ++k) {
        const DeferredOnsetDrift& d = deferred_onsets_[k];
        check_drift(d.grain, d.onset_time_s, onset[k], d.t1_s, d.x1);
    }
    deferred_onsets_ = {};
}

void TrajectoryRecorder::on_grain_left(std::int64_t grain, double time_s, const Vec3& position, const Vec3&) {
    const auto g = static_cast<std::size_t>(grain);
    if (onset_pending_[g]) {  // left during the step of its contact's onset
        onset_pending_[g] = 0;
        if (time_s > onset_time_[g]) onset_drift(grain, time_s, position);
    }
    close_free_flight(grain, time_s);
}

// Planes s in (z0, z1] (downward: z0 < s <= z1) crossed on the straight line.
void TrajectoryRecorder::check_drift(std::int64_t grain, double t0, const Vec3& x0, double t1, const Vec3& x1) {
    if (!(x1.z > x0.z)) return;
    // The first plane below x0.z: a grain drifts far less than a plane
    // spacing per step, so last step's answer is nearly always still right.
    std::uint32_t& hint = next_plane_[static_cast<std::size_t>(grain)];
    const bool hint_holds = hint <= planes_.size() && (hint == planes_.size() || planes_[hint] > x0.z) &&
                            (hint == 0 || planes_[hint - 1] <= x0.z);
    auto it = hint_holds ? planes_.begin() + hint : std::upper_bound(planes_.begin(), planes_.end(), x0.z);
    hint = static_cast<std::uint32_t>(it - planes_.begin());
    for (; it != planes_.end() && *it <= x1.z; ++it) {
        const double u = (*it - x0.z) / (x1.z - x0.z);
        const double t = t0 + u * (t1 - t0);
        const Vec3 x = x0 + (x1 - x0) * u;
        drift_crossings_.push_back({grain, static_cast<std::size_t>(it - planes_.begin()), t, x, (x1 - x0) / (t1 - t0),
                                    contacts_before(grain, t)});
        if (!kept_ && !online_.empty())
            take_drift_crossing(static_cast<std::size_t>(grain), drift_crossings_.back(), t1);
    }
}

void TrajectoryRecorder::finish() {
    resolve_deferred_onsets();  // while pieces_ is in recording order (the grains not followed online)
    // Each grain's pieces together, in time order (they were appended in
    // time order, so a stable sort by grain keeps it).
    std::stable_sort(pieces_.begin(), pieces_.end(), [](const Piece& a, const Piece& b) { return a.grain < b.grain; });
    begin_.assign(last_.size() + 1, 0);
    for (const Piece& p : pieces_) ++begin_[static_cast<std::size_t>(p.grain) + 1];
    for (std::size_t g = 0; g < last_.size(); ++g) begin_[g + 1] += begin_[g];
    // A path moving down from its start (and accelerated down) crosses each
    // plane in (z0, z(t1)] once and no other. Padded by far more than the
    // round-off of z(t1), so that the reject never loses a crossing.
    for (Piece& p : pieces_) {
        p.z_end = std::numeric_limits<double>::quiet_NaN();
        // (Not with drag: a gas flowing up can turn a grain.)
        if (!drag_ && p.v0.z >= 0.0 && law_.gravity().z >= 0.0 && std::isfinite(p.t1)) {
            const double z1 = law_.advance_position(p.x0, p.v0, p.t1 - p.t0).z;
            p.z_end = z1 + 1e-9 * (std::abs(z1) + std::abs(p.x0.z)) + 1e-15;
        }
    }
    std::sort(drift_crossings_.begin(), drift_crossings_.end(), [](const DriftCrossing& a, const DriftCrossing& b) {
        if (a.plane != b.plane) return a.plane < b.plane;
        if (a.grain != b.grain) return a.grain < b.grain;
        return a.time_s < b.time_s;
    });
    drift_by_grain_.resize(drift_crossings_.size());
    for (std::size_t k = 0; k < drift_by_grain_.size(); ++k) drift_by_grain_[k] = k;
    std::sort(drift_by_grain_.begin(), drift_by_grain_.end(), [&](std::size_t a, std::size_t b) {
        const DriftCrossing &p = drift_crossings_[a], &q = drift_crossings_[b];
        return p.grain != q.grain ? p.grain < q.grain : p.time_s != q.time_s ? p.time_s < q.time_s : p.plane < q.plane;
    });
    drift_begin_.assign(last_.size() + 1, 0);
    for (const DriftCrossing& c : drift_crossings_) ++drift_begin_[static_cast<std::size_t>(c.grain) + 1];
    for (std::size_t g = 0; g < last_.size(); ++g) drift_begin_[g + 1] += drift_begin_[g];
    if (drag_) keep_first_crossings();
}

// Under drag a search of the crossings integrates every path again, and a
// run's report searches the stand-offs and the caustic's 80 planes (seven
// walks at 10^6 grains, twice the engine's time): one walk of each grain's
// path finds them all, on all cores. The grains followed on the engine's
// pieces while it ran have theirs already; only the others are walked here.
void TrajectoryRecorder::keep_first_crossings() {
    allocate_kept();
    const auto grains = static_cast<std::int64_t>(last_.size());
    parallel_for(grains, [&](std::int64_t g) {
        const auto gr = static_cast<std::size_t>(g);
        if (followed(gr)) return;
        clear_kept_rows(gr);  // what was kept while following it, before it was left to this walk
        keep_first_crossings_of(gr);
    });
    followed_online_ = 0;
    for (std::size_t g = 0; g < last_.size(); ++g) followed_online_ += followed(g) ? 1 : 0;
    kept_ = true;
}

// The kept tables, every row empty (NaN): before the run when the grains are
// followed on the engine's pieces, else in finish().
void TrajectoryRecorder::allocate_kept() {
    if (!kept_points_.empty() || planes_.empty()) return;
    const std::size_t grains = last_.size();
    std::size_t rows = 0;
    for (std::size_t k = 0; k < planes_.size(); ++k) rows += kept_in_full(k) ? 1 : 0;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    kept_full_.assign(rows * grains, KeptCrossing{nan, {}, {}});
    const float fnan = std::numeric_limits<float>::quiet_NaN();
    kept_points_.assign(planes_.size() * grains, KeptPoint{fnan, fnan});
}

void TrajectoryRecorder::clear_kept_rows(std::size_t gr) {
    const std::size_t grains = last_.size();
    for (std::size_t k = 0; k < planes_.size(); ++k) {
        if (kept_in_full(k)) kept_full_[full_index_[k] * grains + gr].time_s = std::numeric_limits<double>::quiet_NaN();
        kept_points_[k * grains + gr] = {std::numeric_limits<float>::quiet_NaN(),
                                         std::numeric_limits<float>::quiet_NaN()};
    }
}

bool TrajectoryRecorder::walk_piece(std::size_t gr, const motion::DragPiece& q, double t0, double max_tau,
                                    std::size_t& next) {
    for (; next < planes_.size(); ++next) {
        const double tau = drag_->time_to_plane_down(q, q.t0, planes_[next]);
        if (!(tau < never)) break;
        const double at = q.t0 + tau;
        if (at - t0 > max_tau) return false;  // beyond the flight's end
        keep(gr, next, t0 + (at - t0), drag_->position(q, at), kept_in_full(next) ? drag_->velocity(q, at) : Vec3{});
    }
    return next < planes_.size() && q.t1() - t0 < max_tau;
}

// walk_piece's tests against a length the flight has at least (sure_tau <=
// max_tau, so that what passes against it passes against max_tau: rounding
// keeps the order of differences from one t0): a crossing or a piece end
// beyond it is left to the flight's end.
TrajectoryRecorder::PieceWalk TrajectoryRecorder::walk_piece_before(std::size_t gr, const motion::DragPiece& q,
                                                                    double t0, double sure_tau, std::size_t& next) {
    for (; next < planes_.size(); ++next) {
        const double tau = drag_->time_to_plane_down(q, q.t0, planes_[next]);
        if (!(tau < never)) break;
        const double at = q.t0 + tau;
        if (at - t0 > sure_tau) return PieceWalk::unsure_crossing;  // walked again from `next` at the end
        keep(gr, next, t0 + (at - t0), drag_->position(q, at), kept_in_full(next) ? drag_->velocity(q, at) : Vec3{});
    }
    if (!(next < planes_.size())) return PieceWalk::ends;
    return q.t1() - t0 < sure_tau ? PieceWalk::goes_on : PieceWalk::unsure_end;
}

// A free flight begins: followed on the engine's pieces if the grain's path
// so far was (its first: unless a plane lies at or above its start, which
// keep_first_crossings_of takes one at a time).
void TrajectoryRecorder::begin_online_flight(std::size_t gr, const Vec3& x0) {
    if (online_[gr] == Online::off) return;
    if (online_[gr] == Online::untried) {
        if (planes_.front() <= x0.z) {
            online_[gr] = Online::off;
            return;
        }
        allocate_kept();
        online_[gr] = Online::on;
    }
    walk_[gr] = next_kept_[gr] < planes_.size() ? Walk::walking : Walk::done;
    if (free_flights_.empty()) {
        free_flights_.push_back(static_cast<std::int32_t>(open_flights_.size()));
        open_flights_.emplace_back();
    }
    open_flight_[gr] = free_flights_.back();
    free_flights_.pop_back();
    OpenFlight& f = open_flights_[static_cast<std::size_t>(open_flight_[gr])];
    f.tail.clear();
    f.walk_from = 0;
    f.pieces = 0;
    f.promised_tau = -std::numeric_limits<double>::infinity();
    f.spare_back = false;
}

void TrajectoryRecorder::stop_following(std::size_t gr) {
    online_[gr] = Online::off;
    if (open_flight_[gr] < 0) return;
    free_flights_.push_back(open_flight_[gr]);
    open_flight_[gr] = -1;
}

// The engine's next piece of the grain's open flight: walked through the
// planes as far as the flight's known length allows; kept if it may matter
// at the flight's end (see OpenFlight::tail).
void TrajectoryRecorder::on_drag_piece(std::int64_t grain, const motion::DragPiece& q, double flight_ends_after_s) {
    const auto gr = static_cast<std::size_t>(grain);
    if (online_[gr] != Online::on) return;
    const Piece& p = pieces_[static_cast<std::size_t>(last_[gr])];
    const bool in_order = open_flight_[gr] >= 0 &&
                          q.index == open_flights_[static_cast<std::size_t>(open_flight_[gr])].pieces &&
                          (q.index > 0 || q.t0 == p.t0);
    if (!in_order) {  // not the open flight's next piece: this grain is walked in finish()
        stop_following(gr);
        return;
    }
    OpenFlight& f = open_flights_[static_cast<std::size_t>(open_flight_[gr])];
    ++f.pieces;
    if (f.spare_back) f.tail.pop_back();
    const double t0 = p.t0, sure_tau = flight_ends_after_s - t0;
    f.promised_tau = std::max(f.promised_tau, sure_tau);
    bool needed = walk_[gr] == Walk::deferred || walk_[gr] == Walk::check_pending;
    if (walk_[gr] == Walk::walking) {
        std::size_t next = next_kept_[gr];
        const PieceWalk w = walk_piece_before(gr, q, t0, sure_tau, next);
        next_kept_[gr] = static_cast<std::uint32_t>(next);
        if (w == PieceWalk::ends) {
            walk_[gr] = Walk::done;
        } else if (w == PieceWalk::unsure_crossing) {
            walk_[gr] = Walk::deferred;
            f.walk_from = f.tail.size();
            needed = true;
        } else if (w == PieceWalk::unsure_end) {
            walk_[gr] = Walk::check_pending;
            f.check_t1 = q.t1();
            f.walk_from = f.tail.size() + 1;
            needed = true;
        }
    }
    // The onset's piece (advance's: the first reaching t0 + tau) cannot be one ending before t0 + sure_tau.
    if (!drag_->closed_form() && !(q.t1() < t0 + sure_tau)) needed = true;
    f.tail.push_back(q);
    f.spare_back = !needed;
}

// The open flight ends at t1: its walk is finished on the kept pieces (and,
// if it goes on past them, on the path's next ones, as the walk from the
// anchor would integrate them), and at a contact's onset the end's position
// found as free_position finds it. False if the flight could not be followed.
bool TrajectoryRecorder::end_online_flight(std::size_t gr, double t1, bool by_onset) {
    OpenFlight& f = open_flights_[static_cast<std::size_t>(open_flight_[gr])];
    const Piece& p = pieces_[static_cast<std::size_t>(last_[gr])];
    const double t0 = p.t0, max_tau = t1 - t0;
    // None handed over, or an end before the promised one (what was kept relied on it): walked in finish().
    if (f.pieces == 0 || max_tau < f.promised_tau) {
        stop_following(gr);
        return false;
    }
    std::size_t next = next_kept_[gr];
    if (walk_[gr] == Walk::check_pending) walk_[gr] = f.check_t1 - t0 < max_tau ? Walk::deferred : Walk::done;
    bool goes_on = walk_[gr] == Walk::walking;
    if (walk_[gr] == Walk::deferred) {
        goes_on = true;
        for (std::size_t k = f.walk_from; goes_on && k < f.tail.size(); ++k)
            goes_on = walk_piece(gr, f.tail[k], t0, max_tau, next);
    }
    if (goes_on) {
        motion::DragPiece q = drag_->next_piece(f.tail.back());
        while (walk_piece(gr, q, t0, max_tau, next)) q = drag_->next_piece(q);
    }
    next_kept_[gr] = static_cast<std::uint32_t>(next);
    if (by_onset) {
        if (drag_->closed_form()) {
            onset_position_[gr] = free_position(p, t1 - t0);
        } else {
            const double until = t0 + max_tau;  // as advance(t0, ..., tau = t1 - t0)
            auto q = std::find_if(f.tail.begin(), f.tail.end(),
                                  [&](const motion::DragPiece& d) { return !(d.t1() < until); });
            motion::DragPiece beyond;
            if (q == f.tail.end()) {
                beyond = drag_->next_piece(f.tail.back());
                while (beyond.t1() < until) beyond = drag_->next_piece(beyond);
            }
            onset_position_[gr] = drag_->position(q == f.tail.end() ? beyond : *q, until);
        }
    }
    free_flights_.push_back(open_flight_[gr]);
    open_flight_[gr] = -1;
    return true;
}

// A crossing on a contact's drift, of a grain followed: between free flights
// (the walk from the anchors takes them there, in time order). One while a
// flight is open (at a wall), or whose order against the flights' starts is
// in doubt, leaves the grain to finish().
void TrajectoryRecorder::take_drift_crossing(std::size_t gr, const DriftCrossing& c, double drift_end_s) {
    if (online_[gr] != Online::on) {
        online_[gr] = Online::off;
        return;
    }
    const bool between_flights =
        !open_[gr] && c.time_s <= drift_end_s && c.time_s > pieces_[static_cast<std::size_t>(last_[gr])].t0;
    if (!between_flights) {
        stop_following(gr);
        return;
    }
    std::size_t next = next_kept_[gr];
    if (next < planes_.size() && c.plane == next) keep(gr, next++, c.time_s, c.position, c.velocity);
    next_kept_[gr] = static_cast<std::uint32_t>(next);
}

double TrajectoryRecorder::first_free_crossing(std::size_t gr, double s, motion::FlightState& state) const {
    for (std::size_t k = begin_[gr]; k < begin_[gr + 1]; ++k) {
        const Piece& p = pieces_[k];
        if (!may_cross(p, s)) continue;
        const motion::DragFlightLaw::PlaneCrossing c = free_crossing(p, s);
        if (c.tau < never) {
            state = c.state;
            return p.t0 + c.tau;
        }
    }
    return never;
}

bool TrajectoryRecorder::first_crossing_with_state(std::size_t gr, std::size_t plane, const std::size_t* drifts,
                                                   std::size_t drift_count, KeptCrossing& out) const {
    motion::FlightState free{};
    double best = first_free_crossing(gr, planes_[plane], free);
    if (best < never) out = {best, free.position, free.velocity};
    for (std::size_t d = 0; d < drift_count; ++d) {  // in time order: the first of this plane is its earliest
        const DriftCrossing& c = drift_crossings_[drifts[d]];
        if (c.plane != plane) continue;
        if (c.time_s < best) {
            best = c.time_s;
            out = {c.time_s, c.position, c.velocity};
        }
        break;
    }
    return best < never;
}

// As first_points_along_path, for every watched plane, with the times and
// velocities for_each_first_crossing gives (the same pieces, roots and
// sums, so the same numbers to the bit). The reference for the walk on the
// engine's pieces (on_drag_piece), which keeps the same rows.
void TrajectoryRecorder::keep_first_crossings_of(std::size_t gr) {
    const std::size_t* drifts = drift_by_grain_.data() + drift_begin_[gr];
    const std::size_t drift_count = drift_begin_[gr + 1] - drift_begin_[gr];
    // Planes at or above the start (rare: a plane through an outlet disc), or
    // a grain that never flew free: one plane at a time.
    const double z_start = begin_[gr] < begin_[gr + 1] ? pieces_[begin_[gr]].x0.z : never;
    std::size_t next = 0;
    KeptCrossing c{};
    for (; next < planes_.size() && planes_[next] <= z_start; ++next)
        if (first_crossing_with_state(gr, next, drifts, drift_count, c))
            keep(gr, next, c.time_s, c.position, c.velocity);
    std::size_t d = 0;
    auto drifts_until = [&](double t) {  // drift crossings at or before t, in time order
        for (; d < drift_count && drift_crossings_[drifts[d]].time_s <= t; ++d) {
            const DriftCrossing& dc = drift_crossings_[drifts[d]];
            if (next < planes_.size() && dc.plane == next) keep(gr, next++, dc.time_s, dc.position, dc.velocity);
        }
    };
    for (std::size_t k = begin_[gr]; k < begin_[gr + 1] && next < planes_.size(); ++k) {
        const Piece& p = pieces_[k];
        drifts_until(p.t0);
        const double max_tau = p.t1 - p.t0;
        drag_->walk(p.t0, p.x0, p.v0, radius_m_[gr],
                    [&](const motion::DragPiece& q) { return walk_piece(gr, q, p.t0, max_tau, next); });
    }
    drifts_until(never);
}

std::optional<std::size_t> TrajectoryRecorder::plane_index(double s) const {
    const auto it = std::lower_bound(planes_.begin(), planes_.end(), s);
    if (it == planes_.end() || *it != s) return std::nullopt;
    return static_cast<std::size_t>(it - planes_.begin());
}

std::int64_t TrajectoryRecorder::contacts_before(std::int64_t grain, double t) const {
    const auto& times = onsets_[static_cast<std::size_t>(grain)];
    return static_cast<std::int64_t>(std::lower_bound(times.begin(), times.end(), t) - times.begin());
}

void TrajectoryRecorder::first_crossing_points(double s, std::vector<double>& x, std::vector<double>& y,
                                               std::vector<std::int64_t>& grain) const {
    x.clear();
    y.clear();
    grain.clear();
    // Each grain's first piece that may cross (a cheap reject on the piece's
    // z range before the root), merged with the crossings on contact drifts.
    auto drift = drift_crossings_.end(), drift_end = drift_crossings_.end();
    if (const auto plane = plane_index(s)) {
        drift = std::lower_bound(drift_crossings_.begin(), drift_crossings_.end(), *plane,
                                 [](const DriftCrossing& d, std::size_t p) { return d.plane < p; });
        drift_end = std::upper_bound(drift, drift_crossings_.end(), *plane,
                                     [](std::size_t p, const DriftCrossing& d) { return p < d.plane; });
    }
    const std::size_t grains = begin_.size() - 1;
    x.reserve(grains);
    y.reserve(grains);
    grain.reserve(grains);
    for (std::size_t gr = 0; gr < grains; ++gr) {
        double t = std::numeric_limits<double>::infinity(), px = 0.0, py = 0.0;
        for (std::size_t k = begin_[gr]; k < begin_[gr + 1]; ++k) {
            const Piece& p = pieces_[k];
            if (!may_cross(p, s)) continue;
            const motion::DragFlightLaw::PlaneCrossing c = free_crossing(p, s);
            if (c.tau < std::numeric_limits<double>::infinity()) {
                t = p.t0 + c.tau;
                px = c.state.position.x;
                py = c.state.position.y;
                break;
            }
        }
        while (drift != drift_end && drift->grain < static_cast<std::int64_t>(gr)) ++drift;
        if (drift != drift_end && drift->grain == static_cast<std::int64_t>(gr) && drift->time_s < t) {
            px = drift->position.x;
            py = drift->position.y;
        } else if (t == std::numeric_limits<double>::infinity()) {
            continue;
        }
        x.push_back(px);
        y.push_back(py);
        grain.push_back(static_cast<std::int64_t>(gr));
    }
}

bool TrajectoryRecorder::first_point(std::size_t gr, double s, const DriftCrossing* drift, double& px,
                                     double& py) const {
    motion::FlightState free{};
    const double t = first_free_crossing(gr, s, free);
    if (t < never) {
        px = free.position.x;
        py = free.position.y;
    }
    if (drift && drift->time_s < t) {
        px = drift->position.x;
        py = drift->position.y;
        return true;
    }
    return t < never;
}

// A grain that starts above a plane stays above it until its first downward
// crossing, so the planes below its start are first crossed in their order
// along the path: walk the free flights and the drift crossings in time
// order, and in each free flight the planes from the next uncrossed one on,
// until one is not crossed there (then no deeper one is either).
void TrajectoryRecorder::first_points_along_path(std::size_t gr, const std::vector<double>& planes,
                                                 const std::vector<std::size_t>& watched, std::size_t& drift_at,
                                                 PlanePoint** next_free) const {
    const auto grain = static_cast<std::int64_t>(gr);
    const std::size_t drift_begin = drift_at;
    while (drift_at < drift_by_grain_.size() && drift_crossings_[drift_by_grain_[drift_at]].grain == grain) ++drift_at;
    if (begin_[gr] == begin_[gr + 1]) return;  // never flew
    // Into room reserved for every grain (push_back was a third of the cost).
    // (Through each plane's next free slot: an index into the plane's vector took twice the instructions.)
    auto record = [&](std::size_t k, double x, double y) { *next_free[k]++ = {x, y, grain}; };
    // Planes at or above the start: rare (a plane through an outlet disc); one at a time.
    const double z_start = pieces_[begin_[gr]].x0.z;
    std::size_t next = 0;
    for (; next < planes.size() && planes[next] <= z_start; ++next) {
        const DriftCrossing* drift = nullptr;
        for (std::size_t d = drift_begin; d < drift_at; ++d) {
            const DriftCrossing& c = drift_crossings_[drift_by_grain_[d]];
            if (c.plane == watched[next] && (!drift || c.time_s < drift->time_s)) drift = &c;
        }
        double px, py;
        if (first_point(gr, planes[next], drift, px, py)) record(next, px, py);
    }
    std::size_t d = drift_begin;
    auto drifts_until = [&](double t) {  // drift crossings at or before t, in time order
        for (; d < drift_at && drift_crossings_[drift_by_grain_[d]].time_s <= t; ++d) {
            const DriftCrossing& c = drift_crossings_[drift_by_grain_[d]];
            if (next < planes.size() && c.plane == watched[next]) record(next++, c.position.x, c.position.y);
        }
    };
    for (std::size_t k = begin_[gr]; k < begin_[gr + 1] && next < planes.size(); ++k) {
        const Piece& p = pieces_[k];
        drifts_until(p.t0);
        if (drag_) {
            next_crossings_under_drag(p, planes, next, record);
            continue;
        }
        if (falls_throughout(p)) {
            next_crossings_falling(p, planes, next, record);
            continue;
        }
        // A parabola (free_crossing without drag, less the velocity no plane point needs).
        for (; next < planes.size(); ++next) {
            const double s = planes[next];
            if (!may_cross(p, s)) break;
            const double tau = law_.time_to_plane_down(p.x0, p.v0, s);
            if (!(tau < never && p.t0 + tau <= p.t1)) break;
            const Vec3 x = law_.advance_position(p.x0, p.v0, tau);
            record(next, x.x, x.y);
        }
    }
    drifts_until(never);
}

// Without drag, a piece moving down (vz >= 0) under gravity along +z, whose
// planes finish() bounded (z_end): time_to_plane_down's branch for it, its
// tests and its sums term by term (so the same roots and points to the bit),
// with the piece's constants in registers (the law's general root, read
// through memory for every plane, was most of the caustic's walk). The test
// ManyPlanesAtOnceEqualOnePlaneAtATime holds it to the plane-by-plane search.
bool TrajectoryRecorder::falls_throughout(const Piece& p) const {
    return !drag_ && !std::isnan(p.z_end) && p.v0.z >= 0.0 && law_.gravity().z > 0.0;
}

template <typename Record>
void TrajectoryRecorder::next_crossings_falling(const Piece& p, const std::vector<double>& planes, std::size_t& next,
                                                Record&& record) const {
    const Vec3 x0 = p.x0, v0 = p.v0, g = law_.gravity();
    const double t0 = p.t0, t1 = p.t1, z_end = p.z_end;
    const double vz = v0.z, vz2 = vz * vz, two_g = 2.0 * g.z;  // disc = vz vz + (2 g) h, as the law sums it
    for (; next < planes.size(); ++next) {
        const double s = planes[next];
        if (!(s > x0.z && s <= z_end)) break;  // may_cross
        const double h = s - x0.z;
        const double disc = vz2 + two_g * h;
        if (disc < 0.0) break;
        const double tau = 2.0 * h / (vz + std::sqrt(disc));
        if (!(tau > 0.0 && tau < never && t0 + tau <= t1)) break;
        const double half_tau2 = 0.5 * tau * tau;
        record(next, x0.x + v0.x * tau + g.x * half_tau2, x0.y + v0.y * tau + g.y * half_tau2);
    }
}

// Under drag: the free flight's pieces walked once for all its planes (a
// plane_down per plane integrated the path again from its anchor each time:
// 90 % of a run's cost with the caustic's 80 planes). The same pieces and the
// same root per piece as plane_down, so the same crossings to the bit.
template <typename Record>
void TrajectoryRecorder::next_crossings_under_drag(const Piece& p, const std::vector<double>& planes, std::size_t& next,
                                                   Record&& record) const {
    const double max_tau = p.t1 - p.t0;
    drag_->walk(p.t0, p.x0, p.v0, radius_m_[static_cast<std::size_t>(p.grain)], [&](const motion::DragPiece& q) {
        for (; next < planes.size(); ++next) {
            const double tau = drag_->time_to_plane_down(q, q.t0, planes[next]);
            if (!(tau < never)) break;
            const double at = q.t0 + tau;
            if (at - p.t0 > max_tau) return false;  // beyond the flight's end
            record(next, drag_->position(q, at).x, drag_->position(q, at).y);
        }
        return next < planes.size() && q.t1() - p.t0 < max_tau;
    });
}

void TrajectoryRecorder::first_crossing_points(const std::vector<double>& planes, std::vector<PlanePoints>& out) const {
    out.resize(planes.size());
    if (kept_ && std::all_of(planes.begin(), planes.end(), [&](double s) { return plane_index(s).has_value(); })) {
        const std::size_t grains = last_.size();
        for (std::size_t k = 0; k < planes.size(); ++k) {
            const std::size_t plane = *plane_index(planes[k]);
            PlanePoints& o = out[k];
            o.clear();
            if (kept_in_full(plane)) {
                const KeptCrossing* row = kept_full_.data() + full_index_[plane] * grains;
                for (std::size_t g = 0; g < grains; ++g)
                    if (!std::isnan(row[g].time_s))
                        o.emplace_back(row[g].position.x, row[g].position.y, static_cast<std::int64_t>(g));
            } else {
                const KeptPoint* row = kept_points_.data() + plane * grains;
                for (std::size_t g = 0; g < grains; ++g)
                    if (!std::isnan(row[g].x)) o.emplace_back(row[g].x, row[g].y, static_cast<std::int64_t>(g));
            }
        }
        return;
    }
    std::vector<std::size_t> watched(planes.size());
    for (std::size_t k = 0; k < planes.size(); ++k) {
        const auto index = plane_index(planes[k]);
        if (!index || (k > 0 && !(planes[k] > planes[k - 1]))) {  // not watched on drifts, or not ascending
            std::vector<double> x, y;
            std::vector<std::int64_t> g;
            for (std::size_t j = 0; j < planes.size(); ++j) {
                first_crossing_points(planes[j], x, y, g);
                out[j].resize(g.size());
                for (std::size_t i = 0; i < g.size(); ++i) out[j][i] = {x[i], y[i], g[i]};
            }
            return;
        }
        watched[k] = *index;
    }
    for (auto& o : out) o.resize(last_.size());  // PlanePoint's constructor leaves them unset
    std::vector<PlanePoint*> next_free(planes.size());
    for (std::size_t k = 0; k < planes.size(); ++k) next_free[k] = out[k].data();
    std::size_t drift_at = 0;
    for (std::size_t gr = 0; gr + 1 < begin_.size(); ++gr)
        first_points_along_path(gr, planes, watched, drift_at, next_free.data());
    for (std::size_t k = 0; k < planes.size(); ++k)
        out[k].resize(static_cast<std::size_t>(next_free[k] - out[k].data()));
}

std::optional<Crossing> TrajectoryRecorder::first_crossing(std::int64_t grain, double s) const {
    std::optional<Crossing> best;
    // Free flights, in order: the first one that crosses is the earliest free crossing.
    const auto g = static_cast<std::size_t>(grain);
    for (std::size_t k = begin_[g]; k < begin_[g + 1]; ++k) {
        const Piece& p = pieces_[k];
        if (!may_cross(p, s)) continue;
        const motion::DragFlightLaw::PlaneCrossing c = free_crossing(p, s);
        if (c.tau < std::numeric_limits<double>::infinity()) {
            best =
                Crossing{grain, p.t0 + c.tau, c.state.position, c.state.velocity, contacts_before(grain, p.t0 + c.tau)};
            break;
        }
    }
    // Crossings on contact drifts (rare) may come earlier.
    if (const auto plane = plane_index(s)) {
        const auto at = std::lower_bound(drift_crossings_.begin(), drift_crossings_.end(), std::pair{*plane, grain},
                                         [](const DriftCrossing& d, const std::pair<std::size_t, std::int64_t>& key) {
                                             return d.plane != key.first ? d.plane < key.first : d.grain < key.second;
                                         });
        if (at != drift_crossings_.end() && at->plane == *plane && at->grain == grain &&
            (!best || at->time_s < best->time_s))
            best = Crossing{grain, at->time_s, at->position, at->velocity, at->contacts_before};
    }
    return best;
}

}  // namespace dedstream::observe
