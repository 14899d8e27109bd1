#pragma once
// Every grain's path, kept compactly for the work plane (docs/theory/work-plane.md#crossings): its free
// flights (anchor state and end, the flight law gives the rest) and, for the
// short stretches between a contact's onset and the next free flight, the
// crossings of the measurement planes found on the straight drifts the
// stepper reports. After the run, a plane crossing is the first downward
// crossing of z = s along this path: exact on the free flights, and on the
// contact drifts the straight line between two steps.
//
// Planes known in advance (the stand-offs and the caustic's planes) are
// checked on the contact drifts as they are reported; any plane can be asked
// of the free flights afterwards. Memory: one 64-byte piece per free flight
// (1 + 1 per contact per grain), a few bytes per contact.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "dedstream/core/vec3.hpp"

#include "dedstream/motion/drag_flight.hpp"
#include "dedstream/motion/flight_law.hpp"
#include "dedstream/observe/events.hpp"

namespace dedstream::observe {

// A grain's first downward crossing of a plane.
struct Crossing {
    std::int64_t grain = 0;
    double time_s = 0.0;
    Vec3 position;
    Vec3 velocity;
    std::int64_t contacts_before = 0;  // contacts that began before the crossing
};

class TrajectoryRecorder final : public Observer {
public:
    // `planes_m`: the planes to watch on contact drifts (any order).
    // With gas drag (`drag` set) free flights are walked piece by piece from
    // their anchor states (motion/drag_flight.hpp), the engine's own path,
    // and every watched plane's first crossings are kept from one walk of
    // each grain's path (on the engine's pieces as it runs, see
    // follow_engine_pieces; else in finish(), on all cores: core/parallel.hpp): those of
    // `full_planes_m` (watched too: the stand-offs) in full, the others' as
    // points in single precision (within 2^-24 of the coordinate, 1.2e-10 m
    // at 2 mm off the axis: below the path's own error, 1e-9 m a flight).
    TrajectoryRecorder(const motion::FlightLaw& law, std::int64_t grains, std::vector<double> planes_m,
                       std::shared_ptr<const motion::DragFlightLaw> drag = nullptr,
                       std::vector<double> full_planes_m = {});
    ~TrajectoryRecorder() override;
    TrajectoryRecorder(const TrajectoryRecorder&) = delete;
    TrajectoryRecorder& operator=(const TrajectoryRecorder&) = delete;
    // Under drag the watched planes' crossings are found on the engine's own
    // pieces as it hands them over (on_drag_piece), flight by flight while it
    // runs, so that no path is integrated twice; finish() walks the paths of
    // the grains it could not follow so (the reference engine, which has no
    // pieces; a plane at or above a grain's start; a crossing on a drift
    // while a free flight is open, at a wall). Off: all in finish(). The same
    // numbers either way (tests). Set before the recorder joins an ObserverList.
    void follow_engine_pieces(bool on) { online_wanted_ = on && drag_ != nullptr && !planes_.empty(); }
    // Grains whose crossings were all found on the engine's pieces (after finish(): tests, benchmarks).
    std::int64_t followed_online() const { return followed_online_; }
    // Whether a search of a plane's crossings integrates the paths again
    // (gas drag, until finish() has kept the watched planes' crossings; a
    // plane not watched always is).
    bool paths_integrated() const { return drag_ != nullptr && !kept_; }

    void on_grain_inserted(std::int64_t grain, double time_s, const Vec3& position, const Vec3& velocity,
                           double radius_m) override;
    void on_free_flight(std::int64_t grain, double time_s, const Vec3& position, const Vec3& velocity) override;
    void on_contact_began(const ContactRecord& c) override;
    void on_contact_motion(std::int64_t grain, double t0_s, const Vec3& x0, double t1_s, const Vec3& x1) override;
    bool wants_contact_motion() const override { return true; }
    void on_drag_piece(std::int64_t grain, const motion::DragPiece& piece, double flight_ends_after_s) override;
    bool wants_drag_pieces() const override { return online_wanted_; }
    void on_grain_left(std::int64_t grain, double time_s, const Vec3& position, const Vec3& velocity) override;

    std::int64_t grains() const { return static_cast<std::int64_t>(entry_time_s_.size()); }
    bool inserted(std::int64_t grain) const { return entry_time_s_[static_cast<std::size_t>(grain)] >= 0.0; }
    double entry_time_s(std::int64_t grain) const { return entry_time_s_[static_cast<std::size_t>(grain)]; }
    double radius_m(std::int64_t grain) const { return radius_m_[static_cast<std::size_t>(grain)]; }

