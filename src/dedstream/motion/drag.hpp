#pragma once
// One-way drag of a gas on a spherical grain: a = (u - v) / tau * (C_D Re / 24),
// tau = rho_p d^2 / (18 mu), Re = rho_g |u - v| d / mu. The laws differ only
// in the correction C_D Re / 24 (1 in the Stokes limit Re -> 0).
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "dedstream/core/vec3.hpp"
#include "dedstream/model/case.hpp"

namespace dedstream::motion {

// C_D Re / 24 at Reynolds number re >= 0: Schiller-Naumann (1 + 0.15
// Re^0.687 up to Re = 1000, 0.44 Re / 24 above), Putnam (OpenFOAM's
// sphereDrag: 1 + Re^(2/3) / 6 up to 1000, 0.424 Re / 24 above), Stokes (1).
inline double drag_correction(model::DragLaw law, double re) {
    switch (law) {
        case model::DragLaw::schiller_naumann:
            return re <= 1000.0 ? 1.0 + 0.15 * std::pow(re, 0.687) : 0.44 * re / 24.0;
        case model::DragLaw::putnam: return re <= 1000.0 ? 1.0 + std::cbrt(re * re) / 6.0 : 0.424 * re / 24.0;
        case model::DragLaw::stokes: return 1.0;
    }
    return 1.0;
}

// The gas velocity at a point of dedstream's frame: what a drag law needs
// of a flow. Implementations (uniform, jets, a CFD field) live in gas/.
class GasFlow {
public:
    virtual ~GasFlow() = default;
    virtual Vec3 velocity(const Vec3& x) const = 0;
    // A bound on |u| anywhere (for the fast engine's conservative touch predictions).
    virtual double max_speed_m_s() const = 0;
    // The velocity when it is the same everywhere (closed forms exist then).
    virtual std::optional<Vec3> uniform() const { return std::nullopt; }
    // Where the flow is not smooth: the first time s in (min_kink_s, within]
    // at which the parabola x + v s + a s^2 / 2 crosses a surface across
    // which the velocity or its gradient jumps (a jet's exit plane or the end
    // of its core, a grid's cell faces), infinity if none or not known. The
    // integrator ends a step just past it: a step across such a jump costs
    // several rejected tries and a ramp of short steps after them.
    virtual double time_to_kink(const Vec3& /*x*/, const Vec3& /*v*/, const Vec3& /*a*/, double /*within*/) const {
        return std::numeric_limits<double>::infinity();
    }
    static constexpr double min_kink_s = 1e-7;  // closer jumps are stepped across: ~1e-17 m of error
};

// first_plane_crossing for a plane the parabola can reach within `within`.
double first_plane_crossing_within_reach(double c, double b, double a, double within);

// The first s in (GasFlow::min_kink_s, within] at which c + b s + a s^2 / 2
// = 0 (a parabola's signed distance from a plane), infinity if none. Inline:
// most planes a step asks about (a jet's exit and core end, four jets) are
// out of reach, |c + b s + a s^2 / 2| >= |c| - |b| s - |a| s^2 / 2 > 0. The
// margin keeps a root the formula would place at `within`.
inline double first_plane_crossing(double c, double b, double a, double within) {
    const double reach = std::abs(b) * within + 0.5 * std::abs(a) * within * within;
    if (std::abs(c) > reach * (1.0 + 1e-9) + 1e-300) return std::numeric_limits<double>::infinity();
    return first_plane_crossing_within_reach(c, b, a, within);
}

// Drag law and the properties of gas and grain material: the acceleration
// of a grain of radius r at (x, v).
struct Drag {
    model::DragLaw law = model::DragLaw::schiller_naumann;
    double gas_density_kg_m3 = 0.0;
    double gas_viscosity_pa_s = 0.0;
    double grain_density_kg_m3 = 0.0;
    std::shared_ptr<const GasFlow> flow;

    double relaxation_time_s(double radius_m) const {
        const double d = 2.0 * radius_m;
        return grain_density_kg_m3 * d * d / (18.0 * gas_viscosity_pa_s);
    }
    Vec3 acceleration(const Vec3& x, const Vec3& v, double radius_m) const {
        return acceleration(x, v, radius_m, relaxation_time_s(radius_m));
    }
    // With the grain's relaxation time already at hand (an integration step
    // asks ~6 times for one grain): the same numbers.
    Vec3 acceleration(const Vec3& x, const Vec3& v, double radius_m, double relaxation_s) const {
        const Vec3 slip = flow->velocity(x) - v;
        const double re = gas_density_kg_m3 * norm(slip) * 2.0 * radius_m / gas_viscosity_pa_s;
        return slip * (drag_correction(law, re) / relaxation_s);
    }
};

}  // namespace dedstream::motion
