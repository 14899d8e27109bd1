#pragma once
// The simulation box (SPEC §2): |x|, |y| <= half width, -margin <= z <= depth,
// where the margin above z = 0 holds grains spawned on the tilted outlet discs.
#include "dedstream/core/vec3.hpp"
#include "dedstream/model/case.hpp"

namespace dedstream::engines {

struct DomainBox {
    double half_width_m = 0.0;
    double top_m = 0.0;     // negative: above the outlet plane
    double bottom_m = 0.0;  // the depth

    static DomainBox of(const model::Case& c);
    bool contains(const Vec3& p) const {
        // Written so that a NaN position counts as outside.
        return p.x >= -half_width_m && p.x <= half_width_m && p.y >= -half_width_m && p.y <= half_width_m &&
               p.z >= top_m && p.z <= bottom_m;
    }
};

}  // namespace dedstream::engines
