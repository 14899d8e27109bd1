#include "dedstream/motion/drag_flight.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dedstream/motion/dop853.hpp"
#include "dedstream/motion/quintic.hpp"

namespace dedstream::motion {

namespace {
constexpr double never = std::numeric_limits<double>::infinity();
constexpr double position_tolerance_m = 1e-11;  // per step
constexpr double velocity_tolerance_m_s = 1e-8;
constexpr double first_step_s = 1e-6;
// Past a kink of the flow by this much (a parabola through the step's start
// places a kink to ~3e-8 s): the step straddles it by ~1e-7 s at most, which
// costs ~1e-17 m (the jump of the path's third derivative times the straddle cubed).
constexpr double kink_overshoot_s = 5e-8;

double get(const Vec3& v, int k) { return k == 0 ? v.x : (k == 1 ? v.y : v.z); }

// A Runge-Kutta state or slope, position and velocity side by side: per
// axis a pair (GCC and Clang's vector extension; SSE2 on x86-64), lane 0
// the position's (or its slope's) component, lane 1 the velocity's. Both take
// the same weights at every stage, and pairs make each weighted sum one
// operation for both, lane by lane: the roundings of Vec3's scalar ones.
using Pair = double __attribute__((vector_size(16)));
struct State {
    Pair axis[3];
};
State operator+(const State& a, const State& b) {
    return {{a.axis[0] + b.axis[0], a.axis[1] + b.axis[1], a.axis[2] + b.axis[2]}};
}
State operator-(const State& a, const State& b) {
    return {{a.axis[0] - b.axis[0], a.axis[1] - b.axis[1], a.axis[2] - b.axis[2]}};
}
State operator*(const State& a, double s) {
    const Pair w{s, s};
    return {{a.axis[0] * w, a.axis[1] * w, a.axis[2] * w}};
}
State pack(const Vec3& position, const Vec3& velocity) {
    return {{Pair{position.x, velocity.x}, Pair{position.y, velocity.y}, Pair{position.z, velocity.z}}};
}
Vec3 first(const State& s) { return {s.axis[0][0], s.axis[1][0], s.axis[2][0]}; }
Vec3 second(const State& s) { return {s.axis[0][1], s.axis[1][1], s.axis[2][1]}; }
// y' at the state y = (x, v): (v, a(x, v)).
template <typename Acceleration>
[[gnu::always_inline]] inline State slope(const State& y, const Acceleration& a) {
    const Vec3 v = second(y);
    return pack(v, a(first(y), v));
}

using quintic::deriv;
using quintic::eval;
using quintic::first_reach;
using quintic::to_bernstein;

}  // namespace

DragFlightLaw::DragFlightLaw(const Vec3& gravity_m_s2, Drag drag, double max_grain_speed_m_s, double min_radius_m,
                             double max_radius_m, model::Integrator integrator)
    : gravity_(gravity_m_s2), drag_(std::move(drag)), integrator_(integrator) {
    if (!drag_.flow) throw std::invalid_argument("drag flight: no gas flow");
    // |a_drag| <= f(Re_max) |u - v|_max / tau_min: f grows with Re, tau with r.
    const double slip = drag_.flow->max_speed_m_s() + max_grain_speed_m_s;
    const double re = drag_.gas_density_kg_m3 * slip * 2.0 * max_radius_m / drag_.gas_viscosity_pa_s;
    acceleration_bound_ = 1.5 * slip * drag_correction(drag_.law, re) / drag_.relaxation_time_s(min_radius_m) + 1e-3;
    const auto u = drag_.flow->uniform();
    closed_form_ = u.has_value() && drag_.law == model::DragLaw::stokes;
    uniform_velocity_ = u.value_or(Vec3{});
}

FlightState DragFlightLaw::stokes_uniform(const Vec3& x, const Vec3& v, double radius_m, double tau) const {
    const double T = drag_.relaxation_time_s(radius_m);
    const Vec3 w = uniform_velocity_ + gravity_ * T;  // terminal velocity
    const double decay = std::exp(-tau / T), grow = -std::expm1(-tau / T);
    return {x + w * tau + (v - w) * (T * grow), w + (v - w) * decay};
}

// From the state (x, v) at t, where x'' = a.
DragPiece DragFlightLaw::piece_from(double t, const Vec3& x, const Vec3& v, const Vec3& a, double r, double h_try,
                                    std::uint32_t index) const {
    const double relaxation_s = drag_.relaxation_time_s(r);  // once, not at every stage
    auto f = [&](const Vec3& px, const Vec3& pv) { return gravity_ + drag_.acceleration(px, pv, r, relaxation_s); };
    Vec3 x1, v1, a0 = a, a1;
    const double cap = integrator_ == model::Integrator::dop853 && !closed_form_ ? max_piece_dop853_s : max_piece_s;
    double h = std::min(h_try, cap), h_next = h;
    if (closed_form_) {
        const FlightState e = stokes_uniform(x, v, r, h);
        x1 = e.position;
        v1 = e.velocity;
        a1 = f(x1, v1);
    } else {
        // A step ends just past the flow's next kink, if one is near: the one after starts smooth.
        const double h_free = h;
        const double kink = drag_.flow->time_to_kink(x, v, a0, h);
        const bool at_kink = kink + kink_overshoot_s < h;
        if (at_kink) h = kink + kink_overshoot_s;
        if (integrator_ == model::Integrator::dop853) {
            for (int attempt = 0;; ++attempt) {
                // DOP853: the same tolerances and controller, its error estimate of order 8 (exponent -1/8).
                const Dop853Step s =
                    dop853_step(gravity_, drag_, r, x, v, a0, h, position_tolerance_m, velocity_tolerance_m_s);
                const double e = s.error;
                const double factor =
                    e > 0.0 ? std::clamp(0.9 * std::pow(e, -1.0 / dop853_error_exponent), 0.2, 5.0) : 5.0;
                if (e <= 1.0 || attempt > 60) {
                    x1 = s.x;
                    v1 = s.v;
                    a1 = f(x1, v1);
                    h_next = std::min(at_kink && attempt == 0 ? std::max(h * factor, h_free) : h * factor, cap);
                    break;
                }
                h *= factor;
            }
        } else {
            for (int attempt = 0;; ++attempt) {
                // Dormand-Prince 5(4): y' = (v, a(x, v)), position and velocity side by side (States).
                const State y = pack(x, v), k1 = pack(v, a0);
                const State y2 = y + (k1 * (1.0 / 5)) * h;
                const State k2 = slope(y2, f);
                const State y3 = y + (k1 * (3.0 / 40) + k2 * (9.0 / 40)) * h;
                const State k3 = slope(y3, f);
                const State y4 = y + (k1 * (44.0 / 45) - k2 * (56.0 / 15) + k3 * (32.0 / 9)) * h;
                const State k4 = slope(y4, f);
                const State y5 =
                    y +
                    (k1 * (19372.0 / 6561) - k2 * (25360.0 / 2187) + k3 * (64448.0 / 6561) - k4 * (212.0 / 729)) * h;
                const State k5 = slope(y5, f);
                const State y6 = y + (k1 * (9017.0 / 3168) - k2 * (355.0 / 33) + k3 * (46732.0 / 5247) +
                                      k4 * (49.0 / 176) - k5 * (5103.0 / 18656)) *
                                         h;
                const State k6 = slope(y6, f);
                const State yn = y + (k1 * (35.0 / 384) + k3 * (500.0 / 1113) + k4 * (125.0 / 192) -
                                      k5 * (2187.0 / 6784) + k6 * (11.0 / 84)) *
                                         h;
                const State k7 = slope(yn, f);
                // Error: fifth minus fourth order; its size in position and in velocity.
                const State err = (k1 * (71.0 / 57600) - k3 * (71.0 / 16695) + k4 * (71.0 / 1920) -
                                   k5 * (17253.0 / 339200) + k6 * (22.0 / 525) - k7 * (1.0 / 40)) *
                                  h;
                const Pair size2 = err.axis[0] * err.axis[0] + err.axis[1] * err.axis[1] + err.axis[2] * err.axis[2];
                const double e =
                    std::max(std::sqrt(size2[0]) / position_tolerance_m, std::sqrt(size2[1]) / velocity_tolerance_m_s);
                const double factor = e > 0.0 ? std::clamp(0.9 * std::pow(e, -0.2), 0.2, 5.0) : 5.0;
                if (e <= 1.0 || attempt > 60) {
                    x1 = first(yn);
                    v1 = second(yn);
                    a1 = second(k7);
                    // Not shortened for accuracy at a kink: go on with the step it would have taken.
                    h_next = std::min(at_kink && attempt == 0 ? std::max(h * factor, h_free) : h * factor, max_piece_s);
                    break;
                }
                h *= factor;
            }
        }
    }
    DragPiece p;
    p.t0 = t;
    p.h = h;
    p.h_next = h_next;
    p.radius_m = r;
    p.index = index;
    p.a_end = a1;
    for (int k = 0; k < 3; ++k) {
        const double P0 = get(x, k), V = h * get(v, k), A = h * h * get(a0, k);
        const double D = get(x1, k) - P0, W = h * get(v1, k), B = h * h * get(a1, k);
        double* c = p.c[k];
        c[0] = P0;
        c[1] = V;
        c[2] = 0.5 * A;
        c[3] = 10.0 * D - 6.0 * V - 4.0 * W - 1.5 * A + 0.5 * B;
        c[4] = -15.0 * D + 8.0 * V + 7.0 * W + 1.5 * A - B;
        c[5] = 6.0 * D - 3.0 * V - 3.0 * W - 0.5 * A + 0.5 * B;
    }
    // The touch predictions assume the bound: a path beyond it is a bug of the bound, not of the user.
    const double a_ends = std::max(norm(a0 - gravity_), norm(a1 - gravity_));
    if (!(a_ends <= acceleration_bound_))
        throw std::logic_error("drag flight: acceleration " + std::to_string(a_ends) + " m/s2 beyond the bound " +
                               std::to_string(acceleration_bound_) + " m/s2 the touch predictions assume");
    return p;
}

DragPiece DragFlightLaw::first_piece(double t, const Vec3& x, const Vec3& v, double radius_m) const {
    return piece_from(t, x, v, acceleration(x, v, radius_m), radius_m, first_step_s, 0);
}

DragPiece DragFlightLaw::next_piece(const DragPiece& p) const {
    // The step's last stage is the next one's first (Dormand-Prince's FSAL): the
    // end state and the Hermite polynomial's value at s = 1 differ by round-off.
    return piece_from(p.t1(), position(p, p.t1()), velocity(p, p.t1()), p.a_end, p.radius_m, p.h_next, p.index + 1);
}

Vec3 DragFlightLaw::position(const DragPiece& p, double t) const {
    if (t == p.t1()) return {eval(p.c[0], 1.0), eval(p.c[1], 1.0), eval(p.c[2], 1.0)};
    const double s = (t - p.t0) / p.h;
    return {eval(p.c[0], s), eval(p.c[1], s), eval(p.c[2], s)};
}

Vec3 DragFlightLaw::velocity(const DragPiece& p, double t) const {
    const double s = t == p.t1() ? 1.0 : (t - p.t0) / p.h;
    return Vec3{deriv(p.c[0], s), deriv(p.c[1], s), deriv(p.c[2], s)} * (1.0 / p.h);
}

CellExit DragFlightLaw::leave_cell(const DragPiece& p, double t_now, const Vec3& lo, const Vec3& edge,
                                   const Vec3& drift) const {
    const double s_from = std::clamp((t_now - p.t0) / p.h, 0.0, 1.0);
    // y(s) - drift (t0 + h s): the path in the drifting frame, and its hull (x and y together).
    double path[3][6], hulls[3][6];
    for (int k = 0; k < 3; ++k) {
        for (int i = 0; i < 6; ++i) path[k][i] = p.c[k][i];
        path[k][0] -= get(drift, k) * p.t0;
        path[k][1] -= get(drift, k) * p.h;
    }
    to_bernstein(path[0], path[1], hulls[0], hulls[1]);
    to_bernstein(path[2], hulls[2]);
    CellExit best;
    for (int k = 0; k < 3; ++k) {
        double* up = path[k];
        double down[6];
        const double lo_k = get(lo, k), hi_k = lo_k + get(edge, k);
        // The piece's hull strictly inside the walls: it crosses neither (most axes of most pieces).
        const double* hull = hulls[k];
        const auto [h_min, h_max] = std::minmax_element(hull, hull + 6);
        if (*h_min > lo_k && *h_max < hi_k) continue;
        for (int i = 0; i < 6; ++i) down[i] = -up[i];
        up[0] -= hi_k;    // >= 0: through the upper wall
        down[0] += lo_k;  // >= 0: through the lower wall
        // A wall the whole piece stays inside of (by its hull) is not reached: no root to look for.
        const double none = std::numeric_limits<double>::quiet_NaN();
        const double s_up = *h_max < hi_k ? none : first_reach(up, s_from);
        const double s_down = *h_min > lo_k ? none : first_reach(down, s_from);
        auto consider = [&](double s, int side) {
            if (std::isnan(s)) return;
            const double tau = std::max(p.t0 + s * p.h - t_now, 0.0);
            if (tau < best.tau) best = {tau, k, side};
        };
        consider(s_up, +1);
        consider(s_down, -1);
    }
    return best;
}

double DragFlightLaw::time_to_exit(const DragPiece& p, double t_now, const DomainBox& box) const {
    const Vec3 lo{-box.half_width_m, -box.half_width_m, box.top_m};
    const Vec3 edge{2.0 * box.half_width_m, 2.0 * box.half_width_m, box.bottom_m - box.top_m};
    return leave_cell(p, t_now, lo, edge, Vec3{}).tau;
}

double DragFlightLaw::time_to_plane_down(const DragPiece& p, double t_now, double s) const {
    double q[6];
    for (int i = 0; i < 6; ++i) q[i] = p.c[2][i];
    q[0] -= s;
    double from = std::clamp((t_now - p.t0) / p.h, 0.0, 1.0);
    // At or below the plane now: it must first rise above it.
    if (eval(q, from) >= 0.0) {
        double neg[6];
        for (int i = 0; i < 6; ++i) neg[i] = -q[i];
        neg[0] = std::nextafter(neg[0], -never);  // strictly above the plane
        const double up = first_reach(neg, from);
        if (std::isnan(up) || up >= 1.0) return never;
        from = up;
    }
    const double down = first_reach(q, from);
    if (std::isnan(down)) return never;
    return std::max(p.t0 + down * p.h - t_now, 0.0);
}

FlightState DragFlightLaw::advance(double t, const Vec3& x, const Vec3& v, double radius_m, double tau) const {
    if (closed_form_) return stokes_uniform(x, v, radius_m, tau);
    DragPiece p = first_piece(t, x, v, radius_m);
    const double until = t + tau;
    while (p.t1() < until) p = next_piece(p);
    return {position(p, until), velocity(p, until)};
}

DragFlightLaw::PlaneCrossing DragFlightLaw::plane_down(double t, const Vec3& x, const Vec3& v, double radius_m,
                                                       double s, double max_tau) const {
    DragPiece p = first_piece(t, x, v, radius_m);
    for (;;) {
        const double tau = time_to_plane_down(p, p.t0, s);
        if (tau < never) {
            const double at = p.t0 + tau;
            if (at - t > max_tau) return {};
            return {at - t, {position(p, at), velocity(p, at)}};
        }
        if (p.t1() - t >= max_tau) return {};
        p = next_piece(p);
    }
}

}  // namespace dedstream::motion

