#pragma once
// The one owner of motion between contacts (as DynamO's Dynamics own
// streaming, touch roots and wall crossings).
//
// A free grain is one on which no contact acts. Today its only force is
// uniform gravity, so its path is an exact parabola; in the frame that falls
// with gravity, X(t) = x(t) - g t^2 / 2, it is a straight line X = P + U t
// (FreeFlight). Everything that moves a free grain or looks ahead along its
// path goes through a FlightLaw: the engines (entry, exit, cell crossings,
// touch predictions, the hand-over to and from the time stepper), the inflow
// (overlaps with grains just emitted) and the observers that follow grains
// between events. Nothing else writes x + v t + g t^2 / 2.
//
// A further smooth force (one-way gas drag) makes paths curves: it is one more
// law here plus a motion::BodyForce for the time stepper. Its predictions are
// then conservative: touch_after() returns a safe lower bound (re-check at that
// instant) instead of the touch, from acceleration_bound().
#include <cmath>
#include <limits>

#include "dedstream/core/vec3.hpp"
#include "dedstream/model/case.hpp"
#include "dedstream/motion/box.hpp"
#include "dedstream/motion/free_flight.hpp"

namespace dedstream::motion {

struct FlightState {
    Vec3 position;
    Vec3 velocity;
};

// Where and how a free path leaves a box of a frame moving through the lab:
// the time from now, the axis (0, 1, 2; -1 if never) and the side (+1 through
// the upper wall, -1 through the lower).
struct CellExit {
    double tau = std::numeric_limits<double>::infinity();
    int axis = -1;
    int side = +1;
};

class FlightLaw {
public:
    explicit FlightLaw(const Vec3& gravity_m_s2) : gravity_(gravity_m_s2) {}
    // The law of a case's free grains: standard gravity along +z (docs/theory/frame.md#frame).
    static FlightLaw of(const model::Case& c);

    const Vec3& gravity() const { return gravity_; }
    // Bound on any free grain's acceleration beyond uniform gravity (zero
    // here: predictions are exact, not bounds).
    double acceleration_bound() const { return 0.0; }

    // ---- states along a path ----
    // The path through (x, v) at time t.
    FreeFlight start(double t, const Vec3& x, const Vec3& v) const { return FreeFlight::from_state(t, x, v, gravity_); }
    Vec3 position(const FreeFlight& f, double t) const { return f.position(t, gravity_); }
    Vec3 velocity(const FreeFlight& f, double t) const { return f.velocity(t, gravity_); }
    // The state a time tau after (x, v), without building a path.
    FlightState advance(const Vec3& x, const Vec3& v, double tau) const {
        return {x + v * tau + gravity_ * (0.5 * tau * tau), v + gravity_ * tau};
    }
    Vec3 advance_position(const Vec3& x, const Vec3& v, double tau) const {
        return x + v * tau + gravity_ * (0.5 * tau * tau);
    }
    Vec3 advance_velocity(const Vec3& v, double tau) const { return v + gravity_ * tau; }

    // ---- the falling frame, where free paths are lines ----
    Vec3 to_falling_frame(const Vec3& x, double t) const { return x - gravity_ * (0.5 * t * t); }
    Vec3 falling_frame_position(const FreeFlight& f, double t) const { return f.frame_position(t); }

    // ---- the leapfrog's grid (t_k = k dt, velocities at half steps) ----
    // The half-step velocity v(t - dt/2) a free grain has on the grid at t.
    Vec3 half_step_velocity(const FreeFlight& f, double t, double dt) const { return velocity(f, t - 0.5 * dt); }
    // The velocity at t of a grain that is free from t on, given the
    // half-step velocity the stepper holds for it.
    Vec3 velocity_from_half_step(const Vec3& half_step_velocity, double dt) const {
        return half_step_velocity + gravity_ * (0.5 * dt);
    }

