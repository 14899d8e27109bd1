#pragma once
// Free flight under gravity and a one-way gas drag (motion/drag.hpp): no
// longer a parabola, so the path is integrated and kept as pieces.
//
// A piece covers [t0, t0 + h] with the quintic Hermite interpolant of the
// states (position, velocity, acceleration) at its ends: C2 along the path,
// evaluated in closed form, and its crossings of planes and cell walls are
// found exactly (to 1e-13 of the piece: quintic.hpp, Bernstein subdivision
// and Newton). The ends come from an adaptive Dormand-Prince 5(4) step, or
// Hairer's DOP853 (gas.integrator; motion/dop853.hpp), either with per-step
// error below 1e-11 m and 1e-8 m/s and a step ending just past a kink of the
// flow, or from the closed form for Stokes drag in a uniform gas
// (exponential relaxation). A path is a pure function of its anchor state and
// radius: every piece follows from the previous one alone, so an engine that
// renews pieces as time goes on and an observer that walks them from the
// anchor see the same path. Error against the exact solution: below 1e-9 m
// over a flight (tests/motion/drag_flight_test.cpp, against scipy).
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "dedstream/core/vec3.hpp"
#include "dedstream/motion/box.hpp"
#include "dedstream/motion/drag.hpp"
#include "dedstream/motion/flight_law.hpp"

namespace dedstream::motion {

struct DragPiece {
    double t0 = 0.0, h = 0.0;
    double c[3][6] = {};  // per axis, position = sum c_k s^k with s = (t - t0) / h in [0, 1]
    double h_next = 0.0;  // the step the controller proposes after this piece
    Vec3 a_end;           // x'' at the end, as the step computed it: the next step's first stage (FSAL)
    double radius_m = 0.0;
    std::uint32_t index = 0;  // pieces since the anchor

    double t1() const { return t0 + h; }
};

// Where a path's acceleration x'' (gravity included) stays over a stretch of
// it: per axis [lo, hi]. Empty (lo > hi) until something is included.
struct AccelerationBox {
    Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity()};
    Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
            -std::numeric_limits<double>::infinity()};

    void include(const AccelerationBox& b);
    Vec3 centre() const { return (lo + hi) * 0.5; }
    Vec3 half_extent() const { return (hi - lo) * 0.5; }
};

class DragFlightLaw {
public:
    DragFlightLaw(const Vec3& gravity_m_s2, Drag drag, double max_grain_speed_m_s, double min_radius_m,
                  double max_radius_m, model::Integrator integrator = model::Integrator::dopri5);

    const Vec3& gravity() const { return gravity_; }
    const Drag& drag() const { return drag_; }
    // Bound on |x'' - g| along any free path (pieces included): what the
    // fast engine's touch predictions assume. Checked on every piece made.
    double acceleration_bound() const { return acceleration_bound_; }
    Vec3 acceleration(const Vec3& x, const Vec3& v, double radius_m) const {
        return gravity_ + drag_.acceleration(x, v, radius_m);
    }

    // ---- pieces ----
    DragPiece first_piece(double t, const Vec3& x, const Vec3& v, double radius_m) const;
    DragPiece next_piece(const DragPiece& p) const;
    Vec3 position(const DragPiece& p, double t) const;
    Vec3 velocity(const DragPiece& p, double t) const;
    // A box holding the piece's x'' over the whole piece: the convex hull of
    // the Bernstein coefficients of each axis's cubic, so never too small.
    AccelerationBox acceleration_box(const DragPiece& p) const;
    // A box holding x_q'' - x_p'' over [ta, tb], a stretch both pieces cover:
    // the hull of the difference of their cubics there, so that the curving
    // two neighbours share (the same gas, nearly the same velocity) cancels.
    AccelerationBox relative_acceleration_box(const DragPiece& p, const DragPiece& q, double ta, double tb) const;
    // Within the piece only: the first time from t_now (as tau, infinity if
    // not before the piece ends) at which the path leaves [lo, lo + edge) of
    // a frame drifting at `drift`, and which wall.
    CellExit leave_cell(const DragPiece& p, double t_now, const Vec3& lo, const Vec3& edge, const Vec3& drift) const;
    double time_to_exit(const DragPiece& p, double t_now, const DomainBox& box) const;
    // First downward crossing of z = s within the piece after t_now (tau, or infinity).
    double time_to_plane_down(const DragPiece& p, double t_now, double s) const;

    // ---- from a state, walking the pieces (observers) ----
    FlightState advance(double t, const Vec3& x, const Vec3& v, double radius_m, double tau) const;
    // The first downward crossing of z = s within max_tau of (t, x, v): tau and state, tau infinite if none.
    struct PlaneCrossing {
        double tau = std::numeric_limits<double>::infinity();
        FlightState state;
    };
    PlaneCrossing plane_down(double t, const Vec3& x, const Vec3& v, double radius_m, double s, double max_tau) const;

    // Calls on_piece(p) for the pieces of the path from (t, x, v), in order,
    // until it returns false: one integration for many questions along a path.
    template <typename OnPiece>
    void walk(double t, const Vec3& x, const Vec3& v, double radius_m, OnPiece&& on_piece) const {
        DragPiece p = first_piece(t, x, v, radius_m);
        while (on_piece(static_cast<const DragPiece&>(p))) p = next_piece(p);
    }

