#include "dedstream/io/case_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "dedstream/contact/contact_law.hpp"
#include "dedstream/core/constants.hpp"
#include "dedstream/gas/gas_model.hpp"
#include "dedstream/inflow/crowding.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/inflow/speed.hpp"
#include "dedstream/inflow/steady_state.hpp"
#include "dedstream/io/outputs.hpp"
#include "dedstream/io/toml_input.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/model/size_distribution.hpp"

namespace dedstream::io {

namespace {

// The value as the user wrote it (TOML syntax), for error messages.
std::string show(const toml::node& node) {
    if (auto s = node.as_string()) return fmt::format("\"{}\"", clipped(s->get()));  // a 50 MB string is not echoed
    if (auto i = node.as_integer()) return std::to_string(i->get());
    if (auto f = node.as_floating_point()) {
        // 1e3 is a float: show it as one (1000.0), or "1000 (allowed: an integer)" reads as a contradiction.
        const double x = f->get();
        if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 1e16) return fmt::format("{:.1f}", x);
        return fmt::format("{}", x);
    }
    if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
    if (auto a = node.as_array()) {
        std::string out = "[";
        for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + show(*a->get(i));
        return out + "]";
    }
    if (node.is_table()) return "{...} (a table)";
    std::ostringstream out;
    out << node.type();
    return out.str();
}

[[noreturn]] void reject(std::string_view key, const toml::node& value, std::string_view allowed) {
    throw CaseError(fmt::format("invalid value for {}: {} (allowed: {})", key, clipped(show(value), 200), allowed));
}

double as_number(std::string_view key, const toml::node& v, std::string_view allowed) {
    double x;
    if (auto i = v.as_integer())
        x = static_cast<double>(i->get());
    else if (auto f = v.as_floating_point())
        x = f->get();
    else
        reject(key, v, allowed);
    if (!std::isfinite(x)) reject(key, v, allowed);
    return x;
}

std::int64_t as_integer(std::string_view key, const toml::node& v, std::string_view allowed) {
    if (auto i = v.as_integer()) return i->get();
    if (auto f = v.as_floating_point();
        f && std::isfinite(f->get()) && f->get() == std::floor(f->get()) && std::fabs(f->get()) < 1e16)
        throw CaseError(
            fmt::format("invalid value for {}: {}, a floating-point number (allowed: {}; write it "
                        "without a decimal point or exponent: {:.0f})",
                        key, show(v), allowed, f->get()));
    reject(key, v, allowed);
}

bool as_bool(std::string_view key, const toml::node& v, std::string_view allowed) {
    if (auto b = v.as_boolean()) return b->get();
    reject(key, v, allowed);
}

std::string as_string(std::string_view key, const toml::node& v, std::string_view allowed) {
    if (auto s = v.as_string()) {
        // A file name with a NUL opened the name before it; a name of a material matched nothing, unsaid.
        if (s->get().find('\0') != std::string::npos)
            throw CaseError(fmt::format("invalid value for {}: {} (a NUL character inside it; allowed: {})", key,
                                        clipped(show(v), 200), allowed));
        return s->get();
    }
    reject(key, v, allowed);
}

// A number in (lo, hi] or [lo, hi] etc.; `allowed` is the human text of the rule.
double number_in(std::string_view key, const toml::node& v, std::string_view allowed, double lo, double hi,
                 bool lo_open, bool hi_open) {
    const double x = as_number(key, v, allowed);
    const bool ok_lo = lo_open ? x > lo : x >= lo;
    const bool ok_hi = hi_open ? x < hi : x <= hi;
    if (!ok_lo || !ok_hi) reject(key, v, allowed);
    return x;
}
// A number in `unit`s from lo to hi (closed), as SI. The bounds are physical,
// so the SI value is always a finite, normal number.
double ranged_si(std::string_view key, const toml::node& v, std::string_view allowed, double lo, double hi,
                 double unit) {
    return number_in(key, v, allowed, lo, hi, false, false) * unit;
}

// A list of distinct numbers of mm from lo to hi, as SI (an empty list is allowed).
std::vector<double> distinct_mm(std::string_view key, const toml::node& v, std::string_view allowed, double lo,
                                double hi) {
    const toml::array* list = v.as_array();
    if (!list) reject(key, v, allowed);
    std::vector<double> out;
    for (const toml::node& item : *list) {
        const double si = ranged_si(key, item, allowed, lo, hi, units::mm);
        if (std::find(out.begin(), out.end(), si) != out.end()) reject(key, v, allowed);
        out.push_back(si);
    }
    return out;
}

using Apply = std::function<void(model::Case&, const toml::node&, std::string_view key, std::string_view allowed)>;

struct KeySpec {
    std::string_view key;
    std::string_view allowed;
    Apply apply;
    std::function<std::string(const model::Case&)> current;  // value as TOML text
    bool written = true;  // in case.toml (an alternative spelling of another key is not)
};

std::string q(const std::string& s) { return "\"" + s + "\""; }

// The allowed texts of the preset keys, built once from the preset tables.
std::string_view nozzle_presets_allowed() {
    static const std::string text = [] {
        std::string out;
        for (const auto& p : model::nozzle_presets)
            out += fmt::format("{}\"{}\" ({} outlets, R {} mm, d {} mm, {} deg)", out.empty() ? "" : ", ", p.name,
                               p.outlets, p.radial_offset_mm, p.outlet_diameter_mm, p.inclination_deg);
        for (const auto& p : model::annular_presets)
            out += fmt::format(", \"{}\" (annular gap {} to {} mm, {} deg)", p.name, p.inner_radius_mm,
                               p.outer_radius_mm, p.inclination_deg);
        return out;
    }();
    return text;
}
std::string_view material_presets_allowed() {
    static const std::string text = [] {
        std::string out;
        for (const auto& m : model::material_presets)
            out += fmt::format("{}\"{}\" (E {} GPa, nu {}, rho {} kg/m3, mu {})", out.empty() ? "" : ", ", m.name,
                               m.youngs_modulus_gpa, m.poisson_ratio, m.density_kg_m3, m.friction_coefficient);
        return out;
    }();
    return text;
}

// The allowed text of contact.model, built once from the laws' names.
std::string_view contact_models_allowed() {
    static const std::string text = fmt::format(
        "one of \"{}\" (cundall_strack: the paper's linear spring with Coulomb friction; hertz_mindlin: "
        "YADE's Hertz-Mindlin law)",
        fmt::join(contact::law_names(), "\", \""));
    return text;
}
// Below 0.05 neither law's restitution has been checked (YADE's damping fit
// was cross-checked from 0.05 up).
constexpr double min_restitution = 0.05;

// The allowed text of observe.outputs, built once from the outputs' names.
std::string_view outputs_allowed() {
    static const std::string text = [] {
        std::string names;
        for (const auto& n : output_names()) names += (names.empty() ? "\"" : ", \"") + n + "\"";
        return "a list of distinct output names, each one of " + names +
               " (the files a run directory gets beside summary.json and case.toml)";
    }();
    return text;
}
std::string num(double x) { return exact_number(x); }
std::string mm_list(const std::vector<double>& values_m) {
    std::string s = "[";
    for (std::size_t i = 0; i < values_m.size(); ++i)
        s += fmt::format("{}{}", i ? ", " : "", exact_number(values_m[i], units::mm));
    return s + "]";
}

// powder.psd_table: [[diameter_um, cumulative_volume_percent], ...].
constexpr std::string_view psd_table_allowed =
    "a list of [diameter_um, cumulative_volume_percent] rows (laser-diffraction style): at least two, diameters "
    "increasing from 1 to 10000 um, percentages non-decreasing from 0 (the first row) to 100 (the last); between "
    "rows the cumulative volume is linear in ln d ([]: none, for powder.size_distribution other than \"table\")";

void check_psd_rows(const std::vector<double>& d_um, const std::vector<double>& pct, const std::string& where) {
    std::string problem;
    if (d_um.size() < 2) problem = "fewer than two rows";
    for (std::size_t k = 0; problem.empty() && k < d_um.size(); ++k) {
        if (!(d_um[k] >= 1.0 && d_um[k] <= 10000.0))
            problem = fmt::format("row {}: diameter {} um is outside 1 to 10000", k + 1, d_um[k]);
        else if (!(pct[k] >= 0.0 && pct[k] <= 100.0))
            problem = fmt::format("row {}: {} % is outside 0 to 100", k + 1, pct[k]);
        else if (k > 0 && !(d_um[k] > d_um[k - 1]))
            problem = fmt::format("row {}: diameter {} um does not increase", k + 1, d_um[k]);
        else if (k > 0 && pct[k] < pct[k - 1])
            problem = fmt::format("row {}: {} % is below the row before", k + 1, pct[k]);
    }
    if (problem.empty() && pct.front() != 0.0) problem = "the first row's percentage is not 0";
    if (problem.empty() && pct.back() != 100.0) problem = "the last row's percentage is not 100";
    if (!problem.empty())
        throw CaseError(fmt::format("invalid value for {}: {} (allowed: {})", where, problem, psd_table_allowed));
}

void set_psd_rows(model::Case& c, const std::vector<double>& d_um, const std::vector<double>& pct) {
    c.powder.psd_diameters_m.clear();
    for (double d : d_um) c.powder.psd_diameters_m.push_back(d * units::um);
    c.powder.psd_cumulative_percent = pct;
}

void apply_psd_table(model::Case& c, const toml::node& v, std::string_view key, std::string_view allowed) {
    const toml::array* rows = v.as_array();
    if (!rows) reject(key, v, allowed);
    std::vector<double> d_um, pct;
    for (const toml::node& row : *rows) {
        const toml::array* pair = row.as_array();
        if (!pair || pair->size() != 2) reject(key, v, allowed);
        d_um.push_back(as_number(key, *pair->get(0), allowed));
        pct.push_back(as_number(key, *pair->get(1), allowed));
    }
    if (!d_um.empty()) check_psd_rows(d_um, pct, std::string(key));
    set_psd_rows(c, d_um, pct);
}

void read_psd_file(model::Case& c, const std::string& path, std::string_view key) {
    std::istringstream in(read_input_file(path, std::string(key)));
    std::string line;
    std::getline(in, line);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line != "diameter_um,cumulative_volume_percent")
        throw CaseError(
            fmt::format("invalid value for {}: \"{}\": {}:1: the header must be "
                        "diameter_um,cumulative_volume_percent",
                        key, clipped(path), clipped(path)));
    std::vector<double> d_um, pct;
    for (std::size_t number = 2; std::getline(in, line); ++number) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        const auto comma = line.find(',');
        char* end = nullptr;
        const std::string a = line.substr(0, comma), b = comma == std::string::npos ? "" : line.substr(comma + 1);
        const double d = std::strtod(a.c_str(), &end);
        // Decimal numbers only: strtod also reads hexadecimal (0x10 would be 16 um).
        const bool a_ok = !a.empty() && end == a.c_str() + a.size() && a.find_first_of("xX") == std::string::npos;
        const double p = std::strtod(b.c_str(), &end);
        const bool b_ok = !b.empty() && end == b.c_str() + b.size() && b.find_first_of("xX") == std::string::npos;
        if (comma == std::string::npos || !a_ok || !b_ok || !std::isfinite(d) || !std::isfinite(p))
            throw CaseError(
                fmt::format("invalid value for {}: {}:{}: \"{}\" (allowed: two numbers, "
                            "diameter_um,cumulative_volume_percent)",
                            key, clipped(path), number, clipped(line)));
        d_um.push_back(d);
        pct.push_back(p);
    }
    check_psd_rows(d_um, pct, fmt::format("{} ({})", key, clipped(path)));
    set_psd_rows(c, d_um, pct);
}

