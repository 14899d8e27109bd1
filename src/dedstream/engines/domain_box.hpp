#pragma once
// The simulation box (SPEC §2): |x|, |y| <= half width, -margin <= z <= depth,
// where the margin above z = 0 holds grains spawned on the tilted outlet discs.
#include <cstdint>
#include <vector>

#include "dedstream/core/vec3.hpp"
#include "dedstream/observe/events.hpp"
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

class TimeStepper;

// Removes every grain of the stepper whose centre has left the box (as YADE's
// stream: once out, never back), reporting each to the observer. Returns how
// many left. `scratch` is reused storage.
std::int64_t remove_escaped_grains(TimeStepper& stepper, const DomainBox& box, observe::Observer& observer,
                                   std::vector<std::size_t>& scratch);

}  // namespace dedstream::engines
