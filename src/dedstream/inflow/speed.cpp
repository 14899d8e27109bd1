#include "dedstream/inflow/speed.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/input_error.hpp"
#include "dedstream/inflow/channel_speed.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/model/size_distribution.hpp"

namespace dedstream::inflow {

double carrier_gas_speed_m_s(const model::Nozzle& nozzle, const model::Process& process) {
    if (nozzle.kind == model::NozzleKind::annular) return process.carrier_gas_m3_s / outlet_area_m2(nozzle);
    const double outlet_area = pi * nozzle.outlet_diameter_m * nozzle.outlet_diameter_m / 4.0;
    return process.carrier_gas_m3_s / (nozzle.outlets * outlet_area);
}

double speed_ratio(model::SpeedModel model, double radius_m) {
    if (model != model::SpeedModel::size_dependent) return 1.0;  // (the channel's: grain_speed_m_s)
    const double span = size_dependent_max_radius_m - size_dependent_min_radius_m;
    // Clamped outside Fig. 3's range (only a size distribution reaches there).
    const double r = std::clamp(radius_m, size_dependent_min_radius_m, size_dependent_max_radius_m);
    return 1.0 - 0.5 * (r - size_dependent_min_radius_m) / span;
}

LaunchSpeeds::LaunchSpeeds(const model::Case& c)
    : model_(c.process.speed_model),
      carrier_gas_m_s_(carrier_gas_speed_m_s(c.nozzle, c.process)),
      channel_(model_ == model::SpeedModel::channel ? ChannelSpeeds::of(c) : nullptr) {
    const model::SizeDistribution sizes = model::SizeDistribution::of(c.powder);
    typical_m_s_ = of_radius_m_s(sizes.typical_radius_m());
    // The speed models are monotonic in r: the slowest grain is at one end.
    slowest_m_s_ = std::min(of_radius_m_s(sizes.min_radius_m()), of_radius_m_s(sizes.max_radius_m()));
}

double LaunchSpeeds::of_radius_m_s(double radius_m) const {
    if (channel_) return channel_->exit_speed_m_s(radius_m);
    return carrier_gas_m_s_ * speed_ratio(model_, radius_m);
}

double grain_speed_m_s(const model::Case& c, double radius_m) { return LaunchSpeeds(c).of_radius_m_s(radius_m); }

double typical_grain_speed_m_s(const model::Case& c) { return LaunchSpeeds(c).typical_m_s(); }

void validate_speed_model(const model::Case& c, const KeyText& keys) {
    if (c.powder.size_distribution != model::SizeDistributionKind::mono ||
        c.process.speed_model != model::SpeedModel::size_dependent)
        return;
    const bool diameter_given = keys.given("powder.diameter_um");
    const std::string size_key = diameter_given ? "powder.diameter_um" : "powder.radius_um";
    const double factor = diameter_given ? 2.0 : 1.0;
    const double r = c.powder.radius_m;
    if (r < size_dependent_min_radius_m * (1 - 1e-12) || r > size_dependent_max_radius_m * (1 + 1e-12))
        throw InputError(fmt::format(
            "invalid value for {}: {} (allowed with process.speed_model = \"size-dependent\": {} to {} um, the "
            "range of the paper's Fig. 3)",
            size_key, keys.value(size_key), 15 * factor, 75 * factor));
}

}  // namespace dedstream::inflow