std::string psd_table_text(const model::Powder& p) {
    std::string s = "[";
    for (std::size_t k = 0; k < p.psd_diameters_m.size(); ++k)
        s += fmt::format("{}[{}, {}]", k ? ", " : "", exact_number(p.psd_diameters_m[k], units::um),
                         exact_number(p.psd_cumulative_percent[k]));
    return s + "]";
}

const std::vector<KeySpec>& key_table() {
    using model::Case;
    static const std::vector<KeySpec> table = {
        // [nozzle]
        {"nozzle.preset", nozzle_presets_allowed(),
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             auto n = model::nozzle_preset(as_string(key, v, allowed));
             if (!n) reject(key, v, allowed);
             c.nozzle = *n;
         },
         [](const Case& c) { return q(c.nozzle.preset); }},
        {"nozzle.outlets", "an integer from 1 to 64",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const auto n = as_integer(key, v, allowed);
             if (n < 1 || n > 64) reject(key, v, allowed);
             c.nozzle.outlets = static_cast<int>(n);
         },
         [](const Case& c) { return std::to_string(c.nozzle.outlets); }},
        {"nozzle.radial_offset_mm", "a number of mm, 0 < value <= 100 (DED heads are 10-40 mm across)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.nozzle.radial_offset_m = number_in(key, v, allowed, 0.0, 100.0, true, false) * units::mm;
         },
         [](const Case& c) { return exact_number(c.nozzle.radial_offset_m, units::mm); }},
        {"nozzle.outlet_diameter_mm", "a number of mm, 0.05 <= value <= 20",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.nozzle.outlet_diameter_m = ranged_si(key, v, allowed, 0.05, 20.0, units::mm);
         },
         [](const Case& c) { return exact_number(c.nozzle.outlet_diameter_m, units::mm); }},
        {"nozzle.inclination_deg", "a number of degrees, 0 <= value < 90",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.nozzle.inclination_rad = number_in(key, v, allowed, 0.0, 90.0, false, true) * units::deg;
         },
         [](const Case& c) { return exact_number(c.nozzle.inclination_rad, units::deg); }},
        // [nozzle]: the annular (continuous coaxial) nozzle
        {"nozzle.kind",
         "\"discrete\" (nozzle.outlets discs on a circle, the paper's) or \"annular\" (a continuous gap between "
         "nozzle.annulus_inner_mm and nozzle.annulus_outer_mm, every grain aimed at the focus)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const std::string s = as_string(key, v, allowed);
             if (s == "discrete")
                 c.nozzle.kind = model::NozzleKind::discrete;
             else if (s == "annular")
                 c.nozzle.kind = model::NozzleKind::annular;
             else
                 reject(key, v, allowed);
         },
         [](const Case& c) { return q(model::to_string(c.nozzle.kind)); }},
        {"nozzle.annulus_inner_mm", "a number of mm, 0 <= value < 100: the annular gap's inner radius, in z = 0",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.nozzle.annulus_inner_m = number_in(key, v, allowed, 0.0, 100.0, false, true) * units::mm;
         },
         [](const Case& c) { return exact_number(c.nozzle.annulus_inner_m, units::mm); }},
        {"nozzle.annulus_outer_mm",
         "a number of mm, 0 < value <= 100, larger than nozzle.annulus_inner_mm by more than the largest grain's "
         "diameter: the annular gap's outer radius",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.nozzle.annulus_outer_m = number_in(key, v, allowed, 0.0, 100.0, true, false) * units::mm;
         },
         [](const Case& c) { return exact_number(c.nozzle.annulus_outer_m, units::mm); }},
        // [powder]
        {"powder.material", material_presets_allowed(),
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             auto m = model::material_preset(as_string(key, v, allowed));
             if (!m) reject(key, v, allowed);
             c.powder.material = m->material;
             c.powder.youngs_modulus_pa = m->youngs_modulus_pa;
             c.powder.poisson_ratio = m->poisson_ratio;
             c.powder.density_kg_m3 = m->density_kg_m3;
             c.powder.friction_coefficient = m->friction_coefficient;
         },
         [](const Case& c) { return q(c.powder.material); }},
        {"powder.youngs_modulus_gpa", "a number of GPa, 0.1 <= value <= 1200 (soft polymers to diamond)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.powder.youngs_modulus_pa = ranged_si(key, v, allowed, 0.1, 1200.0, units::gpa);
         },
         [](const Case& c) { return exact_number(c.powder.youngs_modulus_pa, units::gpa); }},
        {"powder.poisson_ratio", "a number, 0 <= value <= 0.5 (also K_S/K_N)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.powder.poisson_ratio = number_in(key, v, allowed, 0.0, 0.5, false, false);
         },
         [](const Case& c) { return num(c.powder.poisson_ratio); }},
        {"powder.density_kg_m3", "a number of kg/m3, 100 <= value <= 25000 (hollow microspheres to osmium, 22590)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.powder.density_kg_m3 = ranged_si(key, v, allowed, 100.0, 25000.0, 1.0);
         },
         [](const Case& c) { return num(c.powder.density_kg_m3); }},
        {"powder.friction_coefficient", "a number, 0 <= value <= 10 (10: practically never sliding)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.powder.friction_coefficient = number_in(key, v, allowed, 0.0, 10.0, false, false);
         },
         [](const Case& c) { return num(c.powder.friction_coefficient); }},
        {"powder.radius_um",
         "a number of micrometres, 0.5 <= value <= 5000, smaller than the outlet radius (finer "
         "grains follow the gas, which this model leaves out)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.powder.radius_m = ranged_si(key, v, allowed, 0.5, 5000.0, units::um);
         },
         [](const Case& c) { return exact_number(c.powder.radius_m, units::um); }},
        {"powder.diameter_um",
         "a number of micrometres, 1 <= value <= 10000, the grain diameter: instead of "
         "powder.radius_um, not with it (case.toml writes the radius)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.powder.radius_m = 0.5 * ranged_si(key, v, allowed, 1.0, 10000.0, units::um);  // halving is exact
         },
         [](const Case& c) { return exact_number(2.0 * c.powder.radius_m, units::um); }, false},
        {"powder.grains", "an integer from 1 to 100000000",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const auto n = as_integer(key, v, allowed);
             if (n < 1 || n > 100'000'000) reject(key, v, allowed);
             c.powder.grains = n;
         },
         [](const Case& c) { return std::to_string(c.powder.grains); }},
        // [powder]: size distributions
        {"powder.size_distribution",
         "\"mono\" (every grain of powder.radius_um, the paper's), \"lognormal\" (from the volume-weighted "
         "powder.d10_um, d50_um, d90_um of a certificate) or \"table\" (powder.psd_table or powder.psd_file)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const std::string s = as_string(key, v, allowed);
             if (s == "mono")
                 c.powder.size_distribution = model::SizeDistributionKind::mono;
             else if (s == "lognormal")
                 c.powder.size_distribution = model::SizeDistributionKind::lognormal;
             else if (s == "table")
                 c.powder.size_distribution = model::SizeDistributionKind::table;
             else
                 reject(key, v, allowed);
         },
         [](const Case& c) { return q(model::to_string(c.powder.size_distribution)); }},
        {"powder.d10_um", "a number of micrometres, 1 <= value <= 10000: the volume-weighted D10 (lognormal)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.powder.d10_m = ranged_si(key, v, allowed, 1.0, 10000.0, units::um);
         },
         [](const Case& c) { return exact_number(c.powder.d10_m, units::um); }},
        {"powder.d50_um", "a number of micrometres, 1 <= value <= 10000, above powder.d10_um: the volume-weighted D50",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.powder.d50_m = ranged_si(key, v, allowed, 1.0, 10000.0, units::um);
         },
         [](const Case& c) { return exact_number(c.powder.d50_m, units::um); }},
        {"powder.d90_um", "a number of micrometres, 1 <= value <= 10000, above powder.d50_um: the volume-weighted D90",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.powder.d90_m = ranged_si(key, v, allowed, 1.0, 10000.0, units::um);
         },
         [](const Case& c) { return exact_number(c.powder.d90_m, units::um); }},
        {"powder.d_min_um",
         "0 (default: D50 exp(-2.326 sigma_lo), the volume-weighted 1st percentile) or a number of micrometres, 1 <= "
         "value < powder.d50_um: the smallest grain of a lognormal powder",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const double um = number_in(key, v, allowed, 0.0, 10000.0, false, false);
             if (um != 0.0 && um < 1.0) reject(key, v, allowed);
             c.powder.d_min_m = um * units::um;
         },
         [](const Case& c) { return exact_number(c.powder.d_min_m, units::um); }},
        {"powder.d_max_um",
         "0 (default: D50 exp(2.326 sigma_hi), the volume-weighted 99th percentile) or a number of micrometres, "
         "powder.d50_um < value <= 10000: the largest grain of a lognormal powder",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const double um = number_in(key, v, allowed, 0.0, 10000.0, false, false);
             if (um != 0.0 && um < 1.0) reject(key, v, allowed);
             c.powder.d_max_m = um * units::um;
         },
         [](const Case& c) { return exact_number(c.powder.d_max_m, units::um); }},
        {"powder.psd_table", psd_table_allowed,
         [](Case& c, const toml::node& v, auto key, auto allowed) { apply_psd_table(c, v, key, allowed); },
         [](const Case& c) { return psd_table_text(c.powder); }},
        {"powder.psd_file",
         "the path of a CSV file with the header diameter_um,cumulative_volume_percent and rows as "
         "powder.psd_table's (read when the case is read; case.toml writes the rows as powder.psd_table)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             read_psd_file(c, as_string(key, v, allowed), key);
         },
         [](const Case&) { return q(""); }, false},
        // [process]
        {"process.carrier_gas_l_min", "a number of L/min, 0.01 <= value <= 100 (DED nozzles run at 2-20)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.process.carrier_gas_m3_s = ranged_si(key, v, allowed, 0.01, 100.0, units::litre_per_min);
         },
         [](const Case& c) { return exact_number(c.process.carrier_gas_m3_s, units::litre_per_min); }},
        {"process.deposition_rate_g_min", "a number of g/min, 0.001 <= value <= 1000 (DED feeds 1-100)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.process.deposition_rate_kg_s = ranged_si(key, v, allowed, 0.001, 1000.0, units::gram_per_min);
         },
         [](const Case& c) { return exact_number(c.process.deposition_rate_kg_s, units::gram_per_min); }},
        {"process.dispersion",
         "\"none\" (0 deg), \"medium\" (5 deg), \"strong\" (10 deg), or a half-angle in degrees, 0 <= value < 90",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             if (auto s = v.as_string()) {
                 auto deg = model::dispersion_preset_deg(s->get());
                 if (!deg) reject(key, v, allowed);
                 c.process.dispersion_name = s->get();
                 c.process.dispersion_rad = *deg * units::deg;
             } else {
                 c.process.dispersion_rad = number_in(key, v, allowed, 0.0, 90.0, false, true) * units::deg;
                 c.process.dispersion_name.clear();
             }
         },
         [](const Case& c) {
             return c.process.dispersion_name.empty() ? exact_number(c.process.dispersion_rad, units::deg)
                                                      : q(c.process.dispersion_name);
         }},
        {"process.speed_model", "\"size-independent\" or \"size-dependent\" (paper Fig. 3)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const std::string s = as_string(key, v, allowed);
             if (s == "size-independent")
                 c.process.speed_model = model::SpeedModel::size_independent;
             else if (s == "size-dependent")
                 c.process.speed_model = model::SpeedModel::size_dependent;
             else
                 reject(key, v, allowed);
         },
         [](const Case& c) { return q(model::to_string(c.process.speed_model)); }},
        {"process.insertion",
         "\"regular\" (grain n at n/N_dot, outlets in turn) or \"poisson\" (exponential gaps, random outlet)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const std::string s = as_string(key, v, allowed);
             if (s == "regular")
                 c.process.insertion = model::InsertionTiming::regular;
             else if (s == "poisson")
                 c.process.insertion = model::InsertionTiming::poisson;
             else
                 reject(key, v, allowed);
         },
         [](const Case& c) { return q(model::to_string(c.process.insertion)); }},
        // [domain]
        {"domain.half_width_mm", "a number of mm, 0 < value <= 1000, wider than the outlets",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.domain.half_width_m = number_in(key, v, allowed, 0.0, 1000.0, true, false) * units::mm;
         },
         [](const Case& c) { return exact_number(c.domain.half_width_m, units::mm); }},
        {"domain.depth_mm", "a number of mm, 0 < value <= 1000",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.domain.depth_m = number_in(key, v, allowed, 0.0, 1000.0, true, false) * units::mm;
         },
         [](const Case& c) { return exact_number(c.domain.depth_m, units::mm); }},
        {"domain.standoffs_mm", "a non-empty list of distinct numbers of mm, each > 0 and <= domain.depth_mm",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const toml::array* list = v.as_array();
             if (!list || list->empty()) reject(key, v, allowed);
             std::vector<double> out;
             for (const toml::node& item : *list) {
                 const double mm = as_number(key, item, allowed);
                 if (!(mm > 0.0)) reject(key, v, allowed);
                 for (double seen : out)
                     if (seen == mm * units::mm) reject(key, v, allowed);
                 out.push_back(mm * units::mm);
             }
             c.domain.standoffs_m = out;
         },
         [](const Case& c) {
             std::string s = "[";
             for (std::size_t i = 0; i < c.domain.standoffs_m.size(); ++i)
                 s += fmt::format("{}{}", i ? ", " : "", exact_number(c.domain.standoffs_m[i], units::mm));
             return s + "]";
         }},
        // [run]
        {"run.seed", "an integer from 0 to 9223372036854775807",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const auto n = as_integer(key, v, allowed);
             if (n < 0) reject(key, v, allowed);
             c.run.seed = static_cast<std::uint64_t>(n);
         },
         [](const Case& c) { return std::to_string(c.run.seed); }},
        {"run.engine", "\"fast\" (exact free flight, steps only in contacts) or \"reference\" (every step, as YADE)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const std::string s = as_string(key, v, allowed);
             if (s == "reference")
                 c.run.engine = model::EngineKind::reference;
             else if (s == "fast")
                 c.run.engine = model::EngineKind::fast;
             else
                 reject(key, v, allowed);
         },
         [](const Case& c) { return q(model::to_string(c.run.engine)); }},
        {"run.timestep_factor",
         "a number, 0.001 <= value <= 1 (dt = f r_min sqrt(rho/E); 1 is the paper's; at "
         "0.001 a contact takes ~4500 steps)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.run.timestep_factor = number_in(key, v, allowed, 0.001, 1.0, false, false);
         },
         [](const Case& c) { return num(c.run.timestep_factor); }},
        {"run.steady_state_grains",
         "an integer from 0 to 100000000: when > 0, powder.grains becomes the smallest batch with this many grains "
         "(at least, with poisson insertion) in its steady-state window (0: off)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const auto n = as_integer(key, v, allowed);
             if (n < 0 || n > 100'000'000) reject(key, v, allowed);
             c.run.steady_state_grains = n;
         },
         [](const Case& c) { return std::to_string(c.run.steady_state_grains); }},
        // [contact]
        {"contact.enabled",
         "true (grains collide) or false (grains pass through each other: the same inflow "
         "without collisions)",
         [](Case& c, const toml::node& v, auto key, auto allowed) { c.contact.enabled = as_bool(key, v, allowed); },
         [](const Case& c) { return std::string(c.contact.enabled ? "true" : "false"); }},
        // [contact]: the contact law and its restitution
        {"contact.model", contact_models_allowed(),
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const std::string name = as_string(key, v, allowed);
             const std::vector<std::string> names = contact::law_names();
             if (std::find(names.begin(), names.end(), name) == names.end()) reject(key, v, allowed);
             c.contact.model = name;
         },
         [](const Case& c) { return q(c.contact.model); }},
        {"contact.restitution",
         "a number, 0.05 <= value <= 1: the head-on coefficient of restitution (1: elastic, the paper; "
         "cundall_strack gains a normal dashpot, hertz_mindlin YADE's en damping)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.contact.restitution = number_in(key, v, allowed, min_restitution, 1.0, false, false);
         },
         [](const Case& c) { return num(c.contact.restitution); }},
        {"contact.shear_restitution",
         "0 (the same as contact.restitution, as YADE's es = en) or a number, 0.05 <= value <= 1: "
         "hertz_mindlin's tangential restitution (YADE's es); only with contact.model = \"hertz_mindlin\"",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const double e = number_in(key, v, allowed, 0.0, 1.0, false, false);
             if (e != 0.0 && e < min_restitution) reject(key, v, allowed);
             c.contact.shear_restitution = e;
         },
         [](const Case& c) { return num(c.contact.shear_restitution); }},
        // [observe]
        {"observe.outputs", outputs_allowed(),
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const toml::array* list = v.as_array();
             if (!list) reject(key, v, allowed);
             const std::vector<std::string> known = output_names();
             std::vector<std::string> out;
             for (const toml::node& item : *list) {
                 const std::string name = as_string(key, item, allowed);
                 if (std::find(known.begin(), known.end(), name) == known.end()) reject(key, v, allowed);
                 if (std::find(out.begin(), out.end(), name) != out.end()) reject(key, v, allowed);
                 out.push_back(name);
             }
             c.observe.outputs = out;
         },
         [](const Case& c) {
             std::string s = "[";
             for (std::size_t i = 0; i < c.observe.outputs.size(); ++i)
                 s += fmt::format("{}{}", i ? ", " : "", q(c.observe.outputs[i]));
             return s + "]";
         }},
        {"observe.melt_pool_diameters_mm",
         "a list of distinct numbers of mm, each from 0.01 to 100: catchment discs centred on the nozzle axis",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.observe.melt_pool_diameters_m = distinct_mm(key, v, allowed, 0.01, 100.0);
         },
         [](const Case& c) { return mm_list(c.observe.melt_pool_diameters_m); }},
        {"observe.profile_bin_mm",
         "a number of mm, 0.001 <= value <= 10: the width of the radial flux profile's annular bins",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.observe.profile_bin_m = ranged_si(key, v, allowed, 0.001, 10.0, units::mm);
         },
         [](const Case& c) { return exact_number(c.observe.profile_bin_m, units::mm); }},
        {"observe.caustic_step_mm", "0 (no caustic) or a number of mm from 0.01 to 20: the caustic's plane spacing",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const double mm = number_in(key, v, allowed, 0.0, 20.0, false, false);
             if (mm != 0.0 && mm < 0.01) reject(key, v, allowed);
             c.observe.caustic_step_m = mm * units::mm;
         },
         [](const Case& c) { return exact_number(c.observe.caustic_step_m, units::mm); }},
        {"observe.collision_effect",
         "true or false: also run the case without contacts (same inflow) and report the difference of every "
         "work-plane measure with paired standard errors",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.observe.collision_effect = as_bool(key, v, allowed);
         },
         [](const Case& c) { return std::string(c.observe.collision_effect ? "true" : "false"); }},
        {"observe.size_classes_um",
         "a list of increasing diameters in micrometres, each from 1 to 10000: the edges of the size classes every "
         "measure is also given for ([]: the powder's D10, D50, D90; a mono powder has no classes)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const toml::array* list = v.as_array();
             if (!list) reject(key, v, allowed);
             std::vector<double> out;
             for (const toml::node& item : *list) {
                 const double d = ranged_si(key, item, allowed, 1.0, 10000.0, units::um);
                 if (!out.empty() && !(d > out.back())) reject(key, v, allowed);
                 out.push_back(d);
             }
             c.observe.size_class_edges_m = out;
         },
         [](const Case& c) {
             std::string s = "[";
             for (std::size_t i = 0; i < c.observe.size_class_edges_m.size(); ++i)
                 s += fmt::format("{}{}", i ? ", " : "", exact_number(c.observe.size_class_edges_m[i], units::um));
             return s + "]";
         }},
        {"observe.density_interval_us",
         "a number of microseconds, 0.01 <= value <= 1000000 (Fig. 7 density samples: every interval)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.observe.density_interval_s = ranged_si(key, v, allowed, 0.01, 1e6, units::us);
         },
         [](const Case& c) { return exact_number(c.observe.density_interval_s, units::us); }},
        {"observe.density_half_thickness_mm",
         "a number of mm, 0.001 <= value <= 100 (Fig. 7 density samples: the slice |y| <= value)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.observe.density_half_thickness_m = ranged_si(key, v, allowed, 0.001, 100.0, units::mm);
         },
         [](const Case& c) { return exact_number(c.observe.density_half_thickness_m, units::mm); }},
        // [observe]: the ParaView output
        {"observe.frame_interval_us",
         "0 (50 frames spread over the run) or a number of microseconds, 0.01 <= value <= 1000000 (the \"vtk\" "
         "output's grain snapshots: every interval, at most 10000 frames)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const double us = number_in(key, v, allowed, 0.0, 1e6, false, false);
             if (us != 0.0 && us < 0.01) reject(key, v, allowed);
             c.observe.frame_interval_s = us * units::us;
         },
         [](const Case& c) { return exact_number(c.observe.frame_interval_s, units::us); }},
        // [gas]
        {"gas.model",
         "\"none\" (no gas: the paper's ballistic flight), \"uniform\" (gas.velocity_m_s everywhere), \"jets\" (each "
         "outlet's carrier gas as a round free jet, plus the optional shield gas) or \"field\" (gas.field_file)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const std::string m = as_string(key, v, allowed);
             if (m == "none")
                 c.gas.model = model::GasModel::none;
             else if (m == "uniform")
                 c.gas.model = model::GasModel::uniform;
             else if (m == "jets")
                 c.gas.model = model::GasModel::jets;
             else if (m == "field")
                 c.gas.model = model::GasModel::field;
             else
                 reject(key, v, allowed);
         },
         [](const Case& c) { return q(model::to_string(c.gas.model)); }},
        {"gas.drag",
         "\"schiller_naumann\" (C_D Re/24 = 1 + 0.15 Re^0.687 up to Re 1000), \"putnam\" (OpenFOAM's sphereDrag: "
         "1 + Re^(2/3)/6) or \"stokes\" (1: linear drag, the limit Re -> 0)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const std::string m = as_string(key, v, allowed);
             if (m == "schiller_naumann")
                 c.gas.drag = model::DragLaw::schiller_naumann;
             else if (m == "putnam")
                 c.gas.drag = model::DragLaw::putnam;
             else if (m == "stokes")
                 c.gas.drag = model::DragLaw::stokes;
             else
                 reject(key, v, allowed);
         },
         [](const Case& c) { return q(model::to_string(c.gas.drag)); }},
        {"gas.species",
         "\"argon\" (1.633 kg/m3, 22.6 uPa s), \"nitrogen\" (1.145 kg/m3, 17.8 uPa s) or \"helium\" (0.1636 kg/m3, "
         "19.8 uPa s), at 25 C and 1 atm; sets gas.density_kg_m3 and gas.viscosity_pa_s",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const auto preset = gas::species_preset(as_string(key, v, allowed));
             if (!preset) reject(key, v, allowed);
             c.gas.species = std::string(preset->name);
             c.gas.density_kg_m3 = preset->density_kg_m3;
             c.gas.viscosity_pa_s = preset->viscosity_pa_s;
         },
         [](const Case& c) { return q(c.gas.species); }},
        {"gas.density_kg_m3", "a number of kg/m3, 0.01 <= value <= 100 (overrides the species' density)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.gas.density_kg_m3 = ranged_si(key, v, allowed, 0.01, 100.0, 1.0);
         },
         [](const Case& c) { return num(c.gas.density_kg_m3); }},
        {"gas.viscosity_pa_s", "a number of Pa s, 1e-6 <= value <= 1e-3 (overrides the species' viscosity)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.gas.viscosity_pa_s = ranged_si(key, v, allowed, 1e-6, 1e-3, 1.0);
         },
         [](const Case& c) { return num(c.gas.viscosity_pa_s); }},
        {"gas.velocity_m_s",
         "a list of 3 numbers of m/s, each from -100 to 100: the gas velocity of gas.model = \"uniform\" (x, y, z; "
         "+z is down the head axis)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const toml::array* list = v.as_array();
             if (!list || list->size() != 3) reject(key, v, allowed);
             for (std::size_t i = 0; i < 3; ++i)
                 c.gas.velocity_m_s[i] = ranged_si(key, *list->get(i), allowed, -100.0, 100.0, 1.0);
         },
         [](const Case& c) {
             return fmt::format("[{}, {}, {}]", num(c.gas.velocity_m_s[0]), num(c.gas.velocity_m_s[1]),
                                num(c.gas.velocity_m_s[2]));
         }},
        {"gas.jet_core_diameters", "a number, 0 <= value <= 50: the jets' potential core, in exit diameters",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.gas.jet_core_diameters = number_in(key, v, allowed, 0.0, 50.0, false, false);
         },
         [](const Case& c) { return num(c.gas.jet_core_diameters); }},
        {"gas.jet_spreading", "a number, 0.01 <= value <= 1: the jets' half-width growth d r_half / dx along the axis",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.gas.jet_spreading = number_in(key, v, allowed, 0.01, 1.0, false, false);
         },
         [](const Case& c) { return num(c.gas.jet_spreading); }},
        {"gas.shield_l_min",
         "a number of L/min, 0 <= value <= 100: the shield gas, a jet on the head axis from z = 0 (0: none)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.gas.shield_m3_s = ranged_si(key, v, allowed, 0.0, 100.0, units::litre_per_min);
         },
         [](const Case& c) { return exact_number(c.gas.shield_m3_s, units::litre_per_min); }},
        {"gas.shield_diameter_mm", "a number of mm, 0.5 <= value <= 50: the shield-gas jet's exit diameter",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.gas.shield_diameter_m = ranged_si(key, v, allowed, 0.5, 50.0, units::mm);
         },
         [](const Case& c) { return exact_number(c.gas.shield_diameter_m, units::mm); }},
        {"gas.field_file",
         "the path of a CSV x,y,z,ux,uy,uz on a regular grid (gzip allowed; '#' lines are comments), for "
         "gas.model = \"field\"; in a build with VTK also a VTK file (.vti, .vtu, .vtr, .vts, legacy .vtk) or an "
         "OpenFOAM case (its directory, or a .foam / .OpenFOAM file in it)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.gas.field_file = as_string(key, v, allowed);
             if (c.gas.field_file.size() > 4096) reject(key, v, allowed);
         },
         [](const Case& c) { return q(c.gas.field_file); }},
        {"gas.field_array",
         "\"\" (the array \"U\", else the file's only 3-component array) or the name of a 3-component point or "
         "cell array of a VTK file or OpenFOAM case: the gas velocity, in m/s",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.gas.field_array = as_string(key, v, allowed);
             if (c.gas.field_array.size() > 256) reject(key, v, allowed);
         },
         [](const Case& c) { return q(c.gas.field_array); }},
        {"gas.field_length_unit_m",
         "a number of m, 1e-6 <= value <= 1: the length of the field file's unit (0.001 for mm)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.gas.field_length_unit_m = ranged_si(key, v, allowed, 1e-6, 1.0, 1.0);
         },
         [](const Case& c) { return num(c.gas.field_length_unit_m); }},
        {"gas.field_axes",
         "a list of 3 distinct field axes with signs, from \"+x\", \"-x\", \"+y\", \"-y\", \"+z\", \"-z\": the "
         "field's axis along dedstream's x, y and z (+z down the head axis), a rotation (no mirror)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const toml::array* list = v.as_array();
             if (!list || list->size() != 3) reject(key, v, allowed);
             std::array<std::string, 3> axes;
             int perm[3], used = 0;
             double sign = 1.0;
             for (std::size_t i = 0; i < 3; ++i) {
                 axes[i] = as_string(key, *list->get(i), allowed);
                 const std::string& a = axes[i];
                 if (a.size() != 2 || (a[0] != '+' && a[0] != '-') || a[1] < 'x' || a[1] > 'z') reject(key, v, allowed);
                 perm[i] = a[1] - 'x';
                 if (used & (1 << perm[i])) reject(key, v, allowed);
                 used |= 1 << perm[i];
                 if (a[0] == '-') sign = -sign;
             }
             // A rotation: the permutation's parity times the signs is +1.
             const int inversions = (perm[0] > perm[1]) + (perm[0] > perm[2]) + (perm[1] > perm[2]);
             if ((inversions % 2 ? -sign : sign) < 0.0) reject(key, v, allowed);
             c.gas.field_axes = axes;
         },
         [](const Case& c) {
             return fmt::format("[{}, {}, {}]", q(c.gas.field_axes[0]), q(c.gas.field_axes[1]), q(c.gas.field_axes[2]));
         }},
        {"gas.field_origin_mm",
         "a list of 3 numbers of mm, each from -1000 to 1000: where the field's origin lies in dedstream's frame",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const toml::array* list = v.as_array();
             if (!list || list->size() != 3) reject(key, v, allowed);
             for (std::size_t i = 0; i < 3; ++i)
                 c.gas.field_origin_m[i] = ranged_si(key, *list->get(i), allowed, -1000.0, 1000.0, units::mm);
         },
         [](const Case& c) {
             return fmt::format("[{}, {}, {}]", exact_number(c.gas.field_origin_m[0], units::mm),
                                exact_number(c.gas.field_origin_m[1], units::mm),
                                exact_number(c.gas.field_origin_m[2], units::mm));
         }},
        {"gas.outside", "\"still\" (still gas beyond the field) or \"error\" (a grain beyond it stops the run)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const std::string m = as_string(key, v, allowed);
             if (m != "still" && m != "error") reject(key, v, allowed);
             c.gas.outside_error = m == "error";
         },
         [](const Case& c) { return q(c.gas.outside_error ? "error" : "still"); }},
        // [substrate]: the work piece (SPEC §12), off unless standoff_mm > 0
        {"substrate.standoff_mm",
         "0 (no work piece: the paper's model) or a number of mm, 0.1 <= value <= 1000, below the outlets and less "
         "than "
         "domain.depth_mm: a flat wall at z = value",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const double mm = number_in(key, v, allowed, 0.0, 1000.0, false, false);
             if (mm != 0.0 && mm < 0.1) reject(key, v, allowed);
             c.substrate.standoff_m = mm * units::mm;
         },
         [](const Case& c) { return exact_number(c.substrate.standoff_m, units::mm); }},
        {"substrate.behaviour",
         "\"rebound\" (the contact law against the wall) or \"absorb\" (a grain that touches the wall lands there)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const std::string b = as_string(key, v, allowed);
             if (b == "rebound")
                 c.substrate.behaviour = model::SubstrateBehaviour::rebound;
             else if (b == "absorb")
                 c.substrate.behaviour = model::SubstrateBehaviour::absorb;
             else
                 reject(key, v, allowed);
         },
         [](const Case& c) { return q(model::to_string(c.substrate.behaviour)); }},
        {"substrate.restitution",
         "a number, 0 < value <= 1: the head-on coefficient of restitution against the wall (a linear normal "
         "dashpot; 1: elastic)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.substrate.restitution = number_in(key, v, allowed, 0.0, 1.0, true, false);
         },
         [](const Case& c) { return num(c.substrate.restitution); }},
        {"substrate.friction", "a number, 0 <= value <= 10: the Coulomb friction coefficient between grain and wall",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.substrate.friction = number_in(key, v, allowed, 0.0, 10.0, false, false);
         },
         [](const Case& c) { return num(c.substrate.friction); }},
        {"substrate.melt_pool_diameter_mm",
         "0 (no melt pool) or a number of mm, 0 < value <= 100: grains touching the wall inside this disc about the "
         "axis are caught",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             c.substrate.melt_pool_diameter_m = ranged_si(key, v, allowed, 0.0, 100.0, units::mm);
         },
         [](const Case& c) { return exact_number(c.substrate.melt_pool_diameter_m, units::mm); }},
        {"substrate.max_impacts",
         "an integer, 1 <= value <= 1000: a rebounding grain's impact of this number lands it (it has settled)",
         [](Case& c, const toml::node& v, auto key, auto allowed) {
             const std::int64_t n = as_integer(key, v, allowed);
             if (n < 1 || n > 1000) reject(key, v, allowed);
             c.substrate.max_impacts = n;
         },
         [](const Case& c) { return std::to_string(c.substrate.max_impacts); }},
    };
    return table;
}

