#pragma once
// Quintics on [0, 1] in power form, p(s) = sum c_k s^k: what a drag piece's
// coordinates are (drag_flight.hpp). Evaluation, the Bernstein form (whose
// coefficients bound the polynomial: the convex hull property) and the first
// time a quintic reaches zero, found without missing an earlier root.

namespace dedstream::motion::quintic {

inline double eval(const double* c, double s) {
    return c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
}
inline double deriv(const double* c, double s) {
    return c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5])));
}

// Power to Bernstein coefficients on [0, 1].
void to_bernstein(const double* c, double* b);
// Of two quintics at once (the same numbers as one at a time).
void to_bernstein(const double* c0, const double* c1, double* b0, double* b1);

// The first s in [s_from, 1] with p(s) >= 0, where p starts below 0 or, on
// the wall (p = 0 within round-off), heads back (p' < 0): the start does not
// count then. NaN if there is none. Never early: the answer lies at or
// after the first root, by at most ~2^-44 of the piece (1e-13).
//
// Roots are isolated by Bernstein subdivision (a sign change of the
// coefficients is needed for a root; no sign change, no root), and an
// interval whose coefficients change sign exactly once holds exactly one root
// (Descartes' rule of signs in the Bernstein basis), which a bracketed Newton
// iteration finds in a few steps instead of 44 halvings.
double first_reach(const double* c, double s_from);

}  // namespace dedstream::motion::quintic