    // Called once after the run, before any crossing is asked for: lays every
    // grain's free flights out one after the other (in time order) and
    // indexes the crossings found on contact drifts.
    void finish();
    // The first downward crossing of z = s, if the grain made one. Planes
    // not given to the constructor are found on free flights only.
    std::optional<Crossing> first_crossing(std::int64_t grain, double s) const;
    // Calls f(grain, time, position, velocity) for the first downward
    // crossing of z = s of every grain that made one, in the order of grains
    // (a plane's crossings in one pass, cheaper than first_crossing per grain).
    template <typename F>
    void for_each_first_crossing(double s, F&& f) const;
    // The same, for the crossing points alone, into x, y and grain (the
    // caustic's many planes: no velocity, no time, no callback).
    void first_crossing_points(double s, std::vector<double>& x, std::vector<double>& y,
                               std::vector<std::int64_t>& grain) const;
    // The crossing points of many planes at once (the caustic's): out[k]
    // holds those of planes[k], exactly as first_crossing_points(planes[k])
    // gives them, in one pass over each grain's path. `planes` ascending.
    struct PlanePoint {
        PlanePoint() {}  // left unset: the caustic's buffers are sized for every grain, then filled (no memset)
        PlanePoint(double x_m, double y_m, std::int64_t g) : x(x_m), y(y_m), grain(g) {}
        double x, y;
        std::int64_t grain;
    };
    using PlanePoints = std::vector<PlanePoint>;  // in the order of grains
    void first_crossing_points(const std::vector<double>& planes, std::vector<PlanePoints>& out) const;
    // Contacts of a grain that began before time t.
    std::int64_t contacts_before(std::int64_t grain, double t) const;

private:
    struct Piece {  // a free flight from (t0, x0, v0) until t1
        double t0, t1;
        Vec3 x0, v0;
        std::int64_t grain;
        // After finish(): for a path moving down throughout (vz >= 0 at t0, with
        // g >= 0), the planes it can cross downward lie in (z0, z_end]; others
        // are checked in full. NaN: check in full.
        double z_end;
    };
    // Whether a piece can cross plane s at all (a cheap reject before the root).
    static bool may_cross(const Piece& p, double s) { return std::isnan(p.z_end) || (s > p.x0.z && s <= p.z_end); }
    struct DriftCrossing {
        std::int64_t grain;
        std::size_t plane;  // index into planes_
        double time_s;
        Vec3 position, velocity;
        std::int64_t contacts_before;
    };
    void close_free_flight(std::int64_t grain, double t, bool by_onset = false);
    // The time of grain's first downward crossing of z = s on its free flights (infinite if none), and the state there.
    double first_free_crossing(std::size_t grain, double s, motion::FlightState& state) const;
    // One grain's first downward crossing of z = s on its free flights (time
    // and point), merged with drift crossing `drift` if it is earlier.
    bool first_point(std::size_t grain, double s, const DriftCrossing* drift, double& px, double& py) const;
    void first_points_along_path(std::size_t grain, const std::vector<double>& planes,
                                 const std::vector<std::size_t>& watched, std::size_t& drift_at,
                                 PlanePoint** next_free) const;
    bool falls_throughout(const Piece& p) const;
    template <typename Record>
    void next_crossings_falling(const Piece& p, const std::vector<double>& planes, std::size_t& next,
                                Record&& record) const;
    template <typename Record>
    void next_crossings_under_drag(const Piece& p, const std::vector<double>& planes, std::size_t& next,
                                   Record&& record) const;
    // The first downward crossing of z = s on a free flight before its end: tau (infinite if none) and state.
    motion::DragFlightLaw::PlaneCrossing free_crossing(const Piece& p, double s) const {
        if (drag_)
            return drag_->plane_down(p.t0, p.x0, p.v0, radius_m_[static_cast<std::size_t>(p.grain)], s, p.t1 - p.t0);
        const double tau = law_.time_to_plane_down(p.x0, p.v0, s);
        if (!(tau < std::numeric_limits<double>::infinity() && p.t0 + tau <= p.t1)) return {};
        return {tau, law_.advance(p.x0, p.v0, tau)};
    }
    Vec3 free_position(const Piece& p, double tau) const {
        if (drag_) return drag_->advance(p.t0, p.x0, p.v0, radius_m_[static_cast<std::size_t>(p.grain)], tau).position;
        return law_.advance_position(p.x0, p.v0, tau);
    }
    void check_drift(std::int64_t grain, double t0, const Vec3& x0, double t1, const Vec3& x1);
    std::optional<std::size_t> plane_index(double s) const;

