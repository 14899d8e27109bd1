#pragma once
// The geometry of free flight under uniform gravity: the kernels behind
// motion::FlightLaw (flight_law.hpp), which is what the rest of the library
// calls. In the frame that falls with gravity, X(t) = x(t) - g t^2 / 2, every
// free grain moves on a straight line X(t) = P + U t, so exits, crossings and
// touches are roots of linear or quadratic equations, computed exactly.
//
// `acceleration_bound` in earliest_touch is where a further smooth force (a
// one-way carrier-gas drag, say) enters: paths then depart from the lines by
// at most a t^2 / 2, and the prediction becomes a safe lower bound to be
// re-checked. It is zero for the paper's model, where predictions are exact.
#include <limits>

#include "dedstream/core/vec3.hpp"
#include "dedstream/motion/box.hpp"

namespace dedstream::motion {

struct FreeFlight {
    Vec3 P;  // falling-frame position at t = 0
    Vec3 U;  // falling-frame velocity (constant)

    static FreeFlight from_state(double t, const Vec3& x, const Vec3& v, const Vec3& g) {
        const Vec3 U = v - g * t;
        const Vec3 X = x - g * (0.5 * t * t);
        return {X - U * t, U};
    }
    Vec3 frame_position(double t) const { return P + U * t; }
    Vec3 position(double t, const Vec3& g) const { return P + U * t + g * (0.5 * t * t); }
    Vec3 velocity(double t, const Vec3& g) const { return U + g * t; }
};

// Two free flights side by side, lane by lane, with their grains' radii: how
// the fast engine's cells hold their grains' lines, so that a touch
// prediction's reject runs on two pairs at once (GCC and Clang's vector
// extension; SSE2 on x86-64: IEEE operations lane by lane, the roundings of
// the scalar code). Plain arrays, loaded as vectors: a lane picked at run
// time is then one load or store, not a vector through the stack.
struct FlightPair {
    using Lanes = double __attribute__((vector_size(16)));
    alignas(16) double Px[2] = {}, Py[2] = {}, Pz[2] = {}, Ux[2] = {}, Uy[2] = {}, Uz[2] = {}, radius[2] = {};

    static Lanes load(const double (&lanes)[2]) {
        Lanes v;
        __builtin_memcpy(&v, lanes, sizeof v);
        return v;
    }
    FreeFlight flight(int lane) const { return {{Px[lane], Py[lane], Pz[lane]}, {Ux[lane], Uy[lane], Uz[lane]}}; }
    void set(int lane, const FreeFlight& f, double r) {
        Px[lane] = f.P.x, Py[lane] = f.P.y, Pz[lane] = f.P.z;
        Ux[lane] = f.U.x, Uy[lane] = f.U.y, Uz[lane] = f.U.z;
        radius[lane] = r;
    }
};

// How long after the state (x, v) the parabola first leaves the box; infinity
// if it never does.
double time_to_exit(const Vec3& x, const Vec3& v, const Vec3& g, const DomainBox& box);

// When y(tau) = y0 + v tau + a tau^2 / 2 next leaves the interval [lo, hi]
// moving outwards: through hi moving up (side +1) or through lo moving down
// (side -1); tau = infinity if never. A start on or beyond a wall, heading
// out, leaves at tau = 0. (A cell crossing along gravity: y is a cell
// coordinate, monotonic pieces either side of the turning point.)
struct IntervalExit {
    double tau;
    int side;
};
IntervalExit leave_interval(double y0, double v, double a, double lo, double hi);

// The earliest time >= 0 from now at which two free grains, whose falling-frame
// separation is d and relative velocity w, can touch (|d| = R); negative if
// never. With acceleration_bound > 0 the answer is a safe lower bound (re-check
// at that time), not the touch itself.
double earliest_touch(const Vec3& d, const Vec3& w, double contact_distance, double acceleration_bound = 0.0);

}  // namespace dedstream::motion
