#pragma once
// The delete-a-group jackknife the observers' errors share (the side camera's
// widths, the laser's measures): the grains split into G groups of
// consecutive grain numbers, stretches of the stream in time, and each
// measure recomputed without each group in turn (docs/theory/camera.md,
// docs/theory/laser.md).
#include <cstdint>
#include <vector>

namespace dedstream::observe {

// The group of the grain at `position` of `count` (sorted) grains: the k-th of
// `groups` equal stretches, k = position * groups / count.
inline int jackknife_group(std::int64_t position, int groups, std::int64_t count) {
    return static_cast<int>(position * groups / count);
}

// The delete-a-group jackknife's standard error, sqrt((G - 1) / G sum (w_g - mean w)^2),
// of the leave-one-out values w_g (NaN with fewer than two, or one not finite).
double jackknife_standard_error(const std::vector<double>& leave_one_out);

}  // namespace dedstream::observe