    // Under drag the free flight's end at a contact's onset is not integrated
    // while the engine runs (an integration from the flight's anchor: a sixth
    // of a run with the jets) but in finish(), with the drift from it to the
    // grain's first step in contact: the same crossings, found later.
    struct DeferredOnsetDrift {
        std::int64_t grain;
        std::size_t piece;  // the free flight the onset ended (index into pieces_ while recording)
        double onset_time_s, t1_s;
        Vec3 x1;  // where the grain was at t1_s, the start of its first reported drift in contact
    };
    void onset_drift(std::int64_t grain, double t1, const Vec3& x1);
    void resolve_deferred_onsets();
    // The watched planes' first crossings under drag, kept by finish().
    struct KeptCrossing {
        double time_s;  // NaN: no crossing
        Vec3 position, velocity;
    };
    struct KeptPoint {
        float x, y;  // NaN: no crossing
    };
    void keep_first_crossings();
    void keep_first_crossings_of(std::size_t grain);
    void allocate_kept();
    void clear_kept_rows(std::size_t grain);
    // A watched plane's first crossing into the kept tables.
    void keep(std::size_t grain, std::size_t plane, double time_s, const Vec3& position, const Vec3& velocity) {
        const std::size_t grains = last_.size();
        if (kept_in_full(plane))
            kept_full_[full_index_[plane] * grains + grain] = {time_s, position, velocity};
        else
            kept_points_[plane * grains + grain] = {static_cast<float>(position.x), static_cast<float>(position.y)};
    }
    // One piece q of a free flight anchored at t0 through the planes from
    // `next` on, keeping their crossings: whether the walk goes on to the
    // next piece (keep_first_crossings_of's walk, max_tau the flight's length).
    bool walk_piece(std::size_t grain, const motion::DragPiece& q, double t0, double max_tau, std::size_t& next);
    // The same while the flight's length is known only to be at least
    // sure_tau: what is certain is kept, the rest waits for the flight's end.
    enum class PieceWalk : std::uint8_t { goes_on, ends, unsure_crossing, unsure_end };
    PieceWalk walk_piece_before(std::size_t grain, const motion::DragPiece& q, double t0, double sure_tau,
                                std::size_t& next);

    // ---- following the engine's pieces (on_drag_piece) ----
    enum class Online : std::uint8_t { untried, on, off };  // per grain: followed, or left to finish()
    // The open flight's walk: going on piece by piece, waiting for the
    // flight's end from a piece on (deferred) or to know whether it goes on
    // past a walked piece (check_pending), or over.
    enum class Walk : std::uint8_t { walking, deferred, check_pending, done };
    struct OpenFlight {
        // The pieces that may matter at the flight's end: from one the walk
        // was unsure of on, the candidates for the onset's piece, and the
        // last one handed over (to go on from; `spare_back` if only for that).
        std::vector<motion::DragPiece> tail;
        std::size_t walk_from = 0;  // deferred: tail[walk_from...] are still to walk
        double check_t1 = 0.0;      // check_pending: the end of the piece that decides
        std::uint32_t pieces = 0;   // handed over so far
        // The latest end the hand-overs promised (flight_ends_after_s - t0): a flight that ends before it
        // broke the engine's promise, and is walked in finish() instead (its rows kept so far dropped).
        double promised_tau = -std::numeric_limits<double>::infinity();
        bool spare_back = false;
    };
    void begin_online_flight(std::size_t grain, const Vec3& x0);
    bool end_online_flight(std::size_t grain, double t1, bool by_onset);
    void take_drift_crossing(std::size_t grain, const DriftCrossing& c, double drift_end_s);
    void stop_following(std::size_t grain);
    // Whether all of the grain's crossings were kept on the engine's pieces (its flights all ended).
    bool followed(std::size_t grain) const {
        return !online_.empty() && online_[grain] == Online::on && open_flight_[grain] < 0;
    }
    // A watched plane's first crossing of one grain as for_each_first_crossing finds it: the first
    // free flight that crosses, or an earlier drift crossing (drifts: the grain's, in time order).
    bool first_crossing_with_state(std::size_t grain, std::size_t plane, const std::size_t* drifts,
                                   std::size_t drift_count, KeptCrossing& out) const;
    bool kept_in_full(std::size_t plane) const { return full_index_[plane] != no_index; }
    static constexpr std::size_t no_index = static_cast<std::size_t>(-1);

