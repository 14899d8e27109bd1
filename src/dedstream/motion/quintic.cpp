#include "dedstream/motion/quintic.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace dedstream::motion::quintic {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// The resolution of a root: 2^-44 of the interval searched (below 1e-17 s of a 0.1 ms piece).
constexpr int max_depth = 44;
const double resolution = std::ldexp(1.0, -max_depth);

// de Casteljau split at the middle.
void split(const double* b, double* left, double* right) {
    double w[6];
    std::copy(b, b + 6, w);
    left[0] = w[0];
    right[5] = w[5];
    for (int r = 1; r < 6; ++r) {
        for (int i = 0; i < 6 - r; ++i) w[i] = 0.5 * (w[i] + w[i + 1]);
        left[r] = w[0];
        right[5 - r] = w[5 - r];
    }
}

int sign_changes(const double* b) {
    int changes = 0;
    double last = 0.0;
    for (int i = 0; i < 6; ++i) {
        if (b[i] == 0.0) continue;
        if (last != 0.0 && (b[i] > 0.0) != (last > 0.0)) ++changes;
        last = b[i];
    }
    return changes;
}

// The root of q in (s0, s1), where q(s0) < 0 <= q(s1) by evaluation and it is
// the only one there: the end of a bracket [a, b] (q(a) < 0 <= q(b)) shrunk
// to the resolution by Newton steps, a bisection whenever a step would leave
// the bracket or shrinks it too slowly. Returns b: never early.
double bracketed_root(const double* q, double a, double b, double fa, double fb) {
    const double tol = resolution;
    double x = a - fa * (b - a) / (fb - fa);  // the secant through the ends to start
    double last_width = b - a;
    for (int it = 0; it < 200 && b - a > tol; ++it) {
        if (!(x > a && x < b)) x = 0.5 * (a + b);
        const double fx = eval(q, x);
        if (fx >= 0.0)
            b = x;
        else
            a = x;
        if (fx == 0.0) break;
        const double dfx = deriv(q, x);
        double next = x - fx / dfx;
        const double width = b - a;
        if (std::abs(next - x) < 0.5 * tol)  // converged from one side: close the bracket from the other
            next = fx > 0.0 ? x - tol : x + tol;
        else if (!(next > a && next < b) || width > 0.5 * last_width)
            next = 0.5 * (a + b);
        last_width = width;
        x = next;
    }
    return b;
}

// The first s in [s0, s1] with q(s) >= 0, b: q's Bernstein coefficients on [s0, s1]; NaN if none.
double first_nonnegative(const double* q, const double* b, double s0, double s1, int depth) {
    if (b[0] >= 0.0) return s0;
    if (*std::max_element(b, b + 6) < 0.0) return nan;
    if (depth >= max_depth) return s1;  // the late end, never early
    if (b[5] > 0.0 && sign_changes(b) == 1) {
        // Exactly one root inside. The coefficients carry the subdivision's
        // round-off: the bracket is taken from evaluations.
        const double fa = eval(q, s0), fb = eval(q, s1);
        if (fa >= 0.0) return s0;
        if (fb >= 0.0) return bracketed_root(q, s0, s1, fa, fb);
    }
    double l[6], r[6];
    split(b, l, r);
    const double mid = 0.5 * (s0 + s1);
    const double found = first_nonnegative(q, l, s0, mid, depth + 1);
    if (!std::isnan(found)) return found;
    return first_nonnegative(q, r, mid, s1, depth + 1);
}

}  // namespace

namespace {
// The weight of c_i in b_k: C(k, i) / C(5, i), a table computed by the compiler (as a function called in the
// loops, it was not folded: a division per term, a third of a jets run's time).
constexpr std::array<std::array<double, 6>, 6> bernstein_weights = [] {
    constexpr double binom[6][6] = {{1, 0, 0, 0, 0, 0}, {1, 1, 0, 0, 0, 0}, {1, 2, 1, 0, 0, 0},
                                    {1, 3, 3, 1, 0, 0}, {1, 4, 6, 4, 1, 0}, {1, 5, 10, 10, 5, 1}};
    std::array<std::array<double, 6>, 6> w{};
    for (std::size_t k = 0; k < 6; ++k)
        for (std::size_t i = 0; i < 6; ++i) w[k][i] = binom[k][i] / binom[5][i];
    return w;
}();
constexpr double bernstein_weight(int k, int i) {
    return bernstein_weights[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
}
using Pair = double __attribute__((vector_size(16)));
}  // namespace

// b_k = sum over i <= k of bernstein_weight(k, i) c_i, summed from i = 0 onto
// 0.0. Two coefficients at a time (b_k and b_k+1 side by side in a pair: GCC
// and Clang's vector extension, SSE2 on x86-64), the terms both have
// together, then b_k+1's last one: each lane's operations in the scalar
// loop's order, so the same bits. Every crossing search computes it (~2
// million times in a run of 3000 grains with the jets).
void to_bernstein(const double* c, double* b) {
    for (int k = 0; k < 6; k += 2) {
        Pair sum{0.0, 0.0};
        for (int i = 0; i <= k; ++i) sum += Pair{bernstein_weight(k, i), bernstein_weight(k + 1, i)} * c[i];
        b[k] = sum[0];
        b[k + 1] = sum[1] + bernstein_weight(k + 1, k + 1) * c[k + 1];
    }
}

// Two quintics' coefficients side by side (lane 0 the first's, lane 1 the
// second's), each lane as the scalar loop sums it.
void to_bernstein(const double* c0, const double* c1, double* b0, double* b1) {
    Pair c[6];
    for (int i = 0; i < 6; ++i) c[i] = Pair{c0[i], c1[i]};
    for (int k = 0; k < 6; ++k) {
        Pair sum{0.0, 0.0};
        for (int i = 0; i <= k; ++i) sum += bernstein_weight(k, i) * c[i];
        b0[k] = sum[0];
        b1[k] = sum[1];
    }
}

double first_reach(const double* c, double s_from) {
    double q[6];
    std::copy(c, c + 6, q);
    if (s_from > 0.0) {  // re-centre: q(u) = p(s_from + (1 - s_from) u), the Taylor expansion at s_from scaled by w^k
        const double a = s_from, w = 1.0 - s_from;
        double coef[6];
        std::copy(c, c + 6, coef);
        double scale = 1.0;
        for (int k = 0; k < 6; ++k) {
            q[k] = eval(coef, a) * scale;
            for (int i = 0; i < 5 - k; ++i)  // derivative / (k + 1)
                coef[i] = coef[i + 1] * static_cast<double>(i + 1) / static_cast<double>(k + 1);
            coef[5 - k] = 0.0;
            scale *= w;
        }
    }
    if (q[0] >= 0.0) {
        const bool heading_out = q[1] > 0.0 || (q[1] == 0.0 && q[2] > 0.0);
        if (heading_out) return s_from;
        q[0] = -std::numeric_limits<double>::min();
    }
    double b[6];
    to_bernstein(q, b);
    const double u = first_nonnegative(q, b, 0.0, 1.0, 0);
    return std::isnan(u) ? u : s_from + (1.0 - s_from) * u;
}

}  // namespace dedstream::motion::quintic
