#pragma once
// A synthetic stream for the camera's tests: `grains` parabolas under gravity, entering one after another over
// 1 ms, fanned out in x by a slow sine and cosine of their number, radii from 10 to 20 um, each flying 3 ms.
// Dense enough that rendering runs in several chunks, so that thread-count tests compare real partial sums.
#include <cmath>
#include <cstdint>

#include "dedstream/observe/flight_recorder.hpp"

namespace dedstream::test_support {

inline void record_fanned_flights(observe::FlightRecorder& rec, std::int64_t grains) {
    for (std::int64_t g = 0; g < grains; ++g) {
        const double u = static_cast<double>(g) / static_cast<double>(grains);
        rec.on_grain_inserted(g, u * 1e-3, {}, {}, 10e-6 + 10e-6 * u);
        rec.on_free_flight(g, u * 1e-3, {1e-3 * std::sin(7 * u), 0, 0.1e-3}, {0.3 * std::cos(11 * u), 0, 4.0});
        rec.on_grain_left(g, u * 1e-3 + 3e-3, {}, {});
    }
    rec.finish();
}

}  // namespace dedstream::test_support
