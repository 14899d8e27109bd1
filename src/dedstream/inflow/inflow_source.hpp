#pragma once
// The stream of grains entering the domain (docs/theory/inflow.md), in order of entry.
//
// The source is engine-independent: it decides when each grain enters, at
// which outlet, where on the disc and with what velocity, using only the seed
// and the grain number. It already avoids overlaps with the grains it emitted
// before, assuming they still fly freely (they are all still next to their
// outlet, where collisions are rare); an engine that finds a real overlap at
// insertion asks for another position with redraw_position().
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "dedstream/core/random.hpp"
#include "dedstream/core/vec3.hpp"
#include "dedstream/inflow/entry_times.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/inflow/resolved_stream.hpp"
#include "dedstream/model/case.hpp"
#include "dedstream/model/size_distribution.hpp"
#include "dedstream/motion/flight_law.hpp"

namespace dedstream::inflow {

struct InflowGrain {
    std::int64_t id = 0;  // 0 .. G-1, in order of entry
    double time_s = 0.0;  // the instant the grain's centre is on the disc
    int outlet = 0;
    Vec3 position;  // at time_s, on the outlet disc
    Vec3 velocity;  // at time_s
    double radius_m = 0.0;
    int placement_attempts = 0;
    RandomGenerator placement_rng{0, RandomStream::grain_placement};  // continues for redraws
};

// Draws a uniformly distributed point on an outlet disc such that a grain of
// radius r lies wholly inside it (centre within d/2 - r of the outlet centre).
Vec3 sample_disc_point(const OutletFrame& outlet, double usable_radius_m, RandomGenerator& rng);

// The launch direction: the outlet axis tilted by psi (uniform on [0, psi_max])
// towards azimuth phi (uniform on [0, 2 pi)) about the axis.
// The dispersion angle psi for a uniform u in [0, 1), by the distribution's
// inverse CDF: uniform_angle psi = psi_max u (the paper's); uniform_cone
// cos psi uniform in [cos psi_max, 1] (directions uniform over the cone's
// solid angle); gaussian psi Rayleigh with scale psi_max (directions Gaussian
// about the axis with that standard deviation per component), cut at 90 deg.
double dispersion_angle(model::DispersionDistribution d, double psi_rad, double u);
// The outlet axis tilted by psi (dispersion_angle of the first draw) towards
// a uniform azimuth (the second draw).
Vec3 sample_direction(const OutletFrame& outlet, double psi_rad, model::DispersionDistribution d, RandomGenerator& rng);

class InflowSource {
public:
    static constexpr int max_placement_attempts = 1000;

    // From the run's resolved stream (outlets, rate, launch speeds); a front
    // end's source resolves its own.
    InflowSource(const model::Case& c, const ResolvedStream& stream);
    explicit InflowSource(const model::Case& c) : InflowSource(c, ResolvedStream(c)) {}

    // The next grain to enter, or nothing once G grains have been emitted.
    std::optional<InflowGrain> next();
    // Time of the next grain without consuming it (infinity when exhausted).
    double peek_time() const;
    std::int64_t emitted() const { return emitted_; }
    std::int64_t total() const { return total_; }

    // Another position on the same disc (the engine found a real overlap);
    // in an annular gap also the direction, which depends on the position.
    // Returns false once max_placement_attempts is reached.
    bool redraw_position(InflowGrain& grain) const;

    const std::vector<OutletFrame>& outlets() const { return outlets_; }
    double rate_per_s() const { return rate_per_s_; }
    const model::SizeDistribution& sizes() const { return sizes_; }

private:
    struct Recent {
        double time_s;
        Vec3 position, velocity;
        double radius_m;
    };
    bool overlaps_recent(int outlet, const Vec3& p, double radius_m, double time_s);
    void place_in_gap(InflowGrain& grain) const;

    model::Case case_;
    motion::FlightLaw law_;
    std::vector<OutletFrame> outlets_;
    double rate_per_s_ = 0.0;
    LaunchSpeeds speeds_;
    model::SizeDistribution sizes_;
    std::int64_t total_ = 0;
    std::int64_t emitted_ = 0;
    EntryTimes entries_;
    std::vector<std::deque<Recent>> recent_;  // per outlet, grains still near the disc
};

}  // namespace dedstream::inflow
