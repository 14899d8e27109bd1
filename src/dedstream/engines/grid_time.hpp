#pragma once
// The step grid t_k = k dt shared by every engine. Grains enter at the first
// step at or after their entry time; a contact is seen at the first step
// after its onset; a grain is gone from the first step at which it is outside.
#include <cmath>
#include <cstdint>

namespace dedstream::engines {

inline double step_time(std::int64_t k, double dt) { return static_cast<double>(k) * dt; }

// Smallest k with k dt >= t (computed exactly as the steppers compare times).
inline std::int64_t first_step_at_or_after(double t, double dt) {
    auto k = static_cast<std::int64_t>(std::ceil(t / dt));
    while (step_time(k, dt) < t) ++k;
    while (step_time(k - 1, dt) >= t) --k;
    return k;
}

// Smallest k with k dt > t.
inline std::int64_t first_step_after(double t, double dt) {
    auto k = static_cast<std::int64_t>(std::floor(t / dt)) + 1;
    while (step_time(k, dt) <= t) ++k;
    while (step_time(k - 1, dt) > t) --k;
    return k;
}

}  // namespace dedstream::engines