    motion::FlightLaw law_;
    std::shared_ptr<const motion::DragFlightLaw> drag_;
    std::vector<double> planes_;  // sorted
    std::vector<double> entry_time_s_;
    std::vector<double> radius_m_;
    std::vector<std::int32_t> last_;           // per grain: its last piece while recording, -1 if none
    std::vector<std::size_t> begin_;           // after finish(): grain g's pieces are [begin_[g], begin_[g + 1])
    std::vector<std::uint8_t> open_;           // per grain: its last piece is a free flight still open
    std::vector<std::uint8_t> onset_pending_;  // per grain: contact began, its partial drift not yet checked
    std::vector<Vec3> onset_position_;         // where the free flight ended at the onset
    std::vector<double> onset_time_;
    std::vector<Piece> pieces_;
    std::vector<std::vector<double>> onsets_;  // per grain: contact onset times, in order
    std::vector<DriftCrossing> drift_crossings_;
    std::vector<std::uint32_t> next_plane_;    // per grain: the first plane below it at its last drift (a hint)
    std::vector<std::size_t> drift_by_grain_;  // after finish(): drift_crossings_ indices by grain, then time
    std::vector<std::size_t> drift_begin_;  // after finish(): grain g's are drift_by_grain_[drift_begin_[g], [g + 1])
    std::vector<DeferredOnsetDrift> deferred_onsets_;
    std::vector<std::uint8_t> onset_known_;  // per grain: onset_position_ holds its last onset (drag)
    std::vector<std::size_t> full_index_;    // per watched plane: its row in kept_full_, or no_index
    bool kept_ = false;                      // finish() kept the watched planes' crossings (drag only)
    std::vector<KeptCrossing> kept_full_;    // [row * grains + grain]
    std::vector<KeptPoint> kept_points_;     // [plane * grains + grain], planes not kept in full
    bool online_wanted_ = false;
    std::vector<Online> online_;             // per grain
    std::vector<Walk> walk_;                 // per grain: its open flight's walk
    std::vector<std::uint32_t> next_kept_;   // per grain followed: the watched planes crossed so far
    std::vector<std::int32_t> open_flight_;  // per grain: its OpenFlight while one is open, else -1
    std::vector<OpenFlight> open_flights_;   // reused: as many as grains in flight at once
    std::vector<std::int32_t> free_flights_;
    std::int64_t followed_online_ = 0;
};

template <typename F>
void TrajectoryRecorder::for_each_first_crossing(double s, F&& f) const {
    if (const auto plane = plane_index(s); kept_ && plane && kept_in_full(*plane)) {
        const auto n = static_cast<std::size_t>(grains());
        const KeptCrossing* row = kept_full_.data() + full_index_[*plane] * n;
        for (std::size_t g = 0; g < n; ++g)
            if (!std::isnan(row[g].time_s))
                f(static_cast<std::int64_t>(g), row[g].time_s, row[g].position, row[g].velocity);
        return;
    }
    // This plane's drift crossings, sorted by grain (finish() sorted them by plane, grain, time).
    auto drift = drift_crossings_.end(), drift_end = drift_crossings_.end();
    if (const auto plane = plane_index(s)) {
        drift = std::lower_bound(drift_crossings_.begin(), drift_crossings_.end(), *plane,
                                 [](const DriftCrossing& d, std::size_t p) { return d.plane < p; });
        drift_end = std::upper_bound(drift, drift_crossings_.end(), *plane,
                                     [](std::size_t p, const DriftCrossing& d) { return p < d.plane; });
    }
    const auto n = static_cast<std::int64_t>(last_.size());
    for (std::int64_t g = 0; g < n; ++g) {
        double best_t = std::numeric_limits<double>::infinity();
        const Piece* best_piece = nullptr;
        motion::FlightState best_state{};
        for (std::size_t k = begin_[static_cast<std::size_t>(g)]; k < begin_[static_cast<std::size_t>(g) + 1]; ++k) {
            const Piece& p = pieces_[k];
            if (!may_cross(p, s)) continue;
            const motion::DragFlightLaw::PlaneCrossing c = free_crossing(p, s);
            if (c.tau < std::numeric_limits<double>::infinity()) {
                best_t = p.t0 + c.tau;
                best_piece = &p;
                best_state = c.state;
                break;
            }
        }
        while (drift != drift_end && drift->grain < g) ++drift;
        if (drift != drift_end && drift->grain == g && drift->time_s < best_t) {
            f(g, drift->time_s, drift->position, drift->velocity);
        } else if (best_piece) {
            f(g, best_t, best_state.position, best_state.velocity);
        }
    }
}

}  // namespace dedstream::observe