    // ---- looking ahead ----
    // How long after the state (x, v) the path next crosses the plane z = s
    // moving down (+z), at tau > 0; infinity if it never does (it stays
    // above the plane, or below it).
    double time_to_plane_down(const Vec3& x, const Vec3& v, double s) const {
        constexpr double never = std::numeric_limits<double>::infinity();
        // z(tau) = z + vz tau + g tau^2 / 2 = s; with g > 0 along +z the
        // downward crossing is the later root (z - s changes sign from - to + there).
        const double h = s - x.z, vz = v.z, g = gravity_.z;
        if (g == 0.0) return (vz > 0.0 && h > 0.0) ? h / vz : never;
        const double disc = vz * vz + 2.0 * g * h;
        if (disc < 0.0) return never;
        const double root = std::sqrt(disc);
        // The later root (for g > 0), written without cancellation.
        double tau;
        if (g > 0.0)
            tau = vz >= 0.0 ? 2.0 * h / (vz + root) : (root - vz) / g;
        else  // gravity pointing up: the earlier of the roots where z rises through s
            tau = vz > 0.0 ? 2.0 * h / (vz + root) : never;
        return tau > 0.0 ? tau : never;
    }
    // How long after t_now the path first leaves the box (infinity if never).
    double time_to_exit(const FreeFlight& f, double t_now, const DomainBox& box) const {
        return motion::time_to_exit(position(f, t_now), velocity(f, t_now), gravity_, box);
    }
    // When the path next leaves the box [lo, lo + edge) of a frame moving
    // through the lab at `drift`, in which it is a line across gravity and a
    // parabola along it.
    CellExit leave_cell(const FreeFlight& f, double t_now, const Vec3& lo, const Vec3& edge, const Vec3& drift) const;
    // The earliest time s >= 0 after t_now at which two free grains can touch
    // (centres `contact_distance` apart); negative if never. Exact here: a
    // line in the falling frame, with cheap rejects for the many pairs that
    // recede or pass by.
    double touch_after(const FreeFlight& fi, const FreeFlight& fj, double t_now, double contact_distance) const {
        const Vec3 w = fj.U - fi.U;
        const Vec3 d = (fj.P - fi.P) + w * t_now;
        const double b = dot(d, w);
        const double c = norm2(d) - contact_distance * contact_distance;
        // Apart now, and receding or passing by. Without branches: which way a neighbour goes is a coin
        // toss, and a mispredicted branch costs more than the reject.
        const bool apart = c > 0.0, receding = b >= 0.0, passing_by = b * b < norm2(w) * c;
        if (apart & (receding | passing_by)) return -1.0;
        return earliest_touch(d, w, contact_distance, acceleration_bound());
    }
    // touch_after's reject for grain i (radius ri) against both lanes of a
    // pair at once: bit l is set when lane l is not rejected at once (its
    // touch_after may find a touch). The same operations in the same order as
    // touch_after's, so the two never disagree.
    [[gnu::always_inline]] static unsigned touch_candidates(const FreeFlight& fi, double ri, const FlightPair& j,
                                                            double t_now) {
        using L = FlightPair::Lanes;
        const L Ux = FlightPair::load(j.Ux), Uy = FlightPair::load(j.Uy), Uz = FlightPair::load(j.Uz);
        const L wx = Ux - fi.U.x, wy = Uy - fi.U.y, wz = Uz - fi.U.z;
        const L dx = (FlightPair::load(j.Px) - fi.P.x) + wx * t_now,
                dy = (FlightPair::load(j.Py) - fi.P.y) + wy * t_now,
                dz = (FlightPair::load(j.Pz) - fi.P.z) + wz * t_now;
        const L b = dx * wx + dy * wy + dz * wz;
        const L reach = ri + FlightPair::load(j.radius);
        const L c = (dx * dx + dy * dy + dz * dz) - reach * reach;
        const auto rejected = (c > 0.0) & ((b >= 0.0) | (b * b < (wx * wx + wy * wy + wz * wz) * c));
        return (rejected[0] ? 0u : 1u) | (rejected[1] ? 0u : 2u);
    }
    // Which lanes of a pair overlap a sphere of radius r at falling-frame
    // position X at time t (bit l: lane l), as |P + U t - X| < r + r_l,
    // the scalar test's operations lane by lane.
    [[gnu::always_inline]] static unsigned overlapping(const FlightPair& j, const Vec3& X, double r, double t) {
        using L = FlightPair::Lanes;
        const L dx = (FlightPair::load(j.Px) + FlightPair::load(j.Ux) * t) - X.x,
                dy = (FlightPair::load(j.Py) + FlightPair::load(j.Uy) * t) - X.y,
                dz = (FlightPair::load(j.Pz) + FlightPair::load(j.Uz) * t) - X.z;
        const L reach = r + FlightPair::load(j.radius);
        const auto inside = (dx * dx + dy * dy + dz * dz) < reach * reach;
        return (inside[0] ? 1u : 0u) | (inside[1] ? 2u : 0u);
    }

private:
    Vec3 gravity_;
};

}  // namespace dedstream::motion