const KeySpec* find_key(std::string_view key) {
    for (const KeySpec& k : key_table())
        if (k.key == key) return &k;
    return nullptr;
}

std::string keys_of_section(std::string_view section) {
    std::vector<std::string> names;
    for (const KeySpec& k : key_table())
        if (k.key.substr(0, k.key.find('.')) == section) names.emplace_back(k.key.substr(k.key.find('.') + 1));
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

std::string section_names() {
    std::vector<std::string> names;
    for (const KeySpec& k : key_table()) {
        std::string s(k.key.substr(0, k.key.find('.')));
        if (names.empty() || names.back() != s) names.push_back(s);
    }
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

// The stream must stay dilute (the model has no gas-grain or crowding physics)
// and every grain must find a place on its outlet (see inflow/crowding.hpp).
template <typename ValueOf>
void check_outlets_not_crowded(const model::Case& c, const ValueOf& value_of, const std::string& size_key) {
    constexpr double max_volume_fraction = 0.1, max_unplaceable = 1e-3;
    const double fraction = inflow::outlet_volume_fraction(c);
    if (!(fraction <= max_volume_fraction))
        throw CaseError(fmt::format(
            "invalid combination of process.deposition_rate_g_min = {} and process.carrier_gas_l_min = {} (with "
            "powder.density_kg_m3 = {}): the powder would fill {:.3g} % of the stream's volume at the outlets "
            "(allowed: at most {} %, a dilute stream as the model assumes; DED streams carry under 1 %)",
            value_of("process.deposition_rate_g_min"), value_of("process.carrier_gas_l_min"),
            value_of("powder.density_kg_m3"), 100.0 * fraction, 100.0 * max_volume_fraction));
    const double unplaceable = inflow::expected_unplaceable_grains(c);
    if (!(unplaceable <= max_unplaceable))
        throw CaseError(fmt::format(
            "invalid combination of {} = {}, nozzle.outlet_diameter_mm = {} and process.insertion = "
            "\"{}\": about {:.3g} of the {} grains would find their outlet full (a disc holds about {} grains side "
            "by side, and a grain keeps its place for 2r / v) (allowed: cases where fewer than {} are expected); use "
            "smaller grains, a wider outlet, a lower process.deposition_rate_g_min{}",
            size_key, value_of(size_key), value_of("nozzle.outlet_diameter_mm"), model::to_string(c.process.insertion),
            unplaceable, c.powder.grains, inflow::disc_capacity(c), max_unplaceable,
            c.process.insertion == model::InsertionTiming::poisson ? " or process.insertion = \"regular\"" : ""));
}

// A shear restitution only where a law has a shear dashpot.
template <typename ValueOf>
void check_contact_law(const model::Case& c, const ValueOf& value_of) {
    if (c.contact.shear_restitution != 0.0 && c.contact.model != contact::HertzMindlin::name)
        throw CaseError(fmt::format(
            "invalid combination of contact.model = {} and contact.shear_restitution = {} (allowed: "
            "contact.shear_restitution = 0 unless contact.model = \"hertz_mindlin\": the other laws damp the normal "
            "direction only)",
            value_of("contact.model"), value_of("contact.shear_restitution")));
}

// The work piece lies inside the domain, below every grain's entry.
template <typename ValueOf>
void check_substrate(const model::Case& c, const ValueOf& value_of) {
    const double s = c.substrate.standoff_m;
    if (!(s < c.domain.depth_m))
        throw CaseError(fmt::format(
            "invalid value for substrate.standoff_mm: {} (allowed: 0, or inside the domain: below domain.depth_mm = "
            "{})",
            value_of("substrate.standoff_mm"), short_number(c.domain.depth_m / units::mm)));
    const double lowest_entry =
        inflow::spawn_height_m(c.nozzle) + 2.0 * model::SizeDistribution::of(c.powder).max_radius_m();
    if (!(s > lowest_entry))
        throw CaseError(fmt::format(
            "invalid value for substrate.standoff_mm: {} (allowed: 0, or below the outlets: more than {} mm, where "
            "the lowest grain enters plus its diameter)",
            value_of("substrate.standoff_mm"), short_number(lowest_entry / units::mm)));
}

// The domain's floor and the stand-off planes lie below every grain's entry
// (the tilted outlet discs reach below z = 0): a grain entering below a plane
// it is to cross, or below the floor, has no flight to measure.
template <typename ValueOf>
void check_below_the_outlets(const model::Case& c, const ValueOf& value_of) {
    const double lowest_entry =
        inflow::spawn_height_m(c.nozzle) + 2.0 * model::SizeDistribution::of(c.powder).max_radius_m();
    if (!(c.domain.depth_m > lowest_entry))
        throw CaseError(fmt::format(
            "invalid value for domain.depth_mm: {} (allowed: below the outlets: more than {} mm, where the lowest "
            "grain enters plus its diameter)",
            value_of("domain.depth_mm"), short_number(lowest_entry / units::mm)));
    for (double s : c.domain.standoffs_m)
        if (!(s > lowest_entry))
            throw CaseError(fmt::format(
                "invalid value for domain.standoffs_mm: {} (allowed: each stand-off below the outlets: more than {} "
                "mm, where the lowest grain enters plus its diameter)",
                value_of("domain.standoffs_mm"), short_number(lowest_entry / units::mm)));
}

// The grain size as the user gave it: powder.diameter_um or powder.radius_um.
struct SizeKey {
    std::string key;
    double factor;  // of the radius
};
SizeKey size_key(const toml::table& t) {
    if (t.at_path("powder.diameter_um").node()) return {"powder.diameter_um", 2.0};
    return {"powder.radius_um", 1.0};
}

// A lognormal powder's certificate and truncation, a table's rows.
template <typename ValueOf>
void check_size_distribution(const model::Case& c, const ValueOf& value_of) {
    const model::Powder& p = c.powder;
    if (p.size_distribution == model::SizeDistributionKind::table) {
        if (p.psd_diameters_m.empty())
            throw CaseError(
                "invalid combination: powder.size_distribution = \"table\" without rows (allowed: with "
                "powder.psd_table or powder.psd_file)");
        return;
    }
    if (!(p.d10_m < p.d50_m && p.d50_m < p.d90_m))
        throw CaseError(fmt::format(
            "invalid combination of powder.d10_um = {}, powder.d50_um = {} and powder.d90_um = {} (allowed: D10 < "
            "D50 < D90)",
            value_of("powder.d10_um"), value_of("powder.d50_um"), value_of("powder.d90_um")));
    if (p.d_min_m != 0.0 && !(p.d_min_m < p.d50_m))
        throw CaseError(fmt::format("invalid value for powder.d_min_um: {} (allowed: 0 or below powder.d50_um = {})",
                                    value_of("powder.d_min_um"), value_of("powder.d50_um")));
    if (p.d_max_m != 0.0 && !(p.d_max_m > p.d50_m))
        throw CaseError(fmt::format("invalid value for powder.d_max_um: {} (allowed: 0 or above powder.d50_um = {})",
                                    value_of("powder.d_max_um"), value_of("powder.d50_um")));
}

// The gap must be wider than the largest grain.
template <typename ValueOf>
void check_annular_gap(const model::Case& c, const ValueOf& value_of, const std::string& size_key) {
    const double width = c.nozzle.annulus_outer_m - c.nozzle.annulus_inner_m;
    const double d_max = 2.0 * model::SizeDistribution::of(c.powder).max_radius_m();
    if (!(width > d_max))
        throw CaseError(fmt::format(
            "invalid combination of nozzle.annulus_inner_mm = {} and nozzle.annulus_outer_mm = {}: the gap is {} um "
            "wide (allowed: wider than the largest grain, {} um across ({}))",
            value_of("nozzle.annulus_inner_mm"), value_of("nozzle.annulus_outer_mm"), short_number(width / units::um),
            short_number(d_max / units::um),
            c.powder.size_distribution == model::SizeDistributionKind::mono ? size_key : "powder.size_distribution"));
}

// Relations between keys, checked once every key is applied.
void check_consistency(const model::Case& c, const toml::table& t) {
    auto value_of = [&](std::string_view dotted) -> std::string {
        const toml::node* n = t.at_path(dotted).node();
        return n ? show(*n) : find_key(dotted)->current(c) + " (default)";
    };
    const SizeKey size = size_key(t);
    const double outlet_radius_um = 0.5 * c.nozzle.outlet_diameter_m / units::um;
    const bool mono = c.powder.size_distribution == model::SizeDistributionKind::mono;
    const bool annular = c.nozzle.kind == model::NozzleKind::annular;
    if (!mono) check_size_distribution(c, value_of);
    if (annular) check_annular_gap(c, value_of, size.key);
    if (!mono || annular) {
        // (the disc checks below are the mono powder's and the discrete nozzle's)
    } else if (!(c.powder.radius_m / units::um < outlet_radius_um))
        throw CaseError(
            fmt::format("invalid value for {}: {} (allowed: a number of micrometres, {} <= value <= {}, "
                        "smaller than the outlet {}, {} um for nozzle.outlet_diameter_mm = {})",
                        size.key, value_of(size.key), 0.5 * size.factor, 5000 * size.factor,
                        size.factor == 1.0 ? "radius" : "diameter", short_number(size.factor * outlet_radius_um),
                        short_number(c.nozzle.outlet_diameter_m / units::mm)));
    if (!mono && !annular) {
        const double d_max = 2.0 * model::SizeDistribution::of(c.powder).max_radius_m();
        if (!(d_max < c.nozzle.outlet_diameter_m))
            throw CaseError(fmt::format(
                "invalid combination of powder.size_distribution = \"{}\" and nozzle.outlet_diameter_mm = {}: the "
                "largest grain, {} um across, does not fit the outlet (allowed: grains smaller than the outlet; lower "
                "powder.d_max_um or the table's last diameter)",
                model::to_string(c.powder.size_distribution), value_of("nozzle.outlet_diameter_mm"),
                short_number(d_max / units::um)));
    }
    if (mono && c.process.speed_model == model::SpeedModel::size_dependent) {
        const double r = c.powder.radius_m;
        if (r < inflow::size_dependent_min_radius_m * (1 - 1e-12) ||
            r > inflow::size_dependent_max_radius_m * (1 + 1e-12))
            throw CaseError(fmt::format(
                "invalid value for {}: {} (allowed with process.speed_model = \"size-dependent\": {} to {} um, the "
                "range of the paper's Fig. 3)",
                size.key, value_of(size.key), 15 * size.factor, 75 * size.factor));
    }
    for (double s : c.domain.standoffs_m)
        if (s > c.domain.depth_m * (1 + 1e-12))
            throw CaseError(
                fmt::format("invalid value for domain.standoffs_mm: {} (allowed: each stand-off > 0 and "
                            "<= domain.depth_mm = {})",
                            value_of("domain.standoffs_mm"), short_number(c.domain.depth_m / units::mm)));
    check_below_the_outlets(c, value_of);
    if (!annular && c.nozzle.outlets > 1) {
        const double spacing = 2.0 * c.nozzle.radial_offset_m * std::sin(pi / c.nozzle.outlets);
        if (spacing < c.nozzle.outlet_diameter_m)
            throw CaseError(fmt::format(
                "invalid value for nozzle.outlets: {} (allowed: few enough that the outlet discs do not overlap; "
                "adjacent centres are {} mm apart for nozzle.radial_offset_mm = {}, the discs {} mm wide)",
                c.nozzle.outlets, fmt::format("{:.3g}", spacing / units::mm),
                short_number(c.nozzle.radial_offset_m / units::mm),
                short_number(c.nozzle.outlet_diameter_m / units::mm)));
    }
    check_contact_law(c, value_of);
    if (c.substrate.enabled()) check_substrate(c, value_of);
    const double dt = contact::time_step_s(c);
    if (!(std::isfinite(dt) && dt >= std::numeric_limits<double>::min()))
        throw CaseError(fmt::format(
            "invalid combination of powder.radius_um = {}, powder.density_kg_m3 = {}, powder.youngs_modulus_gpa = {} "
            "and run.timestep_factor = {} (allowed: values whose time step f r sqrt(rho / E) is a finite positive "
            "number; here it is {} s)",
            value_of("powder.radius_um"), value_of("powder.density_kg_m3"), value_of("powder.youngs_modulus_gpa"),
            value_of("run.timestep_factor"), dt));
    check_outlets_not_crowded(c, value_of, size.key);
    const double reach =
        annular ? c.nozzle.annulus_outer_m : c.nozzle.radial_offset_m + 0.5 * c.nozzle.outlet_diameter_m;
    if (reach > c.domain.half_width_m)
        throw CaseError(fmt::format(
            "invalid value for domain.half_width_mm: {} (allowed: larger than {} = {} mm, so that the outlets lie "
            "inside the domain)",
            value_of("domain.half_width_mm"),
            annular ? "nozzle.annulus_outer_mm" : "nozzle.radial_offset_mm + half the outlet diameter",
            short_number(reach / units::mm)));
}

// run.steady_state_grains = N sets powder.grains to the batch that has N
// grains in its steady-state window. case.toml then holds both; read back,
// powder.grains must be that batch.
void resolve_steady_state_grains(model::Case& c, const toml::table& table) {
    if (c.run.steady_state_grains <= 0) return;
    const std::int64_t grains = inflow::grains_for_steady_state(c, c.run.steady_state_grains);
    if (grains > 100'000'000)
        throw CaseError(
            fmt::format("invalid value for run.steady_state_grains: {} (allowed: a number that needs at "
                        "most 100000000 grains in the batch; it needs {})",
                        c.run.steady_state_grains, grains));
    if (const toml::node* n = table.at_path("powder.grains").node(); n && c.powder.grains != grains)
        throw CaseError(
            fmt::format("invalid combination of run.steady_state_grains = {} and powder.grains = {} "
                        "(allowed: one of them, or powder.grains = {}, the batch that has {} grains in "
                        "its steady-state window)",
                        c.run.steady_state_grains, show(*n), grains, c.run.steady_state_grains));
    c.powder.grains = grains;
}

}  // namespace

std::string short_number(double value) {
    // Twelve significant digits hide the round-off of unit conversions
    // (13e-3 m / 1e-3 = 12.999999999999998 mm is "13").
    return fmt::format("{:.12g}", value);
}

std::string exact_number(double value_si, double unit) {
    if (!std::isfinite(value_si)) return fmt::format("{}", value_si);
    if (value_si == 0.0) return std::signbit(value_si) ? "-0.0" : "0";  // TOML's "-0" is the integer 0
    for (int digits = 1; digits <= 17; ++digits) {
        // Round to `digits` significant digits, then write that number in its
        // shortest form (20, not 2e+01).
        const double rounded = std::strtod(fmt::format("{:.{}g}", value_si / unit, digits).c_str(), nullptr);
        if (rounded * unit == value_si) return fmt::format("{}", rounded);
    }
    return fmt::format("{}", value_si / unit);  // no decimal reads back exactly: the nearest
}

toml::table parse_case_text(std::string_view text, std::string_view source_name) {
    return parse_bounded_toml(text, source_name, "case file");
}

toml::table read_case_file(const std::filesystem::path& path) {
    return parse_case_text(read_input_file(path, "case file"), path.string());
}

namespace {
constexpr std::size_t max_set_bytes = 64 * 1024;  // a --set value; a case file may hold 1 MiB

// Splits "section.key", or explains what is expected.
std::pair<std::string, std::string> split_key(std::string_view dotted, std::string_view context) {
    const std::string key(dotted);
    const auto dot = key.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == key.size() || key.find('.', dot + 1) != std::string::npos)
        throw CaseError(fmt::format("invalid {} key '{}': expected section.key, with section one of: {}", context,
                                    clipped(key), section_names()));
    return {key.substr(0, dot), key.substr(dot + 1)};
}

toml::table& section_of(toml::table& table, const std::string& section) {
    toml::node_view<toml::node> slot = table[section];
    if (slot && !slot.is_table()) throw CaseError(fmt::format("invalid case: [{}] must be a table", section));
    if (!slot) table.insert(section, toml::table{});
    return *table[section].as_table();
}
}  // namespace

