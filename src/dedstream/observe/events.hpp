#pragma once
// What an engine reports while it runs. Engines produce these events; observers
// consume them and never reach into an engine (the LAMMPS "fix"/"compute" split).
#include <cstdint>
#include <vector>

#include "dedstream/core/vec3.hpp"

namespace dedstream::motion {
struct DragPiece;
}

namespace dedstream::observe {

// One contact between two grains, from the onset of overlap to its end.
struct ContactRecord {
    std::int64_t grain_i = 0, grain_j = 0;  // global grain numbers, grain_i < grain_j
    double onset_time_s = 0.0;
    Vec3 point;  // contact point at onset
    Vec3 velocity_before_i, velocity_before_j;
    double end_time_s = 0.0;
    Vec3 velocity_after_i, velocity_after_j;
    Vec3 spin_after_i, spin_after_j;
    double max_overlap_m = 0.0;
    double normal_impulse_n_s = 0.0;  // integral of |F_N| dt
    Vec3 tangential_impulse_n_s;      // integral of F_S dt (on i)
    std::int64_t steps = 0;           // steps with overlap
    bool sliding = false;             // the Coulomb cap was reached at some step
    bool ended_by_exit = false;       // a grain left the domain while in contact
    // How many of the two grains had rebounded from the work piece before the
    // onset (0 without a substrate).
    std::int32_t rebounded_grains = 0;

    double rebound_i_deg() const;
    double rebound_j_deg() const;
    double duration_s() const { return end_time_s - onset_time_s; }
};

// What became of a grain at one impact on the work piece
// (docs/theory/work-piece.md#melt-pool-and-outcomes).
enum class WallOutcome : std::uint8_t { rebounded, landed, caught };

// One impact of a grain on the work piece, from the onset of overlap to its
// end (an absorbed or caught grain ends at its onset).
struct WallImpact {
    std::int64_t grain = 0;
    std::int32_t impact = 1;  // this grain's 1st, 2nd, ... impact
    double onset_time_s = 0.0, end_time_s = 0.0;
    Vec3 point;  // on the wall, at onset
    Vec3 velocity_before, velocity_after;
    double radius_m = 0.0;
    double max_overlap_m = 0.0;
    std::int64_t steps = 0;
    bool sliding = false;  // the Coulomb cap was reached at some step
    WallOutcome outcome = WallOutcome::rebounded;
};

class Observer {
public:
    virtual ~Observer() = default;
    // A grain entered: its entry time, its state on the outlet disc, its radius.
    virtual void on_grain_inserted(std::int64_t /*grain*/, double /*time_s*/, const Vec3& /*position*/,
                                   const Vec3& /*velocity*/, double /*radius_m*/) {}
    virtual void on_contact_began(const ContactRecord& /*partial*/) {}
    virtual void on_contact_ended(const ContactRecord& /*complete*/) {}
    virtual void on_grain_left(std::int64_t /*grain*/, double /*time_s*/, const Vec3& /*position*/,
                               const Vec3& /*velocity*/) {}
    // An impact on the work piece ended (a landed or caught grain then leaves:
    // on_grain_left follows, at the instant it landed).
    virtual void on_wall_impact(const WallImpact& /*impact*/) {}
    // An event-driven engine puts a grain into free flight (on entry, or when
    // its contacts end): its state at that instant defines its parabola.
    virtual void on_free_flight(std::int64_t /*grain*/, double /*time_s*/, const Vec3& /*position*/,
                                const Vec3& /*velocity*/) {}
    // A grain in contact (or released at the end of this step) moved on the
    // straight line from (t0, x0) to (t1, x1): one step's drift. Between its
    // contact's onset and the start of its next free flight a grain moves
    // only by these.
    virtual void on_contact_motion(std::int64_t /*grain*/, double /*t0_s*/, const Vec3& /*x0*/, double /*t1_s*/,
                                   const Vec3& /*x1*/) {}
    // Whether this observer uses on_contact_motion: the stepper reports the
    // drifts only if someone does (they cost a few percent of a dense run).
    virtual bool wants_contact_motion() const { return false; }
    // Under gas drag, a piece of a free flight's path (motion/drag_flight.hpp)
    // that the engine is done with: its flight's pieces from the anchor on, in
    // time order, each once, after the flight's on_free_flight (the fast
    // engine: those it skips at the start, those a renewal drops, those held
    // when it lets the path go). The flight ends (its next event for this
    // grain: a contact's onset, a new free flight, the grain leaving) at or
    // after `flight_ends_after_s`. Pieces may come after the flight has ended.
    virtual void on_drag_piece(std::int64_t /*grain*/, const motion::DragPiece& /*piece*/,
                               double /*flight_ends_after_s*/) {}
    // Whether this observer uses on_drag_piece: the engine reports the pieces only if someone does.
    virtual bool wants_drag_pieces() const { return false; }
};

// Fans one event stream out to several observers, in order.
class ObserverList final : public Observer {
public:
    void add(Observer& o) {
        observers_.push_back(&o);
        if (o.wants_contact_motion()) motion_observers_.push_back(&o);
        if (o.wants_drag_pieces()) piece_observers_.push_back(&o);
    }
    bool wants_contact_motion() const override { return !motion_observers_.empty(); }
    bool wants_drag_pieces() const override { return !piece_observers_.empty(); }
    void on_grain_inserted(std::int64_t g, double t, const Vec3& p, const Vec3& v, double r) override {
        for (auto* o : observers_) o->on_grain_inserted(g, t, p, v, r);
    }
    void on_contact_began(const ContactRecord& c) override {
        for (auto* o : observers_) o->on_contact_began(c);
    }
    void on_contact_ended(const ContactRecord& c) override {
        for (auto* o : observers_) o->on_contact_ended(c);
    }
    void on_grain_left(std::int64_t g, double t, const Vec3& p, const Vec3& v) override {
        for (auto* o : observers_) o->on_grain_left(g, t, p, v);
    }
    void on_free_flight(std::int64_t g, double t, const Vec3& p, const Vec3& v) override {
        for (auto* o : observers_) o->on_free_flight(g, t, p, v);
    }
    void on_wall_impact(const WallImpact& w) override {
        for (auto* o : observers_) o->on_wall_impact(w);
    }
    void on_contact_motion(std::int64_t g, double t0, const Vec3& x0, double t1, const Vec3& x1) override {
        for (auto* o : motion_observers_) o->on_contact_motion(g, t0, x0, t1, x1);
    }
    void on_drag_piece(std::int64_t g, const motion::DragPiece& p, double ends_after) override {
        for (auto* o : piece_observers_) o->on_drag_piece(g, p, ends_after);
    }

private:
    std::vector<Observer*> observers_;
    std::vector<Observer*> motion_observers_;  // those that want on_contact_motion
    std::vector<Observer*> piece_observers_;   // those that want on_drag_piece
};

}  // namespace dedstream::observe
