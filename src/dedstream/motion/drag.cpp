#include "dedstream/motion/drag.hpp"

#include <algorithm>
#include <cmath>

namespace dedstream::motion {

double first_plane_crossing_within_reach(double c, double b, double a, double within) {
    constexpr double never = std::numeric_limits<double>::infinity();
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
