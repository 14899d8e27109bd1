#include "dedstream/inflow/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "dedstream/core/constants.hpp"
#include "dedstream/inflow/entry_times.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/motion/flight_law.hpp"

namespace dedstream::inflow {

double longest_flight_time_s(const model::Case& c, const LaunchSpeeds& speeds, double depth_m) {
    const double theta = max_inclination_rad(c.nozzle);
    // The highest spawn point: a disc's lies d/2 sin(theta) above z = 0.
    const double z0 = -spawn_height_m(c.nozzle);
    const double vz = speeds.slowest_m_s() * std::cos(theta + c.process.dispersion_rad);
    const double g = motion::FlightLaw::of(c).gravity().z;
    // z0 + vz t + g t^2 / 2 = depth, the positive root (vz may be <= 0).
    const double h = depth_m - z0;
    return 2.0 * h / (vz + std::sqrt(vz * vz + 2.0 * g * h));
}

double steady_state_flight_time_s(const model::Case& c, const LaunchSpeeds& speeds) {
    return longest_flight_time_s(c, speeds,
                                 *std::max_element(c.domain.standoffs_m.begin(), c.domain.standoffs_m.end()));
}

double steady_state_flight_time_s(const model::Case& c) { return steady_state_flight_time_s(c, LaunchSpeeds(c)); }

SteadyWindow steady_state_window(double flight_time_s, double first_entry_s, double last_entry_s) {
    return {first_entry_s + flight_time_s, last_entry_s - flight_time_s};
}

std::int64_t grains_for_steady_state(const model::Case& c, std::int64_t n) {
    if (n <= 0) return 0;
    const double tf = steady_state_flight_time_s(c);
    EntryTimes entries(c, insertion_rate_per_s(c.powder, c.process));
    const double first = entries.time_s();
    // Grains entered after first + tf, not yet past last - tf as G grows.
    std::deque<double> pending;
    std::int64_t in_window = 0;
    for (std::int64_t g = 1;; ++g) {
        // The batch of g grains ends with the grain just read.
        const double last = entries.time_s();
        if (last >= first + tf) pending.push_back(last);
        while (!pending.empty() && pending.front() <= last - tf) {
            pending.pop_front();
            ++in_window;
        }
        if (in_window >= n) return g;
        if (g >= (std::int64_t{1} << 40)) throw std::runtime_error("no batch reaches the steady-state sample");
        entries.next();
    }
}

}  // namespace dedstream::inflow
