#include "dedstream/gas/gas_model.hpp"

#include <algorithm>

#include "dedstream/core/constants.hpp"
#include "dedstream/gas/flows.hpp"
#include "dedstream/gas/tabulated_flow.hpp"
#include "dedstream/model/size_distribution.hpp"
#include "dedstream/motion/flight_law.hpp"

namespace dedstream::gas {

std::optional<SpeciesPreset> species_preset(std::string_view name) {
    for (const SpeciesPreset& s : species_presets)
        if (s.name == name) return s;
    return std::nullopt;
}

std::shared_ptr<const motion::DragFlightLaw> drag_law_of(const model::Case& c, double carrier_gas_m_s,
                                                         const std::vector<inflow::OutletFrame>& outlets) {
    std::shared_ptr<const motion::GasFlow> flow = flow_of(c, carrier_gas_m_s, outlets);
    if (!flow) return nullptr;
    if (c.gas.model == model::GasModel::jets && c.gas.jets_table_m > 0.0)
        flow = tabulated_jets_of(c, std::dynamic_pointer_cast<const JetsFlow>(flow));
    motion::Drag drag{c.gas.drag, c.gas.density_kg_m3, c.gas.viscosity_pa_s, c.powder.density_kg_m3, flow};
    const model::SizeDistribution sizes = model::SizeDistribution::of(c.powder);
    // Grains leave at most at the carrier-gas speed; a collision can at most
    // double a light grain's speed, and the gas drives grains to its own.
    const double v_max = 2.0 * std::max(carrier_gas_m_s, flow->max_speed_m_s()) + 1.0;
    return std::make_shared<const motion::DragFlightLaw>(motion::FlightLaw::of(c).gravity(), std::move(drag), v_max,
                                                         sizes.min_radius_m(), sizes.max_radius_m(), c.gas.integrator);
}

void DragBodyForce::kick(GrainStore& g, double, double dt) const {
    const motion::Drag& drag = law_->drag();
    for (std::size_t s = 0; s < g.size(); ++s) {
        if (!g.alive[s]) continue;
        const Vec3 a = drag.acceleration(g.position(s), g.velocity(s), g.radius[s]) * dt;
        g.vx[s] += a.x;
        g.vy[s] += a.y;
        g.vz[s] += a.z;
    }
}

}  // namespace dedstream::gas