    // Stokes drag in a uniform gas: the exact state a time tau after (x, v).
    FlightState stokes_uniform(const Vec3& x, const Vec3& v, double radius_m, double tau) const;
    bool closed_form() const { return closed_form_; }
    model::Integrator integrator() const { return integrator_; }

    static constexpr double max_piece_s = 1e-4;  // keeps the interpolant within 1e-11 m of the path
    // DOP853's steps are long enough for the quintic interpolant's velocity
    // error to bind instead (5e-7 m/s against scipy at 0.1 ms pieces in the
    // jets, 5e-8 m/s at 70 us: tests/gas/tabulated_flow_test.cpp).
    static constexpr double max_piece_dop853_s = 7e-5;

private:
    DragPiece piece_from(double t, const Vec3& x, const Vec3& v, const Vec3& a, double radius_m, double h_try,
                         std::uint32_t index) const;
    Vec3 gravity_;
    Drag drag_;
    double acceleration_bound_;
    bool closed_form_;
    Vec3 uniform_velocity_;
    model::Integrator integrator_;
};

// A free path under drag integrated ahead (for the fast engine): its pieces
// from the one covering the grain's present until the path leaves the box or
// `max_pieces` are held, and for each piece the box holding x'' over it and
// every later held piece. Over [t, horizon] the path departs from its tangent
// parabola at t, x(t) + v(t) s + c s^2 / 2 with c the centre of ahead(k), by
// at most |half_extent| s^2 / 2: the bound touch predictions use. The pieces
// are those first_piece/next_piece give, so the path is the observers' one.
class DragPath {
public:
    // The whole held path in a few numbers, for rejecting pairs without
    // touching the pieces: from t_ref (the plan or extension) to the horizon,
    // x(t) = x + v tau + c tau^2 / 2 + e, |e| <= half tau^2 / 2 componentwise
    // (tau = t - t_ref; c, half: centre and half extent of ahead(0)).
    struct Tube {
        double t_ref = 0.0;
        Vec3 x, v, c;
        double half = 0.0;  // |half extent of ahead(0)|: the error's norm is at most half tau^2 / 2
    };
    const Tube& tube() const { return tube_; }
    struct Held;
    // The memory of paths no longer needed, for new ones to reuse: a run's
    // flights would otherwise each allocate theirs, and fault its pages in, anew.
    class Pool {
        friend class DragPath;
        std::vector<std::vector<Held>> pieces_;
        std::vector<std::vector<double>> starts_;
    };
    // Plans from `first` on, and looks for the exit after t_from; memory from
    // `pool` when the path holds none.
    void plan(const DragFlightLaw& law, const DragPiece& first, double t_from, const DomainBox& box,
              std::size_t max_pieces, Pool* pool = nullptr);
    // Goes on from the last piece (which it keeps, as the one covering the
    // horizon), dropping the pieces before it.
    void extend(const DragFlightLaw& law, const DomainBox& box, std::size_t max_pieces);
    // Drops the pieces (the grain is gone, or in contact), giving their memory to `pool` (if any, else freeing it).
    void release(Pool* pool = nullptr);

    std::size_t size() const { return pieces_.size(); }
    const DragPiece& piece(std::size_t k) const { return pieces_[k].piece; }
    // The held piece covering t: the last one starting at or before t (the
    // first one before the first start, the last one after the horizon).
    std::size_t index_at(double t) const;
    const DragPiece& piece_at(double t) const { return piece(index_at(t)); }
    // x'' over piece k and every later held piece.
    const AccelerationBox& ahead(std::size_t k) const { return pieces_[k].ahead; }
    // x'' over piece k and the next near_pieces - 1 (a tighter box for the
    // near future), and when the last of them ends.
    static constexpr std::size_t near_pieces = 4;
    const AccelerationBox& near(std::size_t k) const { return pieces_[k].near; }
    double near_end_s(std::size_t k) const { return pieces_[std::min(k + near_pieces, pieces_.size()) - 1].piece.t1(); }
    // The first time after t_from at which the path leaves the box (infinity
    // if not within the held pieces), and the end of the held pieces:
    // infinity when the path leaves the box within them.
    double exit_time_s() const { return exit_time_; }
    double horizon_s() const { return horizon_; }
    // Counts plans and extensions: what an event predicted on the held pieces carries.
    std::uint32_t generation() const { return generation_; }

    struct Held {
        DragPiece piece;
        AccelerationBox ahead, near;  // both start as the piece's own box
    };

private:
    void grow(const DragFlightLaw& law, double t_from, const DomainBox& box, std::size_t max_pieces);
    Tube tube_;
    // Beside the tube, which the pair tests read with it: not the last held piece's memory.
    double horizon_ = std::numeric_limits<double>::infinity();
    std::vector<Held> pieces_;
    // The pieces' start times, apart: index_at searches 8 bytes a piece, not a Held's ~300.
    std::vector<double> starts_;
    mutable std::size_t hint_ = 0;  // the last answer of index_at: times mostly come in order
    double exit_time_ = std::numeric_limits<double>::infinity();
    std::uint32_t generation_ = 0;
};

}  // namespace dedstream::motion
