#include "dedstream/inflow/nozzle_geometry.hpp"

#include <cmath>
#include <limits>

#include "dedstream/core/constants.hpp"

namespace dedstream::inflow {

std::vector<OutletFrame> outlet_frames(const model::Nozzle& nozzle) {
    std::vector<OutletFrame> frames;
    frames.reserve(static_cast<std::size_t>(nozzle.outlets));
    const double st = std::sin(nozzle.inclination_rad);
    const double ct = std::cos(nozzle.inclination_rad);
    for (int k = 0; k < nozzle.outlets; ++k) {
        const double phi = 2.0 * pi * k / nozzle.outlets;
        const double cp = std::cos(phi), sp = std::sin(phi);
        OutletFrame f;
        f.centre = {nozzle.radial_offset_m * cp, nozzle.radial_offset_m * sp, 0.0};
        f.axis = {-st * cp, -st * sp, ct};
        f.radial = {ct * cp, ct * sp, st};
        f.tangential = cross(f.axis, f.radial);
        frames.push_back(f);
    }
    return frames;
}

double focus_depth_m(const model::Nozzle& nozzle) {
    const double t = std::tan(nozzle.inclination_rad);
    return t > 0.0 ? nozzle.radial_offset_m / t : std::numeric_limits<double>::infinity();
}

double inlet_margin_m(const model::Nozzle& nozzle, double max_radius_m) {
    // The disc's highest point is d/2 sin(theta) above z = 0; add a grain
    // diameter so that a grain's centre is well inside at spawn.
    return 0.5 * nozzle.outlet_diameter_m * std::sin(nozzle.inclination_rad) + 2.0 * max_radius_m;
}

}  // namespace dedstream::inflow
