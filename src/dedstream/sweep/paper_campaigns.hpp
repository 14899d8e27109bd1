#pragma once
// The campaigns of Mede & Godec (2024) (docs/theory/statistics.md#campaigns) as
// sweeps and runs.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "dedstream/io/toml.hpp"
#include "dedstream/model/case.hpp"
#include "dedstream/sweep/sweep_spec.hpp"

namespace dedstream::sweep {

// One variant of a study that compares models (the "models" study): the
// value it gives each variant key, and the variant it is compared with.
struct Variant {
    std::string name;          // "hertz_mindlin_e0.9"
    std::string compare_with;  // a variant's name; "" for the reference model itself
    toml::array values;        // one per variant key, in the order of the campaign's variant axes
};

struct Campaign {
    std::string name;  // "fig4", "fig5", "fig6"
    std::string title;
    SweepSpec spec;
    // Empty: the points are the cartesian grid of spec.axes. Otherwise the
    // last variants.front().values.size() axes are the variant keys (each
    // with every value some variant gives it, for campaign.json), and the
    // points are the grid of the other axes times the variants, not the
    // product of all axes (campaign_points).
    std::vector<Variant> variants;
};

// The points of a campaign, validated and estimated as sweep points: the
// grid, or (with variants) every grid point under every variant, in grid
// order and, within a grid point, variant order. The variants of one grid
// point share its seed (derived from the base seed and the grid values
// only): they see the same stream of grains wherever the variant leaves the
// inflow alone, so their differences are the models' and not the draws'.
std::vector<SweepPoint> campaign_points(const Campaign& c);

// Fig. 4: 4 fluxes x 7 radii x 9 rates, medium dispersion, size-independent.
// Fig. 5: 4 L/min, medium, both speed models x radii x rates.
// Fig. 6: 4 L/min, size-independent, three dispersions x radii x rates.
// With Fig. 4 also "sensitivity": the stated points under both insertion
// timings and two step factors; with Fig. 8 "fig8_convergence": the Fig. 8
// cases for f = 1 ... 0.05 at one seed.
// `base` is the case every point starts from (grains, seed, insertion, ...).
std::vector<Campaign> paper_sweeps(const toml::table& base, const std::vector<int>& figures);

// Studies beyond the paper, by name:
//   "workplane"   Fig. 4's 252 points, each with observe.collision_effect:
//                 every work-plane measure with and without contacts, and their
//                 paired difference (caustic off: not needed for the maps);
//   "batch_size"  the densest (2 L/min) and the default (4 L/min) points at
//                 15 um, 50 g/min for batches of 10^3 ... 10^5 grains: batch
//                 against steady-state values;
//   "models"      the Fig. 7/8 (= default) point, 4 L/min, and the densest
//                 Fig. 4 point, 2 L/min, both 15 um and 50 g/min, under the
//                 variants of model_variants(): contact law, restitution,
//                 powder size distribution, nozzle kind, each against the
//                 paper's model (or the mono powder of the same D50);
//   "gas"         the paper's caveat (the carrier gas left out), measured: the
//                 Fig. 7/8 cases and the Fig. 4 corners with gas.model none and
//                 jets, without and with a rebounding work piece at 13 mm
//                 (gas_runs: run directories, for the per-grain files);
//   "laser"       the laser in the powder stream at the default case: feed rate
//                 10 ... 50 g/min under the variants of laser_variants() (laser
//                 power 0.5, 1 and 2 kW, each with contacts on and off); the
//                 attenuation, the arrival temperatures and the melted mass
//                 fraction of the summary's laser section.
// "gas" and "laser" are not in reproduce's default list.
std::vector<std::string> study_names();

// The "models" study's variant keys and variants, in the order of its table.
std::vector<std::string> model_variant_keys();
std::vector<Variant> model_variants();

// The "laser" study's variant keys (laser.power_w, contact.enabled) and
// variants, named "<P>w_contacts_on|off" (e.g. "1000w_contacts_off"); each
// "off" is compared with the "on" of its power. The variants of one feed rate
// share its seed: one stream of grains under every power and both contact
// settings, so that the attenuation does not change with the power and the
// contacts' change is paired.
std::vector<std::string> laser_variant_keys();
std::vector<Variant> laser_variants();
inline constexpr double laser_study_powers_w[] = {500.0, 1000.0, 2000.0};
inline constexpr std::int64_t laser_study_rates_g_min[] = {10, 20, 30, 40, 50};
std::vector<Campaign> study_sweeps(const toml::table& base, const std::vector<std::string>& studies);

// Figs. 7 and 8: 4 L/min, 50 g/min, 15 um, size-independent, one axis:
// process.dispersion = "none", "medium", "strong"; every contact and the
// density samples (every sample_interval_us) are written.
Campaign density_campaign(const toml::table& base, double sample_interval_us = 20.0);

// The runs of density_campaign, one per value of its axis, named by the
// value ("none", ...). They keep the base seed: unlike a sweep's points,
// they are one stream of grains seen under three dispersions.
struct NamedCase {
    std::string name;
    std::vector<std::pair<std::string, std::string>> values;  // (axis key, value as text)
    model::Case case_;
    // Written into the run's campaign.json entry as they are (the gas study:
    // which point, which gas, which work piece); empty for the density runs.
    std::vector<std::pair<std::string, std::string>> labels = {};
};
std::vector<NamedCase> density_runs(const toml::table& base, double sample_interval_us = 20.0);

// The "gas" study: 7 points (the Fig. 7/8 cases, 4 L/min, 15 um, dispersion
// none / medium / strong; the Fig. 4 corners, medium, r = 15 and 75 um at 2
// and 8 L/min; all 50 g/min, size-independent speeds), each with gas.model
// none and jets (argon, Schiller-Naumann: the keys' defaults), each without a
// work piece and with a rebounding one at 13 mm (substrate.* below). The four
// runs of a point share one seed, derived from the base seed and the point's
// values, so that their differences are the gas's and the wall's, paired over
// one stream of grains. Every run writes contacts.csv and crossings.csv (and
// substrate.csv with the wall): the per-grain files the split into collided
// and never-collided grains is computed from. The campaign's axes are those
// five keys (campaign.json); the runs are named <point>.gas_<model>.<open|wall13>.
Campaign gas_campaign(const toml::table& base);
std::vector<NamedCase> gas_runs(const toml::table& base);
// The runs with the wall insert a fifth of the grains (at least one): with
// jets a rebounding grain is blown back onto the wall again and again, and
// such a run costs many times its open run (README: the cost). Both gases of a
// point see the same grains, so the pair stays paired.
constexpr std::int64_t gas_study_wall_grains(std::int64_t grains) { return grains / 5 > 0 ? grains / 5 : 1; }
inline constexpr double gas_study_wall_standoff_mm = 13.0;
inline constexpr double gas_study_melt_pool_mm = 1.0;

// How a campaign's directory was filled by this invocation.
struct CampaignTiming {
    double elapsed_seconds = 0.0;  // wall time spent on it now
    std::int64_t computed = 0;     // points run now
    std::int64_t reused = 0;       // points found done
};

// DIR/campaign.json: the campaign's name, title, axes (key -> values, in
// order), the base case (every key explicit; axis keys replaced per point)
// and one entry per point: its axis values, where its result is ("id" of
// DIR/points/<id>.json, or "dir" of a run directory) and the values derived
// from it that readers need (grain_speed_m_s and wall_seconds from its stored
// summary, dispersion_deg from its case), plus the timing. Readers of DIR
// (the Python figures) take all of this from here, so they never repeat the
// campaigns or recompute physics. Every point must be complete. The runs'
// version (density runs) adds density_slice_half_width_mm.
void write_campaign_json(const Campaign& c, const std::vector<SweepPoint>& points, const std::filesystem::path& dir,
                         const CampaignTiming& timing);
void write_campaign_json(const Campaign& c, const std::vector<NamedCase>& runs, const std::filesystem::path& dir,
                         const CampaignTiming& timing);

// What `reproduce --set KEY=VALUE` may change. A key a selected campaign
// fixes (an axis, or a value it sets) would be dropped there while meta.json
// and report.md listed it as applied, and "3 of 3 within tolerance" reported
// a case never run: such keys are refused (CaseError naming the campaigns).
// Refused too: powder.grains (--grains sets it) and domain.standoffs_mm (the
// paper reports 13 and 20 mm). A key that only a side campaign (sensitivity,
// fig8_convergence, and every key of the studies beyond the paper) varies or
// sets by design is applied everywhere else; the result says where it is not,
// for meta.json.
struct OverrideReach {
    std::string assignment;                   // "process.insertion=poisson"
    std::vector<std::string> not_applied_in;  // campaigns whose axis it is
};
std::vector<OverrideReach> check_reproduce_overrides(const std::vector<std::string>& sets,
                                                     const std::vector<int>& figures,
                                                     const std::vector<std::string>& studies = {});

}  // namespace dedstream::sweep