namespace dedstream::motion {

void AccelerationBox::include(const AccelerationBox& b) {
    lo = {std::min(lo.x, b.lo.x), std::min(lo.y, b.lo.y), std::min(lo.z, b.lo.z)};
    hi = {std::max(hi.x, b.hi.x), std::max(hi.y, b.hi.y), std::max(hi.z, b.hi.z)};
}

AccelerationBox DragFlightLaw::acceleration_box(const DragPiece& p) const {
    // x''(s) h^2 = 2 c2 + 6 c3 s + 12 c4 s^2 + 20 c5 s^3 = a0 + a1 s + a2 s^2 + a3 s^3;
    // its Bernstein coefficients on [0, 1] bound it (convex hull property).
    double lo[3], hi[3];
    const double scale = 1.0 / (p.h * p.h);
    for (int k = 0; k < 3; ++k) {
        const double* c = p.c[k];
        const double a0 = 2.0 * c[2], a1 = 6.0 * c[3], a2 = 12.0 * c[4], a3 = 20.0 * c[5];
        const double b[4] = {a0, a0 + a1 / 3.0, a0 + 2.0 * a1 / 3.0 + a2 / 3.0, a0 + a1 + a2 + a3};
        const auto [mn, mx] = std::minmax_element(b, b + 4);
        // Outward by a relative 1e-12 (and 1e-9 m/s2): the sums above carry round-off.
        const double slack = 1e-12 * (std::abs(a0) + std::abs(a1) + std::abs(a2) + std::abs(a3)) * scale + 1e-9;
        lo[k] = *mn * scale - slack;
        hi[k] = *mx * scale + slack;
    }
    return {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
}

namespace {
// Piece p's x'' on [ta, tb] as a cubic in u in [0, 1] (t = ta + (tb - ta) u),
// power coefficients e[axis][k]; `size` gathers |terms| for the round-off slack.
void acceleration_on(const DragPiece& p, double ta, double tb, double e[3][4], double size[3]) {
    const double scale = 1.0 / (p.h * p.h), sa = (ta - p.t0) / p.h, L = (tb - ta) / p.h;
    for (int k = 0; k < 3; ++k) {
        const double* c = p.c[k];
        const double a0 = 2.0 * c[2], a1 = 6.0 * c[3], a2 = 12.0 * c[4], a3 = 20.0 * c[5];
        e[k][0] = (a0 + sa * (a1 + sa * (a2 + sa * a3))) * scale;
        e[k][1] = (a1 + sa * (2.0 * a2 + sa * 3.0 * a3)) * L * scale;
        e[k][2] = (a2 + sa * 3.0 * a3) * L * L * scale;
        e[k][3] = a3 * L * L * L * scale;
        size[k] += (std::abs(a0) + std::abs(a1) + std::abs(a2) + std::abs(a3)) * scale * (1.0 + std::abs(sa) + L) *
                   (1.0 + std::abs(sa) + L) * (1.0 + std::abs(sa) + L);
    }
}
}  // namespace

AccelerationBox DragFlightLaw::relative_acceleration_box(const DragPiece& p, const DragPiece& q, double ta,
                                                         double tb) const {
    double ep[3][4], eq[3][4], size[3] = {0.0, 0.0, 0.0};
    acceleration_on(p, ta, tb, ep, size);
    acceleration_on(q, ta, tb, eq, size);
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
        double e[4];
        for (int i = 0; i < 4; ++i) e[i] = eq[k][i] - ep[k][i];
        const double b[4] = {e[0], e[0] + e[1] / 3.0, e[0] + 2.0 * e[1] / 3.0 + e[2] / 3.0, e[0] + e[1] + e[2] + e[3]};
        const auto [mn, mx] = std::minmax_element(b, b + 4);
        // Outward by a relative 1e-12 of the terms (and 1e-9 m/s2), as acceleration_box.
        const double slack = 1e-12 * size[k] + 1e-9;
        lo[k] = *mn - slack;
        hi[k] = *mx + slack;
    }
    return {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
}

void DragPath::plan(const DragFlightLaw& law, const DragPiece& first, double t_from, const DomainBox& box,
                    std::size_t max_pieces, Pool* pool) {
    if (pool && pieces_.capacity() == 0 && !pool->pieces_.empty()) {
        pieces_.swap(pool->pieces_.back());
        starts_.swap(pool->starts_.back());
        pool->pieces_.pop_back();
        pool->starts_.pop_back();
    }
    pieces_.clear();
    starts_.clear();
    pieces_.reserve(max_pieces);
    starts_.reserve(max_pieces);
    exit_time_ = std::numeric_limits<double>::infinity();
    ++generation_;
    const AccelerationBox own = law.acceleration_box(first);
    pieces_.push_back({first, own, own});
    starts_.push_back(first.t0);
    grow(law, t_from, box, max_pieces);
}

void DragPath::extend(const DragFlightLaw& law, const DomainBox& box, std::size_t max_pieces) {
    const DragPiece last = pieces_.back().piece;
    pieces_.clear();
    starts_.clear();
    ++generation_;
    const AccelerationBox own = law.acceleration_box(last);
    pieces_.push_back({last, own, own});
    starts_.push_back(last.t0);
    grow(law, last.t1(), box, max_pieces);
}

// Adds pieces until one leaves the box or max_pieces are held, then sums the
// boxes from the end (each piece's `ahead` covers it and all later ones).
void DragPath::grow(const DragFlightLaw& law, double t_from, const DomainBox& box, std::size_t max_pieces) {
    for (;;) {
        const DragPiece& p = pieces_.back().piece;
        const double tau = law.time_to_exit(p, t_from, box);
        if (tau < std::numeric_limits<double>::infinity()) {
            exit_time_ = t_from + tau;
            break;
        }
        if (pieces_.size() >= max_pieces) break;
        const DragPiece next = law.next_piece(p);
        const AccelerationBox own = law.acceleration_box(next);
        pieces_.push_back({next, own, own});
        starts_.push_back(next.t0);
    }
    for (std::size_t k = 0; k < pieces_.size(); ++k)  // near: each piece's own box so far
        for (std::size_t j = k + 1; j < std::min(k + near_pieces, pieces_.size()); ++j)
            pieces_[k].near.include(pieces_[j].ahead);
    for (std::size_t k = pieces_.size() - 1; k-- > 0;) pieces_[k].ahead.include(pieces_[k + 1].ahead);
    hint_ = 0;
    horizon_ = exit_time_ < std::numeric_limits<double>::infinity() ? std::numeric_limits<double>::infinity()
                                                                    : pieces_.back().piece.t1();
    const DragPiece& first = pieces_.front().piece;
    tube_ = {t_from, law.position(first, t_from), law.velocity(first, t_from), pieces_.front().ahead.centre(),
             norm(pieces_.front().ahead.half_extent())};
}

void DragPath::release(Pool* pool) {
    if (pool && pieces_.capacity() > 0) {
        pieces_.clear();
        starts_.clear();
        pool->pieces_.push_back(std::move(pieces_));
        pool->starts_.push_back(std::move(starts_));
    }
    std::vector<Held>().swap(pieces_);
    std::vector<double>().swap(starts_);
    exit_time_ = std::numeric_limits<double>::infinity();
}

std::size_t DragPath::index_at(double t) const {
    // The hint's piece or the next one, else a binary search.
    const std::size_t n = starts_.size();
    for (std::size_t k = hint_; k < std::min(hint_ + 2, n); ++k)
        if (starts_[k] <= t && (k + 1 == n || t < starts_[k + 1])) return hint_ = k;
    const auto after = std::upper_bound(starts_.begin(), starts_.end(), t);
    return hint_ = after == starts_.begin() ? 0 : static_cast<std::size_t>(after - starts_.begin()) - 1;
}

}  // namespace dedstream::motion
