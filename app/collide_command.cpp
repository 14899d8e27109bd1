// dedstream collide: one two-grain impact with the stream's contact law and integrator.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "dedstream/core/constants.hpp"
#include "dedstream/engines/two_grain_impact.hpp"
#include "dedstream/io/case_error.hpp"
#include "dedstream/io/impact_input.hpp"

namespace dedstream::app {

namespace {

void print_text(const io::ImpactOptions& a, double r2_um, const engines::ImpactResult& r, double mu) {
    fmt::print("two-grain impact: r = {} and {} um, V = {} m/s, B = {}, f = {} (dt = {:.4g} s), onset phase {}\n",
               a.radius_um, r2_um, a.relative_speed, a.impact_parameter, a.timestep_factor, r.timestep_s,
               a.onset_phase);
    fmt::print(
        "  deflection in the centre-of-mass frame: {:.4f} deg and {:.4f} deg (not the lab-frame rebound "
        "angle of a stream's contacts)\n",
        r.deflection_deg[0], r.deflection_deg[1]);
    fmt::print("  contact: {:.6g} s ({} steps), max overlap {:.4g} m, {}\n", r.contact_seconds, r.contact_steps,
               r.max_overlap_m, r.sliding ? "sliding (Coulomb cap reached)" : "sticking");
    fmt::print("  energy after/before: {:.6f}\n", r.energy_ratio);
    fmt::print("  impulses: normal {:.4g} N s, tangential {:.4g} N s (ratio {:.4f}, mu = {})\n", r.normal_impulse_n_s,
               r.tangential_impulse_n_s, r.tangential_impulse_n_s / r.normal_impulse_n_s, mu);
    for (int i = 0; i < 2; ++i)
        fmt::print("  grain {}: v = ({:.6g}, {:.6g}, {:.6g}) m/s, spin = ({:.6g}, {:.6g}, {:.6g}) rad/s\n", i + 1,
                   r.post_velocity[i].x, r.post_velocity[i].y, r.post_velocity[i].z, r.post_spin[i].x, r.post_spin[i].y,
                   r.post_spin[i].z);
}

int collide(const io::ImpactOptions& a, bool json) {
    const engines::ImpactSetup setup = io::impact_setup(a);
    const engines::ImpactResult r = engines::simulate_impact(setup);
    if (json)
        std::cout << io::impact_json(r).dump() << std::endl;
    else
        print_text(a, std::isnan(a.radius2_um) ? a.radius_um : a.radius2_um, r,
                   setup.contact_case.powder.friction_coefficient);
    return 0;
}

}  // namespace

void add_collide_command(CLI::App& app, int& exit_code) {
    auto a = std::make_shared<io::ImpactOptions>();
    auto json = std::make_shared<bool>(false);
    namespace ranges = io::impact_ranges;
    CLI::App* cmd = app.add_subcommand("collide", "One two-grain impact (centre-of-mass frame, no gravity)");
    cmd->add_option("--radius-um", a->radius_um, fmt::format("Radius of grain 1 [um], {}", ranges::radius))
        ->capture_default_str();
    CLI::Option* radius2 =
        cmd->add_option("--radius2-um", a->radius2_um, "Radius of grain 2 [um] (default: as grain 1)");
    cmd->add_option("--relative-speed", a->relative_speed, fmt::format("Relative speed V [m/s], {}", ranges::speed))
        ->capture_default_str();
    cmd->add_option("--impact-parameter", a->impact_parameter,
                    fmt::format("Offset across V over r1 + r2, {}", ranges::impact_parameter))
        ->capture_default_str();
    cmd->add_option("--timestep-factor", a->timestep_factor,
                    fmt::format("f in dt = f r_min sqrt(rho/E), {}", ranges::timestep_factor))
        ->capture_default_str();
    cmd->add_option("--onset-phase", a->onset_phase,
                    fmt::format("Fraction of the first overlapping step's drift that follows the geometric onset, {}",
                                ranges::onset_phase))
        ->capture_default_str();
    cmd->add_option("--set", a->sets,
                    "Material or contact-law key (powder.material, youngs_modulus_gpa, poisson_ratio, density_kg_m3, "
                    "friction_coefficient; contact.*), e.g. powder.friction_coefficient=0.5")
        ->type_name("KEY=VALUE")
        ->allow_extra_args(false);
    cmd->add_flag("--json", *json, "Print one JSON object on stdout (com_deflection_deg: centre-of-mass frame)");
    cmd->callback([a, json, radius2, &exit_code] {
        // Not given is NaN inside ImpactOptions ("as grain 1"): a NaN given is an error, not that default.
        if (radius2->count() > 0 && std::isnan(a->radius2_um))
            throw io::CaseError(fmt::format("invalid value for --radius2-um: {} (allowed: {})",
                                            radius2->as<std::string>(), io::impact_ranges::radius));
        exit_code = collide(*a, *json);
    });
}

}  // namespace dedstream::app
