#include "dedstream/inflow/crowding.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/input_error.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/inflow/speed.hpp"
#include "dedstream/model/size_distribution.hpp"

namespace dedstream::inflow {

namespace {

// P(N >= n) for N ~ Poisson(mu), summing the smaller side in log space.
double poisson_tail(double mu, double n) {
    if (n <= 0.0) return 1.0;
    if (mu <= 0.0) return 0.0;
    auto term = [mu](double k) { return std::exp(-mu + k * std::log(mu) - std::lgamma(k + 1.0)); };
    double sum = 0.0;
    if (mu < n) {  // terms fall from k = n upwards
        for (double k = n;; k += 1.0) {
            const double t = term(k);
            sum += t;
            if (t <= 1e-17 * sum || t == 0.0) break;
        }
        return std::min(sum, 1.0);
    }
    for (double k = n - 1.0; k >= 0.0; k -= 1.0) {  // the complement: terms fall from k = n - 1 downwards
        const double t = term(k);
        sum += t;
        if (t <= 1e-17 * sum) break;
    }
    return std::max(1.0 - sum, 0.0);
}

// How long a grain keeps a place on its disc: until it has moved a diameter
// along the outlet axis.
// Over a size distribution: the number-mean of 2 r / v(r).
double holding_time_s(const model::Case& c) {
    const model::SizeDistribution sizes = model::SizeDistribution::of(c.powder);
    const LaunchSpeeds speeds(c);
    if (!sizes.is_mono())
        return sizes.number_mean(
            [&](double r) { return 2.0 * r / (speeds.of_radius_m_s(r) * std::cos(c.process.dispersion_rad)); });
    const double axial = speeds.typical_m_s() * std::cos(c.process.dispersion_rad);
    return 2.0 * sizes.typical_radius_m() / axial;
}

}  // namespace

double outlet_volume_fraction(const model::Case& c) {
    const double area = outlet_area_m2(c.nozzle);
    return c.process.deposition_rate_kg_s / c.powder.density_kg_m3 / (area * typical_grain_speed_m_s(c));
}

// Half the outlet's area over a grain's cross-section: the number-mean one
// (<r^2>) over a size distribution; an annular gap is one outlet.
double disc_capacity(const model::Case& c) {
    const model::SizeDistribution sizes = model::SizeDistribution::of(c.powder);
    if (sizes.is_mono() && c.nozzle.kind == model::NozzleKind::discrete) {
        const double ratio = 0.5 * c.nozzle.outlet_diameter_m / sizes.typical_radius_m();
        return std::max(1.0, std::floor(0.5 * ratio * ratio));
    }
    const double per_outlet = outlet_area_m2(c.nozzle) / outlet_count(c.nozzle);
    const double cross_section = pi * sizes.number_mean([](double r) { return r * r; });
    return std::max(1.0, std::floor(0.5 * per_outlet / cross_section));
}

double expected_unplaceable_grains(const model::Case& c) {
    const double G = static_cast<double>(c.powder.grains);
    const double per_outlet_rate = insertion_rate_per_s(c.powder, c.process) / outlet_count(c.nozzle);
    const double held = per_outlet_rate * holding_time_s(c);  // grains on the disc when one arrives
    const double capacity = disc_capacity(c);
    if (c.process.insertion == model::InsertionTiming::regular) return std::floor(held) >= capacity ? G : 0.0;
    return G * poisson_tail(held, capacity);
}

void validate_crowding(const model::Case& c, const KeyText& keys) {
    constexpr double max_volume_fraction = 0.1, max_unplaceable = 1e-3;
    const double fraction = outlet_volume_fraction(c);
    if (!(fraction <= max_volume_fraction))
        throw InputError(fmt::format(
            "invalid combination of process.deposition_rate_g_min = {} and process.carrier_gas_l_min = {} (with "
            "powder.density_kg_m3 = {}): the powder would fill {:.3g} % of the stream's volume at the outlets "
            "(allowed: at most {} %, a dilute stream as the model assumes; DED streams carry under 1 %)",
            keys.value("process.deposition_rate_g_min"), keys.value("process.carrier_gas_l_min"),
            keys.value("powder.density_kg_m3"), 100.0 * fraction, 100.0 * max_volume_fraction));
    const double unplaceable = expected_unplaceable_grains(c);
    if (unplaceable <= max_unplaceable) return;
    const std::string size_key = keys.given("powder.diameter_um") ? "powder.diameter_um" : "powder.radius_um";
    // A wide cone slows the grains along the outlet axis, so they hold their place longer: say so when it
    // is a cause (at 89.999 deg the axial speed is 2e-5 of the speed).
    const double axial_share = std::cos(c.process.dispersion_rad);
    const std::string dispersion_hint =
        axial_share < 0.9 ? fmt::format(
                                ", a smaller process.dispersion (at {} the grains' axial speed is {:.3g} % of "
                                "their speed)",
                                keys.value("process.dispersion"), 100.0 * axial_share)
                          : "";
    throw InputError(fmt::format(
        "invalid combination of {} = {}, nozzle.outlet_diameter_mm = {}{} and process.insertion = "
        "\"{}\": about {:.3g} of the {} grains would find their outlet full (a disc holds about {} grains side "
        "by side, and a grain keeps its place for 2r / v) (allowed: cases where fewer than {} are expected); use "
        "smaller grains, a wider outlet, a lower process.deposition_rate_g_min{}{}",
        size_key, keys.value(size_key), keys.value("nozzle.outlet_diameter_mm"),
        axial_share < 0.9 ? ", process.dispersion = " + keys.value("process.dispersion") : "",
        model::to_string(c.process.insertion), unplaceable, c.powder.grains, disc_capacity(c), max_unplaceable,
        dispersion_hint,
        c.process.insertion == model::InsertionTiming::poisson ? " or process.insertion = \"regular\"" : ""));
}

}  // namespace dedstream::inflow
