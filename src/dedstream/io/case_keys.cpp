// Every case key, declared once (io/key_schema.hpp says what a declaration
// holds; io/key_builders.hpp the kinds). Sections in case.toml's order; a
// key's range is written here and nowhere else: its allowed text, its check,
// `dedstream keys`, the docs' reference and the bounds tests follow from it.
// Relations between keys (a grain smaller than its outlet, a wall below the
// outlets, ...) are checked by the layers whose assumptions they are (see
// validate_case in case_file.cpp).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <limits>

#include "dedstream/contact/contact_law.hpp"
#include "dedstream/gas/gas_model.hpp"
#include "dedstream/io/key_builders.hpp"
#include "dedstream/io/outputs.hpp"
#include "dedstream/io/psd_file.hpp"
#include "dedstream/model/presets.hpp"

namespace dedstream::io {

std::vector<KeyDecl> declared_keys();

namespace {

using namespace keys;
using model::Case;

// The largest batch any run may have (the cost estimate refuses most long before).
constexpr std::int64_t max_grains = 100'000'000;

// Where keys have an effect.
namespace where {
constexpr Scope discrete{"with nozzle.kind = \"discrete\"",
                         [](const Case& c) { return c.nozzle.kind == model::NozzleKind::discrete; }};
constexpr Scope annular{"with nozzle.kind = \"annular\"",
                        [](const Case& c) { return c.nozzle.kind == model::NozzleKind::annular; }};
constexpr Scope mono{"with powder.size_distribution = \"mono\"",
                     [](const Case& c) { return c.powder.size_distribution == model::SizeDistributionKind::mono; }};
constexpr Scope lognormal{"with powder.size_distribution = \"lognormal\"", [](const Case& c) {
                              return c.powder.size_distribution == model::SizeDistributionKind::lognormal;
                          }};
constexpr Scope table{"with powder.size_distribution = \"table\"",
                      [](const Case& c) { return c.powder.size_distribution == model::SizeDistributionKind::table; }};
constexpr Scope polydisperse{"with powder.size_distribution other than \"mono\"", [](const Case& c) {
                                 return c.powder.size_distribution != model::SizeDistributionKind::mono;
                             }};
constexpr Scope contacts{"with contact.enabled = true", [](const Case& c) { return c.contact.enabled; }};
constexpr Scope hertz_mindlin{"with contact.model = \"hertz_mindlin\"", [](const Case& c) {
                                  return c.contact.enabled && c.contact.model == contact::HertzMindlin::name;
                              }};
// The gas's properties also drive the channel's exit speeds.
constexpr Scope gas_or_channel{"with gas.model other than \"none\", or process.speed_model = \"channel\"",
                               [](const Case& c) {
                                   return c.gas.model != model::GasModel::none ||
                                          c.process.speed_model == model::SpeedModel::channel;
                               }};
constexpr Scope any_gas{"with gas.model other than \"none\"",
                        [](const Case& c) { return c.gas.model != model::GasModel::none; }};
constexpr Scope channel{"with process.speed_model = \"channel\"",
                        [](const Case& c) { return c.process.speed_model == model::SpeedModel::channel; }};
constexpr Scope dispersed{"with process.dispersion > 0", [](const Case& c) { return c.process.dispersion_rad > 0.0; }};
constexpr Scope uniform_gas{"with gas.model = \"uniform\"",
                            [](const Case& c) { return c.gas.model == model::GasModel::uniform; }};
constexpr Scope jets{"with gas.model = \"jets\"", [](const Case& c) { return c.gas.model == model::GasModel::jets; }};
constexpr Scope jets_at_wall{"with gas.model = \"jets\" and a work piece", [](const Case& c) {
                                 return c.gas.model == model::GasModel::jets && c.substrate.enabled();
                             }};
constexpr Scope field{"with gas.model = \"field\"",
                      [](const Case& c) { return c.gas.model == model::GasModel::field; }};
constexpr Scope wall{"with a work piece (substrate.standoff_mm > 0)",
                     [](const Case& c) { return c.substrate.enabled(); }};
constexpr Scope rebounds{
    "with a work piece that grains rebound from (substrate.behaviour = \"rebound\", or a melt pool)",
    [](const Case& c) {
        return c.substrate.enabled() &&
               (c.substrate.behaviour == model::SubstrateBehaviour::rebound || c.substrate.melt_pool_diameter_m > 0.0);
    }};
bool has_output(const Case& c, std::string_view name) {
    return std::find(c.observe.outputs.begin(), c.observe.outputs.end(), name) != c.observe.outputs.end();
}
constexpr Scope density_output{"with the \"density\" output", [](const Case& c) { return has_output(c, "density"); }};
constexpr Scope camera_output{"with the \"camera\" output", [](const Case& c) { return has_output(c, "camera"); }};
constexpr Scope vtk_output{"with the \"vtk\" output", [](const Case& c) { return has_output(c, "vtk"); }};
constexpr Scope laser_on{"with laser.power_w > 0", [](const Case& c) { return c.laser.enabled(); }};
constexpr Scope gas_channel_or_laser{
    "with gas.model other than \"none\", process.speed_model = \"channel\", or laser.power_w > 0", [](const Case& c) {
        return c.gas.model != model::GasModel::none || c.process.speed_model == model::SpeedModel::channel ||
               c.laser.enabled();
    }};
}  // namespace where

// ---- presets and other keys of their own kind

std::string nozzle_presets_allowed() {
    std::string out;
    for (const auto& p : model::nozzle_presets)
        out += fmt::format("{}\"{}\" ({} outlets, R {} mm, d {} mm, {} deg)", out.empty() ? "" : ", ", p.name,
                           p.outlets, p.radial_offset_mm, p.outlet_diameter_mm, p.inclination_deg);
    for (const auto& p : model::annular_presets)
        out += fmt::format(", \"{}\" (annular gap {} to {} mm, {} deg)", p.name, p.inner_radius_mm, p.outer_radius_mm,
                           p.inclination_deg);
    return out;
}

KeyDecl nozzle_preset_key() {
    return custom(
               "nozzle.preset", ValueType::choice, nozzle_presets_allowed(),
               [](Case& c, const toml::node& v, const KeyDecl& self) {
                   auto n = model::nozzle_preset(as_text(self, v));
                   if (!n) reject(self, v);
                   c.nozzle = *n;
               },
               [](const Case& c) { return toml_string(c.nozzle.preset); })
        .fills()
        .means("a named nozzle head: fills the [nozzle] section, whose other keys then override it");
}

std::string material_presets_allowed() {
    std::string out;
    for (const auto& m : model::material_presets)
        out += fmt::format("{}\"{}\" (E {} GPa, nu {}, rho {} kg/m3, mu {})", out.empty() ? "" : ", ", m.name,
                           m.youngs_modulus_gpa, m.poisson_ratio, m.density_kg_m3, m.friction_coefficient);
    return out;
}

KeyDecl material_key() {
    return custom(
               "powder.material", ValueType::choice, material_presets_allowed(),
               [](Case& c, const toml::node& v, const KeyDecl& self) {
                   auto m = model::material_preset(as_text(self, v));
                   if (!m) reject(self, v);
                   c.powder.material = m->material;
                   c.powder.youngs_modulus_pa = m->youngs_modulus_pa;
                   c.powder.poisson_ratio = m->poisson_ratio;
                   c.powder.density_kg_m3 = m->density_kg_m3;
                   c.powder.friction_coefficient = m->friction_coefficient;
                   c.powder.absorptivity = m->absorptivity;
                   c.powder.emissivity = m->emissivity;
                   c.powder.specific_heat_j_kg_k = m->specific_heat_j_kg_k;
                   c.powder.latent_heat_j_kg = m->latent_heat_j_kg;
                   c.powder.solidus_k = m->solidus_k;
                   c.powder.liquidus_k = m->liquidus_k;
               },
               [](const Case& c) { return toml_string(c.powder.material); })
        .fills()
        .means(
            "a named alloy: sets the four material keys below and the laser's six thermal ones, which then "
            "override it");
}

// powder.psd_table: [[diameter_um, cumulative_volume_percent], ...].
constexpr std::string_view psd_table_allowed =
    "a list of [diameter_um, cumulative_volume_percent] rows (laser-diffraction style): at least two, diameters "
    "increasing from 1 to 10000 um, percentages non-decreasing from 0 (the first row) to 100 (the last); between "
    "rows the cumulative volume is linear in ln d ([]: none, for powder.size_distribution other than \"table\")";

std::string psd_table_text(const model::Powder& p) {
    std::string s = "[";
    for (std::size_t k = 0; k < p.psd_diameters_m.size(); ++k)
        s += fmt::format("{}[{}, {}]", k ? ", " : "", exact_number(p.psd_diameters_m[k], units::um),
                         exact_number(p.psd_cumulative_percent[k]));
    return s + "]";
}

KeyDecl psd_table_key() {
    return custom(
        "powder.psd_table", ValueType::table, std::string(psd_table_allowed),
        [](Case& c, const toml::node& v, const KeyDecl& self) {
            const toml::array& rows = as_list(self, v);
            std::vector<double> d_um, pct;
            for (const toml::node& row : rows) {
                const toml::array* pair = row.as_array();
                if (!pair || pair->size() != 2) reject(self, v);
                d_um.push_back(as_number(self, *pair->get(0)));
                pct.push_back(as_number(self, *pair->get(1)));
            }
            if (!d_um.empty()) check_psd_rows(d_um, pct, self.name, psd_table_allowed);
            set_psd_rows(c.powder, d_um, pct);
        },
        [](const Case& c) { return psd_table_text(c.powder); });
}

KeyDecl psd_file_key() {
    return custom(
        "powder.psd_file", ValueType::text,
        "the path of a CSV file with the header diameter_um,cumulative_volume_percent and rows as "
        "powder.psd_table's (read when the case is read; case.toml writes the rows as powder.psd_table)",
        [](Case& c, const toml::node& v, const KeyDecl& self) {
            read_psd_file(c.powder, as_text(self, v), self.name, psd_table_allowed);
        },
        [](const Case&) { return toml_string(""); });
}

KeyDecl dispersion_key() {
    std::string names;
    for (const auto& n : model::dispersion_preset_names())
        names += fmt::format("{}\"{}\" ({} deg), ", names.empty() ? "" : "", n, *model::dispersion_preset_deg(n));
    const Range angle = below(0.0, 90.0);
    KeyDecl k = custom(
        "process.dispersion", ValueType::number_or_choice,
        fmt::format("{}or a half-angle in degrees, {}", names, angle.text()),
        [angle](Case& c, const toml::node& v, const KeyDecl& self) {
            if (auto s = v.as_string()) {
                auto deg = model::dispersion_preset_deg(s->get());
                if (!deg) reject(self, v);
                c.process.dispersion_name = s->get();
                c.process.dispersion_rad = *deg * units::deg;
            } else {
                const double x = as_number(self, v);
                if (!angle.contains(x)) reject(self, v);
                c.process.dispersion_rad = x * units::deg;
                c.process.dispersion_name.clear();
            }
        },
        [](const Case& c) {
            return c.process.dispersion_name.empty() ? exact_number(c.process.dispersion_rad, units::deg)
                                                     : toml_string(c.process.dispersion_name);
        });
    k.unit = unit::deg;
    k.range = angle;
    for (const auto& n : model::dispersion_preset_names()) k.choices.push_back(n);
    return std::move(k).means(
        "psi_max, the half-angle of the cone about each outlet axis within which grains leave (the paper's "
        "dispersion); the model's least known input");
}

std::string contact_models_allowed() {
    return fmt::format(
        "one of \"{}\" (cundall_strack: the paper's linear spring with Coulomb friction; hertz_mindlin: "
        "YADE's Hertz-Mindlin law)",
        fmt::join(contact::law_names(), "\", \""));
}

KeyDecl contact_model_key() {
    KeyDecl k = custom(
        "contact.model", ValueType::choice, contact_models_allowed(),
        [](Case& c, const toml::node& v, const KeyDecl& self) {
            const std::string name = as_text(self, v);
            const std::vector<std::string> names = contact::law_names();
            if (std::find(names.begin(), names.end(), name) == names.end()) reject(self, v);
            c.contact.model = name;
        },
        [](const Case& c) { return toml_string(c.contact.model); });
    k.choices = contact::law_names();
    return std::move(k).means("the contact law between grains").only(where::contacts);
}

KeyDecl species_key() {
    std::string allowed;
    std::vector<std::string> names;
    for (const auto& s : gas::species_presets) {
        allowed += fmt::format("{}\"{}\" ({} kg/m3, {} uPa s)", allowed.empty() ? "" : ", ", s.name, s.density_kg_m3,
                               s.viscosity_pa_s * 1e6);
        names.emplace_back(s.name);
    }
    allowed +=
        ", at 25 C and 1 atm; sets gas.density_kg_m3, gas.viscosity_pa_s, gas.conductivity_w_m_k and "
        "gas.specific_heat_j_kg_k";
    KeyDecl k = custom(
        "gas.species", ValueType::choice, allowed,
        [](Case& c, const toml::node& v, const KeyDecl& self) {
            const auto preset = gas::species_preset(as_text(self, v));
            if (!preset) reject(self, v);
            c.gas.species = std::string(preset->name);
            c.gas.density_kg_m3 = preset->density_kg_m3;
            c.gas.viscosity_pa_s = preset->viscosity_pa_s;
            c.gas.conductivity_w_m_k = preset->conductivity_w_m_k;
            c.gas.specific_heat_j_kg_k = preset->specific_heat_j_kg_k;
        },
        [](const Case& c) { return toml_string(c.gas.species); });
    k.choices = names;
    return std::move(k).means("the gas the grains fly through").only(where::gas_channel_or_laser);
}

std::string outputs_allowed() {
    std::string names;
    for (const auto& n : output_names()) names += (names.empty() ? "\"" : ", \"") + n + "\"";
    return "a list of distinct output names, each one of " + names +
           " (the files a run directory gets beside summary.json and case.toml)";
}

KeyDecl outputs_key() {
    KeyDecl k = custom(
        "observe.outputs", ValueType::text_list, outputs_allowed(),
        [](Case& c, const toml::node& v, const KeyDecl& self) {
            const toml::array& list = as_list(self, v);
            const std::vector<std::string> known = output_names();
            std::vector<std::string> out;
            for (const toml::node& item : list) {
                const std::string name = as_text(self, item);
                if (std::find(known.begin(), known.end(), name) == known.end()) reject(self, v);
                if (std::find(out.begin(), out.end(), name) != out.end()) reject(self, v);
                out.push_back(name);
            }
            c.observe.outputs = out;
        },
        [](const Case& c) {
            std::string s = "[";
            for (std::size_t i = 0; i < c.observe.outputs.size(); ++i)
                s += fmt::format("{}{}", i ? ", " : "", toml_string(c.observe.outputs[i]));
            return s + "]";
        });
    k.choices = output_names();
    return std::move(k).means("the files a run directory gets (run --output NAME adds one)");
}

KeyDecl field_axes_key() {
    return custom(
               "gas.field_axes", ValueType::text_list,
               "a list of 3 distinct field axes with signs, from \"+x\", \"-x\", \"+y\", \"-y\", \"+z\", \"-z\": "
               "the field's axis along dedstream's x, y and z (+z down the head axis), a rotation (no mirror)",
               [](Case& c, const toml::node& v, const KeyDecl& self) {
                   const toml::array& list = as_list(self, v);
                   if (list.size() != 3) reject(self, v);
                   std::array<std::string, 3> axes;
                   int perm[3], used = 0;
                   double sign = 1.0;
                   for (std::size_t i = 0; i < 3; ++i) {
                       axes[i] = as_text(self, *list.get(i));
                       const std::string& a = axes[i];
                       if (a.size() != 2 || (a[0] != '+' && a[0] != '-') || a[1] < 'x' || a[1] > 'z') reject(self, v);
                       perm[i] = a[1] - 'x';
                       if (used & (1 << perm[i])) reject(self, v);
                       used |= 1 << perm[i];
                       if (a[0] == '-') sign = -sign;
                   }
                   // A rotation: the permutation's parity times the signs is +1.
                   const int inversions = (perm[0] > perm[1]) + (perm[0] > perm[2]) + (perm[1] > perm[2]);
                   if ((inversions % 2 ? -sign : sign) < 0.0) reject(self, v);
                   c.gas.field_axes = axes;
               },
               [](const Case& c) {
                   return fmt::format("[{}, {}, {}]", toml_string(c.gas.field_axes[0]),
                                      toml_string(c.gas.field_axes[1]), toml_string(c.gas.field_axes[2]));
               })
        .means("how the field file's axes map onto dedstream's")
        .only(where::field);
}

// ---- the sections

void nozzle_keys(std::vector<KeyDecl>& k) {
    k.push_back(nozzle_preset_key());
    k.push_back(integer(
                    "nozzle.outlets", 1, 64, [](auto& c) -> auto& { return c.nozzle.outlets; })
                    .means("N, the outlets on the circle (discrete nozzle)")
                    .only(where::discrete));
    k.push_back(number("nozzle.radial_offset_mm", unit::mm, above(0, 100),
                       [](auto& c) -> auto& { return c.nozzle.radial_offset_m; }, {"", "DED heads are 10-40 mm across"})
                    .means("R, the outlet centres' distance from the head axis in z = 0")
                    .only(where::discrete));
    k.push_back(number(
                    "nozzle.outlet_diameter_mm", unit::mm, closed(0.05, 20),
                    [](auto& c) -> auto& { return c.nozzle.outlet_diameter_m; })
                    .means("d, each outlet disc's diameter")
                    .only(where::discrete));
    k.push_back(number(
                    "nozzle.inclination_deg", unit::deg, below(0, 90),
                    [](auto& c) -> auto& { return c.nozzle.inclination_rad; })
                    .means("theta, the outlet axes' angle to the head axis (an annular gap's, at its mid-radius)"));
    k.push_back(choice<model::NozzleKind>(
                    "nozzle.kind",
                    {{"discrete", model::NozzleKind::discrete, "nozzle.outlets discs on a circle, the paper's"},
                     {"annular", model::NozzleKind::annular,
                      "a continuous gap between nozzle.annulus_inner_mm and "
                      "nozzle.annulus_outer_mm, every grain aimed at the focus"}},
                    [](auto& c) -> auto& { return c.nozzle.kind; })
                    .means("a discrete coaxial head (outlet discs) or a continuous (annular) one"));
    k.push_back(number(
                    "nozzle.annulus_inner_mm", unit::mm, below(0, 100),
                    [](auto& c) -> auto& { return c.nozzle.annulus_inner_m; })
                    .means("the annular gap's inner radius, in z = 0")
                    .only(where::annular));
    k.push_back(number("nozzle.annulus_outer_mm", unit::mm, above(0, 100),
                       [](auto& c) -> auto& { return c.nozzle.annulus_outer_m; },
                       {"larger than nozzle.annulus_inner_mm by more than the largest grain's diameter", ""})
                    .means("the annular gap's outer radius")
                    .only(where::annular));
    k.push_back(number("nozzle.channel_length_mm", unit::mm, closed(0, 1000),
                       [](auto& c) -> auto& { return c.nozzle.channel_length_m; },
                       {"", "0: the grains leave at process.feed_speed_m_s"})
                    .means("the straight powder channel before the outlets (the annular gap's length): the gas "
                           "accelerates the grains along it (the preset's value; coax12v5's 25 mm is an estimate)")
                    .only(where::channel));
}

void powder_keys(std::vector<KeyDecl>& k) {
    k.push_back(material_key());
    k.push_back(number("powder.youngs_modulus_gpa", unit::gpa, closed(0.1, 1200),
                       [](auto& c) -> auto& { return c.powder.youngs_modulus_pa; }, {"", "soft polymers to diamond"})
                    .means("E, the grains' Young's modulus"));
    k.push_back(number("powder.poisson_ratio", unit::none, closed(0, 0.5),
                       [](auto& c) -> auto& { return c.powder.poisson_ratio; }, {"", "also K_S/K_N"})
                    .means("nu, Poisson's ratio; the Cundall-Strack law's K_S/K_N too"));
    k.push_back(number("powder.density_kg_m3", unit::kg_m3, closed(100, 25000),
                       [](auto& c) -> auto& { return c.powder.density_kg_m3; },
                       {"", "hollow microspheres to osmium, 22590"})
                    .means("rho, the grains' density"));
    k.push_back(number("powder.friction_coefficient", unit::none, closed(0, 10),
                       [](auto& c) -> auto& { return c.powder.friction_coefficient; },
                       {"", "10: practically never sliding"})
                    .means("mu, the Coulomb friction coefficient between grains")
                    .only(where::contacts));
    k.push_back(number("powder.radius_um", unit::um, closed(0.5, 5000),
                       [](auto& c) -> auto& { return c.powder.radius_m; }, {"smaller than the outlet radius", ""})
                    .means("r_p, every grain's radius (a mono powder, the paper's)")
                    .only(where::mono)
                    .exclusive("powder.diameter_um", "the diameter is twice the radius"));
    // Halving is exact: the radius of a diameter reads back bit for bit.
    KeyDecl diameter =
        number("powder.diameter_um", unit::um, closed(1, 10000), [](auto& c) -> auto& { return c.powder.radius_m; },
               {"the grain diameter: instead of powder.radius_um, not with it (case.toml writes the "
                "radius)",
                ""});
    diameter.apply = [r = *diameter.range](Case& c, const toml::node& v, const KeyDecl& self) {
        const double x = as_number(self, v);
        if (!r.contains(x)) reject(self, v);
        c.powder.radius_m = 0.5 * (x * units::um);
    };
    diameter.current = [](const Case& c) { return exact_number(2.0 * c.powder.radius_m, units::um); };
    k.push_back(std::move(diameter)
                    .means("2 r_p, instead of powder.radius_um")
                    .only(where::mono)
                    .alias_of("powder.radius_um", "the diameter is twice the radius"));
    k.push_back(integer(
                    "powder.grains", 1, max_grains, [](auto& c) -> auto& { return c.powder.grains; })
                    .means("G, the grains a run inserts (the batch)"));
    k.push_back(choice<model::SizeDistributionKind>(
                    "powder.size_distribution",
                    {{"mono", model::SizeDistributionKind::mono, "every grain of powder.radius_um, the paper's"},
                     {"lognormal", model::SizeDistributionKind::lognormal,
                      "from the volume-weighted powder.d10_um, d50_um, d90_um of a certificate"},
                     {"table", model::SizeDistributionKind::table, "powder.psd_table or powder.psd_file"}},
                    [](auto& c) -> auto& { return c.powder.size_distribution; })
                    .means("how grain sizes are drawn"));
    k.push_back(number(
                    "powder.d10_um", unit::um, closed(1, 10000), [](auto& c) -> auto& { return c.powder.d10_m; })
                    .means("the certificate's volume-weighted D10")
                    .only(where::lognormal));
    k.push_back(number("powder.d50_um", unit::um, closed(1, 10000), [](auto& c) -> auto& { return c.powder.d50_m; },
                       {"above powder.d10_um", ""})
                    .means("the certificate's volume-weighted D50")
                    .only(where::lognormal));
    k.push_back(number("powder.d90_um", unit::um, closed(1, 10000), [](auto& c) -> auto& { return c.powder.d90_m; },
                       {"above powder.d50_um", ""})
                    .means("the certificate's volume-weighted D90")
                    .only(where::lognormal));
    k.push_back(number("powder.d_min_um", unit::um,
                       or_zero(closed(1, 10000),
                               "default: D50 exp(-2.326 sigma_lo), the volume-weighted 1st "
                               "percentile"),
                       [](auto& c) -> auto& { return c.powder.d_min_m; }, {"below powder.d50_um", ""})
                    .means("the smallest grain of a lognormal powder (the truncation)")
                    .only(where::lognormal));
    k.push_back(number("powder.d_max_um", unit::um,
                       or_zero(closed(1, 10000),
                               "default: D50 exp(2.326 sigma_hi), the volume-weighted 99th "
                               "percentile"),
                       [](auto& c) -> auto& { return c.powder.d_max_m; }, {"above powder.d50_um", ""})
                    .means("the largest grain of a lognormal powder (the truncation)")
                    .only(where::lognormal));
    k.push_back(psd_table_key()
                    .means("a measured cumulative volume distribution")
                    .only(where::table)
                    .exclusive("powder.psd_file", "case.toml writes the file's rows as powder.psd_table"));
    k.push_back(psd_file_key()
                    .means("a measured cumulative volume distribution, from a file")
                    .only(where::table)
                    .alias_of("powder.psd_table", "case.toml writes the file's rows as powder.psd_table"));
}

void process_keys(std::vector<KeyDecl>& k) {
    k.push_back(number("process.carrier_gas_l_min", unit::l_min, closed(0.01, 100),
                       [](auto& c) -> auto& { return c.process.carrier_gas_m3_s; }, {"", "DED nozzles run at 2-20"})
                    .means("phi_g, the carrier gas flow over all outlets; it sets the grains' speed"));
    k.push_back(number("process.deposition_rate_g_min", unit::g_min, closed(0.001, 1000),
                       [](auto& c) -> auto& { return c.process.deposition_rate_kg_s; }, {"", "DED feeds 1-100"})
                    .means("m_dot, the powder feed over all outlets; it sets the insertion rate"));
    k.push_back(dispersion_key());
    k.push_back(choice<model::SpeedModel>(
                    "process.speed_model",
                    {{"size-independent", model::SpeedModel::size_independent, "every grain at the carrier gas speed"},
                     {"size-dependent", model::SpeedModel::size_dependent,
                      "linear from 1 at 15 um to 0.5 at 75 um of it, paper Fig. 3"},
                     {"channel", model::SpeedModel::channel,
                      "each grain's speed from the gas's drag along nozzle.channel_length_mm (gas.drag, gas.species)"}},
                    [](auto& c) -> auto& { return c.process.speed_model; })
                    .means("the grains' speed as they leave the outlets"));
    k.push_back(number(
                    "process.feed_speed_m_s", unit::m_s, closed(0, 100),
                    [](auto& c) -> auto& { return c.process.feed_speed_m_s; })
                    .means("the grains' speed entering the powder channel")
                    .only(where::channel));
    k.push_back(choice<model::DispersionDistribution>(
                    "process.dispersion_distribution",
                    {{"uniform_angle", model::DispersionDistribution::uniform_angle,
                      "psi uniform in [0, psi_max], the paper's"},
                     {"uniform_cone", model::DispersionDistribution::uniform_cone,
                      "directions uniform over the cone's solid angle: cos psi uniform in [cos psi_max, 1]"},
                     {"gaussian", model::DispersionDistribution::gaussian,
                      "directions Gaussian about the axis, process.dispersion the standard deviation per component "
                      "(psi Rayleigh, cut at 90 deg)"}},
                    [](auto& c) -> auto& { return c.process.dispersion_distribution; })
                    .means("how the dispersion angle psi of each grain is drawn")
                    .only(where::dispersed));
    k.push_back(choice<model::InsertionTiming>(
                    "process.insertion",
                    {{"regular", model::InsertionTiming::regular, "grain n at n/N_dot, outlets in turn"},
                     {"poisson", model::InsertionTiming::poisson, "exponential gaps, random outlet"}},
                    [](auto& c) -> auto& { return c.process.insertion; })
                    .means("when grains enter"));
}

void domain_keys(std::vector<KeyDecl>& k) {
    k.push_back(number("domain.half_width_mm", unit::mm, above(0, 1000),
                       [](auto& c) -> auto& { return c.domain.half_width_m; }, {"wider than the outlets", ""})
                    .means("the box |x|, |y| <= half width; a grain leaving it is removed"));
    k.push_back(number(
                    "domain.depth_mm", unit::mm, above(0, 1000), [](auto& c) -> auto& { return c.domain.depth_m; })
                    .means("the box 0 <= z <= depth below the outlets"));
    k.push_back(number_list("domain.standoffs_mm", unit::mm, above(0, 1000), {.non_empty = true, .distinct = true},
                            [](auto& c) -> auto& { return c.domain.standoffs_m; }, {"<= domain.depth_mm", ""})
                    .means("the stand-off planes z = s where collided fractions and the work plane are measured"));
}

void run_keys(std::vector<KeyDecl>& k) {
    k.push_back(
        integer(
            "run.seed", 0, std::numeric_limits<std::int64_t>::max(), [](auto& c) -> auto& { return c.run.seed; })
            .means("the one seed of every random draw: the same case and seed give the same result"));
    k.push_back(choice<model::EngineKind>(
                    "run.engine",
                    {{"fast", model::EngineKind::fast, "exact free flight, steps only in contacts"},
                     {"reference", model::EngineKind::reference, "every step, as YADE"}},
                    [](auto& c) -> auto& { return c.run.engine; })
                    .means("the engine; both give the same results within statistics"));
    k.push_back(number("run.timestep_factor", unit::none, closed(0.001, 1),
                       [](auto& c) -> auto& { return c.run.timestep_factor; },
                       {"", "dt = f r_min sqrt(rho/E); 1 is the paper's; at 0.001 a contact takes ~4500 steps"})
                    .means("f in the time step dt = f r_min sqrt(rho/E)"));
    k.push_back(integer("run.steady_state_grains", 0, max_grains,
                        [](auto& c) -> auto& { return c.run.steady_state_grains; },
                        {"",
                         "0: off; when > 0, powder.grains becomes the smallest batch with this many grains (at "
                         "least, with poisson insertion) in its steady-state window"})
                    .means("a batch sized by its steady-state window instead of powder.grains"));
    k.push_back(integer("run.slab_grains", 0, max_grains, [](auto& c) -> auto& { return c.run.slab_grains; },
                        {"",
                         "0: one serial run; when > 0, the steady-state sample is cut into time slabs of this many "
                         "grains, each run with T_f of lead-in and lead-out, side by side on threads and MPI ranks"})
                    .means("time slabs of the steady-state sample: the measures are the steady state's"));
}

void contact_keys(std::vector<KeyDecl>& k) {
    k.push_back(boolean(
                    "contact.enabled", [](auto& c) -> auto& { return c.contact.enabled; })
                    .means("true: grains collide; false: they pass through each other (the same inflow without "
                           "collisions)"));
    k.push_back(contact_model_key());
    k.push_back(number("contact.restitution", unit::none, closed(0.05, 1),
                       [](auto& c) -> auto& { return c.contact.restitution; },
                       {"",
                        "1: elastic, the paper; cundall_strack gains a normal dashpot, hertz_mindlin YADE's en "
                        "damping"})
                    .means("the head-on coefficient of restitution between grains")
                    .only(where::contacts));
    k.push_back(number("contact.shear_restitution", unit::none,
                       or_zero(closed(0.05, 1), "the same as contact.restitution, as YADE's es = en"),
                       [](auto& c) -> auto& { return c.contact.shear_restitution; },
                       {"only with contact.model = \"hertz_mindlin\"", ""})
                    .means("hertz_mindlin's tangential restitution (YADE's es)")
                    .only(where::hertz_mindlin));
}

void observe_keys(std::vector<KeyDecl>& k) {
    k.push_back(outputs_key());
    k.push_back(number_list(
                    "observe.melt_pool_diameters_mm", unit::mm, closed(0.01, 100), {.distinct = true},
                    [](auto& c) -> auto& { return c.observe.melt_pool_diameters_m; })
                    .means("catchment discs centred on the nozzle axis: the mass fraction landing inside each"));
    k.push_back(number(
                    "observe.profile_bin_mm", unit::mm, closed(0.001, 10),
                    [](auto& c) -> auto& { return c.observe.profile_bin_m; })
                    .means("the width of the radial flux profile's annular bins"));
    k.push_back(number(
                    "observe.caustic_step_mm", unit::mm, or_zero(closed(0.01, 20), "no caustic"),
                    [](auto& c) -> auto& { return c.observe.caustic_step_m; })
                    .means("the caustic's plane spacing (spot size against z, and the waist)"));
    k.push_back(boolean(
                    "observe.collision_effect", [](auto& c) -> auto& { return c.observe.collision_effect; })
                    .means("also run the case without contacts (same inflow) and report the difference of every "
                           "work-plane measure with paired standard errors"));
    k.push_back(boolean(
                    "observe.split_by_collision", [](auto& c) -> auto& { return c.observe.split_by_collision; })
                    .means("also give every stand-off's measures for the grains that collided before it (a contact "
                           "at z <= s) and for those that never did (work_plane.\"s\".collided, .never_collided)"));
    k.push_back(number_list("observe.size_classes_um", unit::um, closed(1, 10000), {.increasing = true},
                            [](auto& c) -> auto& { return c.observe.size_class_edges_m; },
                            {"", "[]: the powder's D10, D50, D90; a mono powder has no classes"})
                    .means("diameters: the edges of the size classes every measure is also given for")
                    .only(where::polydisperse));
    k.push_back(number(
                    "observe.density_interval_us", unit::us, closed(0.01, 1e6),
                    [](auto& c) -> auto& { return c.observe.density_interval_s; })
                    .means("the density samples' interval (paper Fig. 7)")
                    .only(where::density_output));
    k.push_back(number(
                    "observe.density_half_thickness_mm", unit::mm, closed(0.001, 100),
                    [](auto& c) -> auto& { return c.observe.density_half_thickness_m; })
                    .means("the density samples' slice |y| <= value (paper Fig. 7)")
                    .only(where::density_output));
    k.push_back(number("observe.camera_pixel_mm", unit::mm, closed(0.001, 5),
                       [](auto& c) -> auto& { return c.observe.camera_pixel_m; },
                       {"", "at most 4e7 pixels over the domain's x and z"})
                    .means("the camera's pixel edge: its image of the stream, tau(x, z), is averaged over squares "
                           "of this size")
                    .only(where::camera_output));
    k.push_back(number("observe.camera_extinction", unit::none, closed(0.01, 10),
                       [](auto& c) -> auto& { return c.observe.camera_extinction; },
                       {"",
                        "1: the grain's geometric shadow; about 2 for grains much larger than the wavelength, "
                        "counting the light diffracted out of the lens's view"})
                    .means("Q, the extinction efficiency: each grain shadows Q pi r^2 of the camera's image")
                    .only(where::camera_output));
    k.push_back(number("observe.frame_interval_us", unit::us,
                       or_zero(closed(0.01, 1e6), "50 frames spread over the run"),
                       [](auto& c) -> auto& { return c.observe.frame_interval_s; }, {"", "at most 10000 frames"})
                    .means("the \"vtk\" output's grain snapshots: one every interval")
                    .only(where::vtk_output));
}

void gas_keys(std::vector<KeyDecl>& k) {
    k.push_back(choice<model::GasModel>(
                    "gas.model",
                    {{"none", model::GasModel::none, "no gas: the paper's ballistic flight"},
                     {"uniform", model::GasModel::uniform, "gas.velocity_m_s everywhere"},
                     {"jets", model::GasModel::jets,
                      "each outlet's carrier gas as a round free jet, plus the optional shield gas"},
                     {"field", model::GasModel::field, "gas.field_file"}},
                    [](auto& c) -> auto& { return c.gas.model; })
                    .means("the gas that drags the grains (one-way: grains do not move the gas)"));
    k.push_back(
        choice<model::DragLaw>(
            "gas.drag",
            {{"schiller_naumann", model::DragLaw::schiller_naumann, "C_D Re/24 = 1 + 0.15 Re^0.687 up to Re 1000"},
             {"putnam", model::DragLaw::putnam, "OpenFOAM's sphereDrag: 1 + Re^(2/3)/6"},
             {"stokes", model::DragLaw::stokes, "1: linear drag, the limit Re -> 0"}},
            [](auto& c) -> auto& { return c.gas.drag; })
            .means("the drag law on every grain")
            .only(where::gas_or_channel));
    k.push_back(species_key());
    k.push_back(number("gas.density_kg_m3", unit::kg_m3, closed(0.01, 100),
                       [](auto& c) -> auto& { return c.gas.density_kg_m3; }, {"", "overrides the species' density"})
                    .means("the gas density")
                    .only(where::gas_channel_or_laser));
    k.push_back(number("gas.viscosity_pa_s", unit::pa_s, closed(1e-6, 1e-3),
                       [](auto& c) -> auto& { return c.gas.viscosity_pa_s; }, {"", "overrides the species' viscosity"})
                    .means("the gas's dynamic viscosity")
                    .only(where::gas_channel_or_laser));
    k.push_back(number("gas.conductivity_w_m_k", unit::w_m_k, closed(1e-3, 10),
                       [](auto& c) -> auto& { return c.gas.conductivity_w_m_k; },
                       {"", "overrides the species' conductivity"})
                    .means("the gas's thermal conductivity (the grains' convective cooling in the laser)")
                    .only(where::laser_on));
    k.push_back(number("gas.specific_heat_j_kg_k", unit::j_kg_k, closed(100, 20000),
                       [](auto& c) -> auto& { return c.gas.specific_heat_j_kg_k; },
                       {"", "overrides the species' specific heat"})
                    .means("the gas's specific heat at constant pressure (its Prandtl number)")
                    .only(where::laser_on));
    k.push_back(number_list("gas.velocity_m_s", unit::m_s, closed(-100, 100), {.size = 3},
                            [](auto& c) -> auto& { return c.gas.velocity_m_s; },
                            {"", "x, y, z; +z is down the head axis"})
                    .means("the gas velocity of gas.model = \"uniform\"")
                    .only(where::uniform_gas));
    k.push_back(number(
                    "gas.jet_core_diameters", unit::none, closed(0, 50),
                    [](auto& c) -> auto& { return c.gas.jet_core_diameters; })
                    .means("the jets' potential core, in exit diameters")
                    .only(where::jets));
    k.push_back(
        number(
            "gas.jet_spreading", unit::none, closed(0.01, 1), [](auto& c) -> auto& { return c.gas.jet_spreading; })
            .means("the jets' half-width growth d r_half / dx along the axis")
            .only(where::jets));
    k.push_back(number("gas.shield_l_min", unit::l_min, closed(0, 100),
                       [](auto& c) -> auto& { return c.gas.shield_m3_s; }, {"", "0: none"})
                    .means("the shield gas, a jet on the head axis from z = 0")
                    .only(where::jets));
    k.push_back(number(
                    "gas.shield_diameter_mm", unit::mm, closed(0.5, 50),
                    [](auto& c) -> auto& { return c.gas.shield_diameter_m; })
                    .means("the shield-gas jet's exit diameter")
                    .only(where::jets));
    k.push_back(number(
                    "gas.impingement_height_mm", unit::mm,
                    or_zero(closed(0.05, 50), "the combined free jet's half-width at the work piece"),
                    [](auto& c) -> auto& { return c.gas.impingement_height_m; })
                    .means("H: how far above the work piece the jets turn into its stagnation flow")
                    .only(where::jets_at_wall));
    k.push_back(text(
                    "gas.field_file", 4096, [](auto& c) -> auto& { return c.gas.field_file; },
                    "the path of a CSV x,y,z,ux,uy,uz on a regular grid (gzip allowed; '#' lines are comments), for "
                    "gas.model = \"field\"; in a build with VTK also a VTK file (.vti, .vtu, .vtr, .vts, legacy "
                    ".vtk) or an OpenFOAM case (its directory, or a .foam / .OpenFOAM file in it)")
                    .means("a steady gas velocity field from a CFD code")
                    .only(where::field));
    k.push_back(text(
                    "gas.field_array", 256, [](auto& c) -> auto& { return c.gas.field_array; },
                    "\"\" (the array \"U\", else the file's only 3-component array) or the name of a 3-component "
                    "point or cell array of a VTK file or OpenFOAM case: the gas velocity, in m/s")
                    .means("which array of a VTK file or OpenFOAM case is the gas velocity")
                    .only(where::field));
    k.push_back(number("gas.field_length_unit_m", unit::m, closed(1e-6, 1),
                       [](auto& c) -> auto& { return c.gas.field_length_unit_m; }, {"", "0.001 for mm"})
                    .means("the length of the field file's unit")
                    .only(where::field));
    k.push_back(field_axes_key());
    k.push_back(number_list(
                    "gas.field_origin_mm", unit::mm, closed(-1000, 1000), {.size = 3},
                    [](auto& c) -> auto& { return c.gas.field_origin_m; })
                    .means("where the field's origin lies in dedstream's frame")
                    .only(where::field));
    k.push_back(
        choice<bool>(
            "gas.outside",
            {{"still", false, "still gas beyond the field"}, {"error", true, "a grain beyond it stops the run"}},
            [](auto& c) -> auto& { return c.gas.outside_error; })
            .means("what a grain beyond the field meets")
            .only(where::field));
    k.push_back(choice<model::Integrator>(
                    "gas.integrator",
                    {{"dopri5", model::Integrator::dopri5, "Dormand-Prince 5(4), 6 evaluations a step"},
                     {"dop853", model::Integrator::dop853, "Hairer's DOP853, 8(5,3), 12 evaluations a step"}},
                    [](auto& c) -> auto& { return c.gas.integrator; })
                    .means("the Runge-Kutta pair of the grains' free flight under drag (same per-step tolerances)")
                    .only(where::any_gas));
    k.push_back(number("gas.jets_table_um", unit::um, or_zero(closed(5, 1000), "the jets evaluated exactly"),
                       [](auto& c) -> auto& { return c.gas.jets_table_m; },
                       {"", "a tricubic B-spline table of the jets over the stream's box, built once per run"})
                    .means("the grid spacing of the jets' tabulated velocity")
                    .only(where::jets));
}

void substrate_keys(std::vector<KeyDecl>& k) {
    k.push_back(number("substrate.standoff_mm", unit::mm,
                       or_zero(closed(0.1, 1000), "no work piece: the paper's model"),
                       [](auto& c) -> auto& { return c.substrate.standoff_m; },
                       {"below the outlets and less than domain.depth_mm", ""})
                    .means("a flat work piece at z = value"));
    k.push_back(choice<model::SubstrateBehaviour>(
                    "substrate.behaviour",
                    {{"rebound", model::SubstrateBehaviour::rebound, "the contact law against the wall"},
                     {"absorb", model::SubstrateBehaviour::absorb, "a grain that touches the wall lands there"}},
                    [](auto& c) -> auto& { return c.substrate.behaviour; })
                    .means("what the work piece does to a grain that touches it")
                    .only(where::wall));
    k.push_back(number("substrate.restitution", unit::none, above(0, 1),
                       [](auto& c) -> auto& { return c.substrate.restitution; },
                       {"", "a linear normal dashpot; 1: elastic"})
                    .means("the head-on coefficient of restitution against the wall")
                    .only(where::rebounds));
    k.push_back(
        number(
            "substrate.friction", unit::none, closed(0, 10), [](auto& c) -> auto& { return c.substrate.friction; })
            .means("the Coulomb friction coefficient between grain and wall")
            .only(where::rebounds));
    k.push_back(number(
                    "substrate.melt_pool_diameter_mm", unit::mm, or_zero(above(0, 100), "no melt pool"),
                    [](auto& c) -> auto& { return c.substrate.melt_pool_diameter_m; })
                    .means("grains touching the wall inside this disc about the axis are caught")
                    .only(where::wall));
    k.push_back(integer(
                    "substrate.max_impacts", 1, 1000, [](auto& c) -> auto& { return c.substrate.max_impacts; })
                    .means("a rebounding grain's impact of this number lands it (it has settled)")
                    .only(where::rebounds));
}

void powder_thermal_keys(std::vector<KeyDecl>& k) {
    k.push_back(number("powder.absorptivity", unit::none, closed(0, 1),
                       [](auto& c) -> auto& { return c.powder.absorptivity; }, {"", "the material preset's value"})
                    .means("the share of the laser light on a grain's cross-section that it absorbs")
                    .only(where::laser_on));
    k.push_back(number("powder.emissivity", unit::none, closed(0, 1),
                       [](auto& c) -> auto& { return c.powder.emissivity; }, {"", "the material preset's value"})
                    .means("the grains' total hemispherical emissivity (their radiative cooling)")
                    .only(where::laser_on));
    k.push_back(number(
                    "powder.specific_heat_j_kg_k", unit::j_kg_k, closed(50, 5000),
                    [](auto& c) -> auto& { return c.powder.specific_heat_j_kg_k; })
                    .means("the grains' specific heat (constant in the lumped model)")
                    .only(where::laser_on));
    k.push_back(number(
                    "powder.latent_heat_j_kg", unit::j_kg, closed(0, 5e6),
                    [](auto& c) -> auto& { return c.powder.latent_heat_j_kg; })
                    .means("the latent heat of melting, taken up linearly between solidus and liquidus")
                    .only(where::laser_on));
    k.push_back(number("powder.solidus_k", unit::kelvin, closed(200, 5000),
                       [](auto& c) -> auto& { return c.powder.solidus_k; }, {"above laser.ambient_k", ""})
                    .means("where melting starts")
                    .only(where::laser_on));
    k.push_back(number("powder.liquidus_k", unit::kelvin, closed(200, 5000),
                       [](auto& c) -> auto& { return c.powder.liquidus_k; }, {"above powder.solidus_k", ""})
                    .means("where the grain is fully molten")
                    .only(where::laser_on));
}

void laser_keys(std::vector<KeyDecl>& k) {
    k.push_back(number(
                    "laser.power_w", unit::w, or_zero(closed(1e-3, 1e5), "no laser: the paper's model"),
                    [](auto& c) -> auto& { return c.laser.power_w; })
                    .means("the power of a coaxial laser beam down the head axis from z = 0"));
    k.push_back(
        number(
            "laser.wavelength_nm", unit::nm, closed(200, 20000), [](auto& c) -> auto& { return c.laser.wavelength_m; })
            .means("the laser's wavelength (its beam's Rayleigh length)")
            .only(where::laser_on));
    k.push_back(choice<model::LaserProfile>(
                    "laser.profile",
                    {{"gaussian", model::LaserProfile::gaussian, "I = 2P/(pi w^2) exp(-2 r^2/w^2)"},
                     {"top_hat", model::LaserProfile::top_hat, "I = P/(pi w^2) for r <= w"}},
                    [](auto& c) -> auto& { return c.laser.profile; })
                    .means("the beam's intensity across its radius w(z)")
                    .only(where::laser_on));
    k.push_back(number(
                    "laser.waist_diameter_mm", unit::mm, closed(0.01, 50),
                    [](auto& c) -> auto& { return c.laser.waist_diameter_m; })
                    .means("2 w0, the beam's diameter at its waist")
                    .only(where::laser_on));
    k.push_back(
        number(
            "laser.focus_z_mm", unit::mm, closed(-1000, 1000), [](auto& c) -> auto& { return c.laser.focus_z_m; })
            .means("the z of the beam's waist")
            .only(where::laser_on));
    k.push_back(number(
                    "laser.m2", unit::none, closed(1, 1000), [](auto& c) -> auto& { return c.laser.m2; })
                    .means("M^2, the beam quality: z_R = pi w0^2 / (M^2 lambda)")
                    .only(where::laser_on));
    k.push_back(number("laser.extinction_efficiency", unit::none, above(0, 4),
                       [](auto& c) -> auto& { return c.laser.extinction_efficiency; },
                       {"", "1: a grain blocks its geometric cross-section"})
                    .means("Q: each grain shadows Q pi r^2 of the beam")
                    .only(where::laser_on));
    k.push_back(
        number(
            "laser.ambient_k", unit::kelvin, closed(1, 2000), [](auto& c) -> auto& { return c.laser.ambient_k; })
            .means("the grains' temperature at the outlets, the gas's and the surroundings' (radiation)")
            .only(where::laser_on));
}

}  // namespace

std::vector<KeyDecl> declared_keys() {
    std::vector<KeyDecl> k;
    nozzle_keys(k);
    powder_keys(k);
    powder_thermal_keys(k);
    process_keys(k);
    domain_keys(k);
    run_keys(k);
    contact_keys(k);
    observe_keys(k);
    gas_keys(k);
    substrate_keys(k);
    laser_keys(k);
    return k;
}

}  // namespace dedstream::io
