#pragma once
// Grain speeds at the outlets (docs/theory/inflow.md#speed, paper Fig. 3).
#include <memory>

#include "dedstream/core/key_text.hpp"
#include "dedstream/model/case.hpp"

namespace dedstream::inflow {

// v_g = phi_g / (N pi d^2 / 4): carrier gas, uniform over the outlet discs
// (annular: phi_g / the gap's area).
double carrier_gas_speed_m_s(const model::Nozzle& nozzle, const model::Process& process);

// Radii over which the paper defines the size-dependent speed ratio.
inline constexpr double size_dependent_min_radius_m = 15e-6;
inline constexpr double size_dependent_max_radius_m = 75e-6;

// v_p / v_g: 1 for size-independent speeds; for size-dependent speeds a linear
// fall from 1 at 15 um to 0.5 at 75 um, clamped outside that interval.
double speed_ratio(model::SpeedModel model, double radius_m);

class ChannelSpeeds;

// The launch speeds of a case's grains, resolved once: the carrier gas's at
// the outlets, each radius's under the case's speed model (the channel
// model's table looked up once), the typical grain's and the slowest's. The
// one place these are derived; a run reads them from its
// inflow::ResolvedStream.
class LaunchSpeeds {
public:
    explicit LaunchSpeeds(const model::Case& c);
    double carrier_gas_m_s() const { return carrier_gas_m_s_; }
    // The launch speed of a grain of radius r.
    double of_radius_m_s(double radius_m) const;
    // The powder's typical grain's (SizeDistribution::typical_radius_m).
    double typical_m_s() const { return typical_m_s_; }
    // The slowest any grain of the powder can have.
    double slowest_m_s() const { return slowest_m_s_; }

private:
    model::SpeedModel model_;
    double carrier_gas_m_s_;
    std::shared_ptr<const ChannelSpeeds> channel_;  // with process.speed_model = "channel" only
    double typical_m_s_ = 0.0, slowest_m_s_ = 0.0;
};

// For front ends that ask one speed of a case (a run reads its LaunchSpeeds).
double grain_speed_m_s(const model::Case& c, double radius_m);
double typical_grain_speed_m_s(const model::Case& c);

// Refuses (InputError) a mono powder outside Fig. 3's 15-75 um with the
// size-dependent speeds, which the paper defines only there.
void validate_speed_model(const model::Case& c, const KeyText& keys);

}  // namespace dedstream::inflow