// A size given one way replaces the other (as a later --set replaces a file's
// value), so that --set powder.diameter_um=30 works on a case.toml, which
// holds the radius.
void forget_other_spelling(toml::table& sec, const std::string& section, const std::string& name) {
    if (section != "powder") return;
    if (name == "diameter_um") sec.erase("radius_um");
    if (name == "radius_um") sec.erase("diameter_um");
    if (name == "psd_file") sec.erase("psd_table");
    if (name == "psd_table") sec.erase("psd_file");
}

void assign_key(toml::table& table, std::string_view dotted_key, const toml::node& value) {
    const auto parts = split_key(dotted_key, "case");
    const std::string& name = parts.second;  // (a structured binding cannot be captured before C++20 in clang 14)
    toml::table& sec = section_of(table, parts.first);
    forget_other_spelling(sec, parts.first, name);
    value.visit([&](const auto& v) { sec.insert_or_assign(name, v); });
}

void apply_override(toml::table& table, std::string_view assignment) {
    const auto eq = assignment.find('=');
    if (eq == std::string_view::npos)
        throw CaseError(
            fmt::format("invalid --set {}: expected KEY=VALUE, e.g. --set powder.radius_um=25", clipped(assignment)));
    std::string key(assignment.substr(0, eq));
    std::string text(assignment.substr(eq + 1));
    while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
    const auto [section, name] = split_key(key, "--set");
    // "v = 7\nfoo = 2" would parse as two keys, the second dropped unseen.
    if (text.find_first_of("\n\r") != std::string::npos)
        throw CaseError(
            fmt::format("invalid --set {}: the value spans several lines (allowed: one TOML value on one "
                        "line, e.g. --set {}=25)",
                        key, key));
    const std::string document = "v = " + text;
    if (document.size() > max_set_bytes)
        throw CaseError(fmt::format("invalid --set {}: the value is {} bytes (allowed: at most {})", key, text.size(),
                                    max_set_bytes));
    if (const std::size_t depth = toml_nesting_depth(document); depth > max_toml_depth)
        throw CaseError(fmt::format("invalid --set {}: the value nests {} levels deep (allowed: at most {})", key,
                                    depth, max_toml_depth));
    toml::table& sec = section_of(table, section);
    forget_other_spelling(sec, section, name);
    try {
        toml::table parsed = toml::parse(document);
        sec.insert_or_assign(name, *parsed["v"].node());
    } catch (const toml::parse_error&) {
        sec.insert_or_assign(name, text);  // a bare word: a string
    }
}

