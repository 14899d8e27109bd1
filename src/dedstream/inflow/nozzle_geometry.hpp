#pragma once
// Where the outlets are and where they point (SPEC §2).
#include <vector>

#include "dedstream/core/vec3.hpp"
#include "dedstream/model/case.hpp"

namespace dedstream::inflow {

// An outlet disc and an orthonormal frame attached to it:
//   axis        unit vector along the outlet (inward and down),
//   radial      in the plane of the head axis and the outlet axis, perpendicular
//               to the axis, pointing away from the head axis,
//   tangential  axis x radial.
struct OutletFrame {
    Vec3 centre;
    Vec3 axis;
    Vec3 radial;
    Vec3 tangential;
};

std::vector<OutletFrame> outlet_frames(const model::Nozzle& nozzle);

// Depth at which all outlet axes cross the head axis: R / tan(theta).
double focus_depth_m(const model::Nozzle& nozzle);

// How far above z = 0 the domain must reach so that a grain of the given radius
// spawned anywhere on a tilted outlet disc starts inside it.
double inlet_margin_m(const model::Nozzle& nozzle, double max_radius_m);

}  // namespace dedstream::inflow
