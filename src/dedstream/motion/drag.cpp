#include "dedstream/motion/drag.hpp"

#include <algorithm>
#include <cmath>

namespace dedstream::motion {

double first_plane_crossing(double c, double b, double a, double within) {
    constexpr double never = std::numeric_limits<double>::infinity();
    // A plane further than the parabola can go within `within` has no root
    // there (|c + b s + a s^2 / 2| >= |c| - |b| s - |a| s^2 / 2 > 0): most
    // planes a step is asked about (a jet's exit and core end, four jets).
    // The margin keeps a root the formula below would place at `within`.
    const double reach = std::abs(b) * within + 0.5 * std::abs(a) * within * within;
    if (std::abs(c) > reach * (1.0 + 1e-9) + 1e-300) return never;
    double roots[2] = {never, never};
    const double half_a = 0.5 * a;
    if (half_a == 0.0) {
        if (b != 0.0) roots[0] = -c / b;
    } else {
        const double disc = b * b - 4.0 * half_a * c;
        if (disc < 0.0) return never;
        // Without cancellation: q = -(b + sign(b) sqrt(disc)) / 2, roots q / half_a and c / q.
        const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
        roots[0] = q / half_a;
        if (q != 0.0) roots[1] = c / q;
    }
    double first = never;
    for (double s : roots)
        if (s > GasFlow::min_kink_s && s <= within) first = std::min(first, s);
    return first;
}

}  // namespace dedstream::motion