model::Case build_case(const toml::table& table) {
    // Reject anything we do not know first, so that a typo never passes silently.
    for (const auto& [section_key, section_node] : table) {
        const std::string section(section_key.str());
        if (!section_node.is_table())
            throw CaseError(fmt::format("invalid case: '{}' is not a section; sections are: {}", clipped(section),
                                        section_names()));
        if (keys_of_section(section).empty())
            throw CaseError(fmt::format("unknown section [{}] (sections are: {})", clipped(section), section_names()));
        for (const auto& [name, node] : *section_node.as_table()) {
            const std::string dotted = section + "." + std::string(name.str());
            if (!find_key(dotted))
                throw CaseError(fmt::format("unknown key {} (keys of [{}]: {})", clipped(dotted), section,
                                            keys_of_section(section)));
        }
    }
    if (table.at_path("powder.radius_um").node() && table.at_path("powder.diameter_um").node())
        throw CaseError(
            fmt::format("powder.radius_um = {} and powder.diameter_um = {} are both given (allowed: one "
                        "of them; the diameter is twice the radius)",
                        show(*table.at_path("powder.radius_um").node()),
                        show(*table.at_path("powder.diameter_um").node())));
    if (table.at_path("powder.psd_table").node() && table.at_path("powder.psd_file").node())
        throw CaseError(
            "powder.psd_table and powder.psd_file are both given (allowed: one of them; case.toml writes the "
            "file's rows as powder.psd_table)");
    model::Case c = model::default_case();
    // Presets first: they fill their section; explicit keys then override.
    for (std::string_view preset : {"nozzle.preset", "powder.material"})
        if (const toml::node* n = table.at_path(preset).node()) {
            const KeySpec* k = find_key(preset);
            k->apply(c, *n, k->key, k->allowed);
        }
    for (const KeySpec& k : key_table()) {
        if (k.key == "nozzle.preset" || k.key == "powder.material") continue;
        if (const toml::node* n = table.at_path(k.key).node()) k.apply(c, *n, k.key, k.allowed);
    }
    check_consistency(c, table);
    resolve_steady_state_grains(c, table);
    return c;
}

