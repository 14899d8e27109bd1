#include "dedstream/io/impact_input.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "dedstream/core/constants.hpp"
#include "dedstream/io/case_error.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/io/toml.hpp"
#include "dedstream/io/toml_input.hpp"

namespace dedstream::io {

namespace {

// Closer grazes than B = 0.99999 lose their overlap in the round-off of the
// set-up; below 1 mm/s or above 10 % of the radius the overlap is below
// round-off or beyond a linear contact.
constexpr double max_overlap_over_radius = 0.1;

void require(bool ok, const std::string& option, double value, const std::string& allowed) {
    if (!ok) throw CaseError(fmt::format("invalid value for {}: {} (allowed: {})", option, value, allowed));
}

// Only the material and the contact law reach an impact: the radii, the speed and the step are options.
void require_material_key(const std::string& assignment) {
    std::string key = assignment.substr(0, assignment.find('='));
    while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
    const std::vector<std::string> keys = impact_keys();
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) return;
    std::string allowed;
    for (const auto& k : keys) allowed += (allowed.empty() ? "" : ", ") + k;
    throw CaseError(fmt::format(
        "invalid --set {} for collide: only the material and the contact law act in an impact (allowed: {}; "
        "the radii, speed and step are --radius-um, --radius2-um, --relative-speed and "
        "--timestep-factor)",
        clipped(key), allowed));
}

void check_options(const ImpactOptions& a, double r2_um) {
    namespace r = impact_ranges;
    require(a.radius_um >= 0.5 && a.radius_um <= 5000, "--radius-um", a.radius_um, r::radius);
    require(r2_um >= 0.5 && r2_um <= 5000, "--radius2-um", r2_um, r::radius);
    require(a.relative_speed >= 1e-3 && a.relative_speed <= 1e3, "--relative-speed", a.relative_speed, r::speed);
    require(a.impact_parameter >= 0 && a.impact_parameter <= 0.99999, "--impact-parameter", a.impact_parameter,
            r::impact_parameter);
    require(a.timestep_factor >= 1e-3 && a.timestep_factor <= 1, "--timestep-factor", a.timestep_factor,
            r::timestep_factor);
    require(a.onset_phase >= 0 && a.onset_phase < 1, "--onset-phase", a.onset_phase, r::onset_phase);
}

// A speed within range can still press soft, dense grains into each other
// further than a linear contact means anything (the grains pass through), or
// make a graze so short that it falls between two steps.
void check_resolvable(const engines::ImpactSetup& setup) {
    const double window = engines::free_overlap_duration_s(setup), dt = engines::impact_timestep_s(setup);
    if (window < dt)
        throw CaseError(fmt::format(
            "invalid combination of --impact-parameter {} and --relative-speed {}: the graze would last {:.3g} s, "
            "less than one step (dt = {:.3g} s), and could fall between two steps (allowed: grazes of at least a "
            "step, 2 (r1 + r2) sqrt(1 - B^2) / V >= dt: here V <= {:.4g} m/s, or a smaller --timestep-factor)",
            setup.impact_parameter, setup.relative_speed_m_s, window, dt, setup.relative_speed_m_s * window / dt));
    const double r_min = std::min(setup.radius1_m, setup.radius2_m);
    const double overlap = engines::head_on_peak_overlap_m(setup);
    if (overlap > max_overlap_over_radius * r_min)
        throw CaseError(fmt::format(
            "invalid value for --relative-speed: {} (allowed: {}; here the head-on overlap V sqrt(m*/K_N) would be "
            "{:.3g} of the smaller radius: at most {:.4g} m/s for these grains)",
            setup.relative_speed_m_s, impact_ranges::speed, overlap / r_min,
            setup.relative_speed_m_s * max_overlap_over_radius * r_min / overlap));
}

nlohmann::ordered_json vec(const Vec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

engines::ImpactSetup impact_setup(const ImpactOptions& a) {
    const double r2_um = std::isnan(a.radius2_um) ? a.radius_um : a.radius2_um;
    check_options(a, r2_um);
    // Material and contact keys come through the case machinery, so they validate the same way.
    toml::table table;
    for (const auto& s : a.sets) {
        require_material_key(s);
        apply_override(table, s);
    }
    engines::ImpactSetup setup;
    setup.radius1_m = a.radius_um * units::um;
    setup.radius2_m = r2_um * units::um;
    setup.relative_speed_m_s = a.relative_speed;
    setup.impact_parameter = a.impact_parameter;
    setup.timestep_factor = a.timestep_factor;
    setup.onset_phase = a.onset_phase;
    setup.contact_case = build_impact_case(table);
    check_resolvable(setup);
    return setup;
}

nlohmann::ordered_json impact_json(const engines::ImpactResult& r) {
    nlohmann::ordered_json j;
    // Named for its frame: a stream's rebound angles (contacts.csv, summary.json) are lab-frame and far smaller.
    j["com_deflection_deg"] = {r.deflection_deg[0], r.deflection_deg[1]};
    j["contact_seconds"] = r.contact_seconds;
    j["contact_steps"] = r.contact_steps;
    j["energy_ratio"] = r.energy_ratio;
    j["post_velocity"] = {vec(r.post_velocity[0]), vec(r.post_velocity[1])};
    j["post_spin"] = {vec(r.post_spin[0]), vec(r.post_spin[1])};
    j["timestep_s"] = r.timestep_s;
    for (const auto& p : r.pair_parameters) j[p.key] = p.value;
    j["normal_impulse_n_s"] = r.normal_impulse_n_s;
    j["tangential_impulse_n_s"] = r.tangential_impulse_n_s;
    j["max_overlap_m"] = r.max_overlap_m;
    j["sliding"] = r.sliding;
    return j;
}

}  // namespace dedstream::io
