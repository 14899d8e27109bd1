#include "dedstream/motion/flight_law.hpp"

#include <cmath>

#include "dedstream/core/constants.hpp"

namespace dedstream::motion {

FlightLaw FlightLaw::of(const model::Case&) { return FlightLaw(Vec3{0.0, 0.0, standard_gravity_m_s2}); }

CellExit FlightLaw::leave_cell(const FreeFlight& f, double t_now, const Vec3& lo, const Vec3& edge,
                               const Vec3& drift) const {
    // In the moving frame the grain is at Y0 now, moving at V and
    // accelerating at g: each coordinate leaves its interval independently.
    const Vec3 Y0 = position(f, t_now) - drift * t_now;
    const Vec3 V = velocity(f, t_now) - drift;
    const double y0[3] = {Y0.x, Y0.y, Y0.z}, v[3] = {V.x, V.y, V.z};
    const double a[3] = {gravity_.x, gravity_.y, gravity_.z};
    const double low[3] = {lo.x, lo.y, lo.z}, edges[3] = {edge.x, edge.y, edge.z};
    CellExit best;
    for (int k = 0; k < 3; ++k) {
        if (std::isinf(edges[k])) continue;  // a column's side: never reached
        const IntervalExit out = leave_interval(y0[k], v[k], a[k], low[k], low[k] + edges[k]);
        if (out.tau < best.tau) best = {out.tau, k, out.side};
    }
    return best;
}

}  // namespace dedstream::motion