std::vector<std::string> impact_keys() {
    std::vector<std::string> keys = {"powder.material", "powder.youngs_modulus_gpa", "powder.poisson_ratio",
                                     "powder.density_kg_m3", "powder.friction_coefficient"};
    for (const KeySpec& k : key_table())  // the contact law's own keys; an impact without contacts means nothing
        if (k.key.starts_with("contact.") && k.key != "contact.enabled") keys.emplace_back(k.key);
    return keys;
}

model::Case build_impact_case(const toml::table& table) {
    const std::vector<std::string> allowed = impact_keys();
    for (const auto& [section, node] : table) {
        const toml::table* keys = node.as_table();
        if (!keys) throw CaseError(fmt::format("invalid case: '{}' is not a section", clipped(section.str())));
        for (const auto& [name, value] : *keys) {
            const std::string dotted = fmt::format("{}.{}", section.str(), name.str());
            if (std::find(allowed.begin(), allowed.end(), dotted) == allowed.end())
                throw CaseError(fmt::format("invalid key {} for an impact (allowed: {})", clipped(dotted),
                                            fmt::join(allowed, ", ")));
        }
    }
    model::Case c = model::default_case();
    for (const std::string& key : allowed)  // powder.material first: it fills the four others
        if (const toml::node* n = table.at_path(key).node()) {
            const KeySpec* k = find_key(key);
            k->apply(c, *n, k->key, k->allowed);
        }
    check_contact_law(c, [&](std::string_view dotted) -> std::string {
        const toml::node* n = table.at_path(dotted).node();
        return n ? show(*n) : find_key(dotted)->current(c) + " (default)";
    });
    return c;
}

std::string case_to_toml(const model::Case& c) {
    std::string out;
    std::string section;
    for (const KeySpec& k : key_table()) {
        const std::string s(k.key.substr(0, k.key.find('.')));
        if (s != section) {
            out += fmt::format("{}[{}]\n", section.empty() ? "" : "\n", s);
            section = s;
        }
        if (k.written) out += fmt::format("{} = {}\n", k.key.substr(k.key.find('.') + 1), k.current(c));
    }
    return out;
}

std::vector<KeyDoc> documented_keys() {
    std::vector<KeyDoc> docs;
    const model::Case d = model::default_case();
    for (const KeySpec& k : key_table())
        docs.push_back({std::string(k.key), std::string(k.allowed), k.current(d), k.written});
    return docs;
}

}  // namespace dedstream::io
