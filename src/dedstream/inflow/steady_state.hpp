#pragma once
// The steady-state window of a batch (docs/theory/work-plane.md#steady-state). A real nozzle runs for
// minutes; a batch of G grains starts and stops. Let T_f be the longest
// undeflected flight from an outlet to the deepest stand-off plane. A grain
// that enters at least T_f after the first and T_f before the last has met
// every partner it could meet in a stream that never stops: grains entered
// in [t_first + T_f, t_last - T_f] are the steady-state sample (all grains are
// still simulated). A batch shorter than 2 T_f has none.
#include <cstdint>

#include "dedstream/inflow/speed.hpp"
#include "dedstream/model/case.hpp"

namespace dedstream::inflow {

// The longest undeflected flight to the plane z = depth: the slowest grain,
// launched from the highest point of its outlet disc, tilted by the largest
// dispersion angle away from the head axis (the smallest axial speed).
double longest_flight_time_s(const model::Case& c, const LaunchSpeeds& speeds, double depth_m);
// T_f of a case: to its deepest stand-off plane (a run reads its
// ResolvedStream's; the one-argument form is for front ends).
double steady_state_flight_time_s(const model::Case& c, const LaunchSpeeds& speeds);
double steady_state_flight_time_s(const model::Case& c);

struct SteadyWindow {
    double begin_s = 0.0, end_s = 0.0;  // grains entered in [begin, end]
    bool contains(double entry_time_s) const { return entry_time_s >= begin_s && entry_time_s <= end_s; }
    bool empty() const { return !(end_s >= begin_s); }
};
SteadyWindow steady_state_window(double flight_time_s, double first_entry_s, double last_entry_s);

// The number of grains G whose batch has exactly n grains in its window (the
// smallest such G), from the case's own entry times.
std::int64_t grains_for_steady_state(const model::Case& c, std::int64_t n);

}  // namespace dedstream::inflow
