#include "dedstream/inflow/inflow_source.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/input_error.hpp"

namespace dedstream::inflow {

Vec3 sample_disc_point(const OutletFrame& outlet, double usable_radius_m, RandomGenerator& rng) {
    const double rho = usable_radius_m * std::sqrt(rng.uniform());
    const double alpha = 2.0 * pi * rng.uniform();
    return outlet.centre + outlet.radial * (rho * std::cos(alpha)) + outlet.tangential * (rho * std::sin(alpha));
}

double dispersion_angle(model::DispersionDistribution d, double psi_rad, double u) {
    switch (d) {
        case model::DispersionDistribution::uniform_angle: return psi_rad * u;
        case model::DispersionDistribution::uniform_cone: return std::acos(1.0 - u * (1.0 - std::cos(psi_rad)));
        case model::DispersionDistribution::gaussian: {
            if (!(psi_rad > 0.0)) return 0.0;
            // F(psi) = (1 - exp(-psi^2 / 2 s^2)) / (1 - exp(-(pi/2)^2 / 2 s^2)) on [0, pi/2).
            const double cut = -std::expm1(-0.5 * (0.5 * pi / psi_rad) * (0.5 * pi / psi_rad));
            return psi_rad * std::sqrt(-2.0 * std::log1p(-u * cut));
        }
    }
    return psi_rad * u;
}

Vec3 sample_direction(const OutletFrame& outlet, double psi_rad, model::DispersionDistribution d,
                      RandomGenerator& rng) {
    const double psi = dispersion_angle(d, psi_rad, rng.uniform());
    const double phi = 2.0 * pi * rng.uniform();
    const Vec3 across = outlet.radial * std::cos(phi) + outlet.tangential * std::sin(phi);
    return outlet.axis * std::cos(psi) + across * std::sin(psi);
}

InflowSource::InflowSource(const model::Case& c, const ResolvedStream& stream)
    : case_(c),
      law_(stream.law),
      outlets_(stream.outlets),
      rate_per_s_(stream.insertion_rate_per_s),
      speeds_(stream.speeds),
      sizes_(model::SizeDistribution::of(c.powder)),
      total_(c.powder.grains),
      entries_(c, rate_per_s_),
      recent_(static_cast<std::size_t>(outlet_count(c.nozzle))) {}

double InflowSource::peek_time() const {
    return emitted_ < total_ ? entries_.time_s() : std::numeric_limits<double>::infinity();
}

bool InflowSource::overlaps_recent(int outlet, const Vec3& p, double radius_m, double time_s) {
    auto& recent = recent_[static_cast<std::size_t>(outlet)];
    const Vec3& axis = outlets_[static_cast<std::size_t>(outlet)].axis;
    const Vec3& centre = outlets_[static_cast<std::size_t>(outlet)].centre;
    // Forget grains that have flown clear of the disc: they can overlap no new grain.
    while (!recent.empty()) {
        const Recent& old = recent.front();
        const Vec3 at = law_.advance_position(old.position, old.velocity, time_s - old.time_s);
        const double height = dot(at - centre, axis);
        if (height > old.radius_m + 2.0 * sizes_.max_radius_m() && dot(old.velocity, axis) > 0.0)
            recent.pop_front();
        else
            break;
    }
    for (const Recent& old : recent) {
        const Vec3 at = law_.advance_position(old.position, old.velocity, time_s - old.time_s);
        const double contact = old.radius_m + radius_m;
        if (norm2(at - p) < contact * contact) return true;
    }
    return false;
}

bool InflowSource::redraw_position(InflowGrain& grain) const {
    if (grain.placement_attempts >= max_placement_attempts) return false;
    if (case_.nozzle.kind == model::NozzleKind::annular) {
        place_in_gap(grain);
        ++grain.placement_attempts;
        return true;
    }
    // The grain lies wholly inside its outlet: its centre within d/2 - r of the centre.
    const double usable_radius_m = 0.5 * case_.nozzle.outlet_diameter_m - grain.radius_m;
    grain.position =
        sample_disc_point(outlets_[static_cast<std::size_t>(grain.outlet)], usable_radius_m, grain.placement_rng);
    ++grain.placement_attempts;
    return true;
}

// Annular gap: a place uniform over the gap's area, then the channel's
// direction there (its meridional plane at the channel's angle), dispersed
// as from a discrete outlet.
void InflowSource::place_in_gap(InflowGrain& grain) const {
    const double u_area = grain.placement_rng.uniform();
    const double u_azimuth = grain.placement_rng.uniform();
    grain.position = sample_annulus_point(case_.nozzle, grain.radius_m, u_area, u_azimuth);
    const OutletFrame frame = channel_frame(case_.nozzle, grain.position);
    grain.velocity = sample_direction(frame, case_.process.dispersion_rad, case_.process.dispersion_distribution,
                                      grain.placement_rng) *
                     speeds_.of_radius_m_s(grain.radius_m);
}

std::optional<InflowGrain> InflowSource::next() {
    if (emitted_ >= total_) return std::nullopt;
    InflowGrain g;
    g.id = emitted_;
    g.time_s = entries_.time_s();
    g.outlet = entries_.outlet();
    RandomGenerator size_rng(case_.run.seed, RandomStream::grain_size, static_cast<std::uint64_t>(g.id));
    g.radius_m = sizes_.sample_radius_m(size_rng);
    g.placement_rng = RandomGenerator(case_.run.seed, RandomStream::grain_placement, static_cast<std::uint64_t>(g.id));
    if (case_.nozzle.kind == model::NozzleKind::discrete) {  // the direction first, then the place (the paper's order)
        const OutletFrame& outlet = outlets_[static_cast<std::size_t>(g.outlet)];
        g.velocity = sample_direction(outlet, case_.process.dispersion_rad, case_.process.dispersion_distribution,
                                      g.placement_rng) *
                     speeds_.of_radius_m_s(g.radius_m);
    }
    do {
        if (!redraw_position(g))
            throw InputError(
                fmt::format("outlet {} is saturated: no free place on its disc for grain {} after 1000 draws; lower "
                            "process.deposition_rate_g_min, raise process.carrier_gas_l_min or use smaller grains",
                            g.outlet, g.id));
    } while (overlaps_recent(g.outlet, g.position, g.radius_m, g.time_s));
    recent_[static_cast<std::size_t>(g.outlet)].push_back({g.time_s, g.position, g.velocity, g.radius_m});
    ++emitted_;
    entries_.next();
    return g;
}

}  // namespace dedstream::inflow
