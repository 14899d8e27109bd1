#pragma once
// The case's gas as what the engines and observers use: a drag flight law for
// free grains (null when gas.model = "none": the paper's ballistic flight),
// and the body force the time stepper applies to every grain it holds.
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/model/case.hpp"
#include "dedstream/motion/body_force.hpp"
#include "dedstream/motion/drag_flight.hpp"

namespace dedstream::gas {

struct SpeciesPreset {
    std::string_view name;
    double density_kg_m3;  // at 25 C, 1 atm
    double viscosity_pa_s;
    // For the laser's convective cooling (docs/theory/laser.md: sources).
    double conductivity_w_m_k;
    double specific_heat_j_kg_k;
};
inline constexpr SpeciesPreset species_presets[] = {
    {"argon", 1.633, 22.6e-6, 0.01772, 520.3},
    {"nitrogen", 1.145, 17.8e-6, 0.02583, 1041.0},
    {"helium", 0.1636, 19.8e-6, 0.1553, 5193.0},
};
std::optional<SpeciesPreset> species_preset(std::string_view name);

// The drag flight law of the case's gas (null without gas), for the carrier
// gas speed and the outlets of the run's inflow::ResolvedStream, which holds
// the one a run uses.
std::shared_ptr<const motion::DragFlightLaw> drag_law_of(const model::Case& c, double carrier_gas_m_s,
                                                         const std::vector<inflow::OutletFrame>& outlets);

// Drag on the stepper's grains: a(x_k, v) dt added to the half-step velocities.
class DragBodyForce final : public motion::BodyForce {
public:
    explicit DragBodyForce(std::shared_ptr<const motion::DragFlightLaw> law) : law_(std::move(law)) {}
    void kick(GrainStore& grains, double time_s, double dt) const override;

private:
    std::shared_ptr<const motion::DragFlightLaw> law_;
};

}  // namespace dedstream::gas
