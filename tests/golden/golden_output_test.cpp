// Golden outputs: the results of a fixed set of cases, as digests of every
// number the interfaces report, compared with the digests recorded before a
// refactor. A refactor must keep them bit for bit (the rule of every
// structural change); a change that means to change results must say so by
// regenerating the file (DEDSTREAM_UPDATE_GOLDEN=path/to/golden_outputs.txt)
// and bumping results_revision.
//
// What is digested is the interface as it was when the file was recorded:
// the summary keys and case keys listed below (new keys may be added to the
// summary without touching this test), every field of every contact record,
// every inflow grain, density samples, `collide` results and the numbers of
// every point of the paper's campaigns. Numbers enter as exact hexadecimal
// floats, so a one-ulp change is a failure. The gas and work-piece cases
// (recorded with results revision 4) digest the work plane, caustic, steady
// state and substrate sections of the summary too, every number in them.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dedstream/engines/two_grain_impact.hpp"
#include "dedstream/inflow/grain_supply.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/io/results.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/observe/density_sampler.hpp"
#include "dedstream/simulation.hpp"
#include "dedstream/sweep/paper_campaigns.hpp"
#include "dedstream/sweep/sweep_spec.hpp"

#ifndef DEDSTREAM_GOLDEN_FILE
#error "DEDSTREAM_GOLDEN_FILE must name tests/golden/golden_outputs.txt"
#endif

using namespace dedstream;

namespace {

// Accumulates numbers and words into a 64-bit FNV-1a digest of their exact text.
class Digest {
public:
    Digest& add(double x) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%a;", x);
        return text(buf);
    }
    Digest& add(std::int64_t n) { return text(std::to_string(n) + ";"); }
    Digest& add(const Vec3& v) { return add(v.x).add(v.y).add(v.z); }
    Digest& text(std::string_view s) {
        for (unsigned char c : s) {
            h_ ^= c;
            h_ *= 0x100000001b3ULL;
        }
        return *this;
    }
    std::string hex() const {
        char buf[17];
        std::snprintf(buf, sizeof buf, "%016" PRIx64, h_);
        return buf;
    }

private:
    std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

// The summary keys of results revision 3 (every one but the wall-clock ones
// and results_revision itself, a version stamp that a change of the
// summary's contents bumps while every number stays the same), less the fast
// engine's event count: a measure of its work, not of the stream, which its
// cells change and nothing else does (FastEngine.CellShapeAndDriftChangeTheCostButNotTheResult;
// removed when the cells were sized for the stream's density, with every other
// digest as recorded before: docs/notes/2026-12-25-cells-by-density.md).
const std::vector<std::string> summary_keys = {"grains",           "seed",
                                               "engine",           "insertion",
                                               "timestep_factor",  "collided_fraction",
                                               "collided_grains",  "standard_error",
                                               "contacts",         "contacts_ended_by_exit",
                                               "mean_rebound_deg", "simulated_seconds",
                                               "timestep_s",       "steps",
                                               "grain_steps",      "insertion_redraws",
                                               "grain_speed_m_s",  "insertion_rate_per_s",
                                               "focus_depth_mm"};
// The case keys of results revision 3, as they appear in summary.json's "case".
const std::map<std::string, std::vector<std::string>> case_keys = {
    {"nozzle", {"preset", "outlets", "radial_offset_mm", "outlet_diameter_mm", "inclination_deg"}},
    {"powder",
     {"material", "youngs_modulus_gpa", "poisson_ratio", "density_kg_m3", "friction_coefficient", "radius_um",
      "grains"}},
    {"process", {"carrier_gas_l_min", "deposition_rate_g_min", "dispersion", "speed_model", "insertion"}},
    {"domain", {"half_width_mm", "depth_mm", "standoffs_mm"}},
    {"run", {"seed", "engine", "timestep_factor"}},
};

void add_json(Digest& d, const nlohmann::ordered_json& j) {
    if (j.is_number_float())
        d.add(j.get<double>());
    else if (j.is_number_integer())
        d.add(j.get<std::int64_t>());
    else
        d.text(j.dump()).text(";");
}

std::string summary_digest(const RunResult& r) {
    const nlohmann::ordered_json j = io::summary_json(r);
    Digest d;
    for (const auto& k : summary_keys) {
        d.text(k).text("=");
        const auto& v = j.at(k);
        if (v.is_object())
            for (const auto& [name, x] : v.items()) d.text(name).text(":"), add_json(d, x);
        else
            add_json(d, v);
    }
    for (const auto& [section, keys] : case_keys)
        for (const auto& k : keys) {
            d.text(section + "." + k + "=");
            const auto& v = j.at("case").at(section).at(k);
            if (v.is_array())
                for (const auto& x : v) add_json(d, x);
            else
                add_json(d, v);
        }
    return d.hex();
}

std::string contacts_digest(const std::vector<observe::ContactRecord>& records) {
    Digest d;
    for (const auto& c : records) {
        d.add(c.grain_i).add(c.grain_j).add(c.onset_time_s).add(c.point).add(c.velocity_before_i);
        d.add(c.velocity_before_j).add(c.end_time_s).add(c.velocity_after_i).add(c.velocity_after_j);
        d.add(c.spin_after_i).add(c.spin_after_j).add(c.max_overlap_m).add(c.normal_impulse_n_s);
        d.add(c.tangential_impulse_n_s).add(c.steps).add(std::int64_t{c.sliding}).add(std::int64_t{c.ended_by_exit});
    }
    return d.hex();
}

std::string inflow_digest(const model::Case& c) {
    Digest d;
    inflow::InflowSource source(c);
    while (auto g = source.next())
        d.add(g->id).add(g->time_s).add(std::int64_t{g->outlet}).add(g->position).add(g->velocity).add(g->radius_m);
    return d.hex();
}

model::Case make_case(const std::vector<std::string>& sets) {
    toml::table t;
    for (const auto& s : sets) io::apply_override(t, s);
    return io::build_case(t);
}

// name -> "digest headline"
using Entries = std::map<std::string, std::string>;

std::string headline(const RunResult& r) {
    std::ostringstream s;
    s << "contacts=" << r.contacts;
    for (const auto& st : r.standoffs) s << " f" << st.standoff_m * 1e3 << "=" << st.fraction;
    return s.str();
}

void record_run(Entries& out, const std::string& name, const model::Case& c, const RunOptions& options = {}) {
    const RunResult r = run_case(c, options);
    out[name + ".summary"] = summary_digest(r) + " " + headline(r);
    out[name + ".contacts"] = contacts_digest(r.contact_log) + " records=" + std::to_string(r.contact_log.size());
}

// The stream cases: every engine, timing, dispersion and speed model.
void record_streams(Entries& out) {
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {"default_fast", {"powder.grains=1500"}},
        {"densest_fast", {"powder.grains=1500", "process.carrier_gas_l_min=2"}},
        {"poisson_strong_fast", {"powder.grains=1200", "process.insertion=poisson", "process.dispersion=strong"}},
        {"none_fast", {"powder.grains=1000", "process.dispersion=none", "run.seed=7"}},
        {"sizedep45_fast",
         {"powder.grains=800", "powder.radius_um=45", "process.speed_model=size-dependent",
          "process.carrier_gas_l_min=2"}},
        {"sparse75_poisson_fast",
         {"powder.grains=600", "powder.radius_um=75", "process.carrier_gas_l_min=8", "process.deposition_rate_g_min=10",
          "process.insertion=poisson"}},
        {"f025_fast", {"powder.grains=600", "run.timestep_factor=0.25", "domain.standoffs_mm=[5, 13, 16.5, 20]"}},
        // The reference engine (a few seconds), and near the outlets where it is cheap.
        {"reference_default", {"powder.grains=400", "run.engine=reference"}},
        {"reference_near",
         {"powder.grains=300", "domain.depth_mm=3", "domain.standoffs_mm=[1, 3]", "process.dispersion=20",
          "run.engine=reference"}},
        {"fast_near",
         {"powder.grains=300", "domain.depth_mm=3", "domain.standoffs_mm=[1, 3]", "process.dispersion=20"}},
    };
    for (const auto& [name, sets] : cases) {
        const model::Case c = make_case(sets);
        record_run(out, name, c);
        out[name + ".inflow"] = inflow_digest(c);
    }
    // A replayed inflow (a listed supply) gives the case's own result.
    const model::Case c = make_case({"powder.grains=700"});
    std::vector<inflow::InflowGrain> grains;
    inflow::InflowSource source(c);
    while (auto g = source.next()) grains.push_back(*g);
    inflow::ListedSupply listed(grains);
    RunOptions o;
    o.supply = &listed;
    record_run(out, "replayed_fast", c, o);
}

// Every number of a summary section (object or array), in order.
// The names of the summary sections' entries as of results revision 5: the
// digest reads these (and numeric names: stand-offs, diameters), so that a new
// entry changes no digest; a changed value of one of these does.
const std::set<std::string> section_keys_of_revision_5 = {"axial_velocity_m_s",
                                                          "behaviour",
                                                          "catchment",
                                                          "caught_grains",
                                                          "caught_mass_fraction",
                                                          "centroid_mm",
                                                          "collided_fraction",
                                                          "count",
                                                          "d4sigma_mm",
                                                          "d86_mm",
                                                          "flight_time_s",
                                                          "gauss_1e2_mm",
                                                          "grains",
                                                          "grains_crossing",
                                                          "grains_measured",
                                                          "impacts",
                                                          "landed_grains",
                                                          "landed_mass_fraction",
                                                          "mass_fraction",
                                                          "mean_flux_kg_m2_s",
                                                          "peak_flux_kg_m2_s",
                                                          "radial_velocity_m_s",
                                                          "rebounded_contacts",
                                                          "rebounded_fraction",
                                                          "rebounded_grains",
                                                          "rebounded_mass_fraction",
                                                          "standard_error",
                                                          "standoff_mm",
                                                          "waist_d86_mm",
                                                          "waist_z_mm",
                                                          "window_s",
                                                          "work_plane",
                                                          "z_histogram_counts",
                                                          "z_histogram_edges_mm",
                                                          "z_mean_mm",
                                                          "z_mm",
                                                          "z_p10_mm",
                                                          "z_p50_mm",
                                                          "z_p90_mm"};

bool digested(const std::string& name) {
    return section_keys_of_revision_5.count(name) > 0 ||
           (!name.empty() && name.find_first_not_of("0123456789.-e+") == std::string::npos);
}

void add_section(Digest& d, const nlohmann::ordered_json& j) {
    if (j.is_object()) {
        for (const auto& [name, x] : j.items())
            if (digested(name)) d.text(name).text(":"), add_section(d, x);
    } else if (j.is_array()) {
        for (const auto& x : j) add_section(d, x);
    } else {
        add_json(d, j);
    }
}

// Drag in both engines, every gas model and drag law, the work piece: the
// paths under drag are integrated, so a change of the integrator, the jets
// or the field's interpolation by one ulp shows here (and the work plane is
// found by the recorder's walks, on the threads the test runs with).
void record_gas(Entries& out) {
    const std::string field = std::string(DEDSTREAM_SOURCE_DIR) + "/validation/openfoam/data/gas_field_0p5mm.csv.gz";
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {"gas_jets_fast", {"powder.grains=600", "gas.model=\"jets\""}},
        {"gas_jets_densest_fast", {"powder.grains=500", "gas.model=\"jets\"", "process.carrier_gas_l_min=2"}},
        {"gas_uniform_putnam_fast",
         {"powder.grains=400", "gas.model=\"uniform\"", "gas.drag=\"putnam\"", "gas.velocity_m_s=[0.0, 0.0, 6.0]"}},
        {"gas_jets_rebounding_wall_fast",
         {"powder.grains=400", "gas.model=\"jets\"", "substrate.standoff_mm=13.0", "substrate.behaviour=\"rebound\""}},
        {"gas_jets_absorbing_wall_fast",
         {"powder.grains=300", "gas.model=\"jets\"", "substrate.standoff_mm=13.0", "substrate.behaviour=\"absorb\""}},
        {"gas_field_putnam_free",
         {"powder.grains=300", "gas.model=\"field\"", "gas.field_file=\"" + field + "\"", "gas.drag=\"putnam\"",
          "gas.species=\"argon\"", "contact.enabled=false"}},
        {"gas_jets_reference_near",
         {"powder.grains=150", "gas.model=\"jets\"", "domain.depth_mm=3", "domain.standoffs_mm=[1, 3]",
          "process.dispersion=20", "run.engine=reference"}},
    };
    for (const auto& [name, sets] : cases) {
        const RunResult r = run_case(make_case(sets));
        const nlohmann::ordered_json j = io::summary_json(r);
        Digest d;
        for (const char* section : {"work_plane", "caustic", "steady_state", "substrate"})
            if (j.contains(section)) d.text(section).text("="), add_section(d, j.at(section));
        out[name + ".summary"] = summary_digest(r) + " " + headline(r);
        out[name + ".plane"] = d.hex();
        out[name + ".contacts"] = contacts_digest(r.contact_log) + " records=" + std::to_string(r.contact_log.size());
    }
}

void record_density(Entries& out) {
    const model::Case c = make_case({"powder.grains=500", "process.dispersion=strong"});
    observe::DensitySampler sampler(2e-5, 0.4e-3, motion::FlightLaw::of(c));
    RunOptions o;
    o.observers.push_back(&sampler);
    const RunResult r = run_case(c, o);
    Digest d;
    for (const auto& s : sampler.samples()) d.add(s.time_s).add(s.x_m).add(s.z_m);
    out["density_strong.samples"] = d.hex() + " samples=" + std::to_string(sampler.samples().size());
    out["density_strong.summary"] = summary_digest(r) + " " + headline(r);
}

void record_impacts(Entries& out) {
    struct Impact {
        double r1_um, r2_um, v, b, f, phase;
    };
    const std::vector<Impact> impacts = {
        {15, 15, 3, 0.0, 1, 0.5},    {15, 15, 3, 0.6, 1, 0.5},     {15, 15, 3, 0.6, 1, 0.1},
        {15, 15, 3, 0.6, 1, 0.9},    {15, 15, 1, 0.3, 0.3, 0.5},   {15, 15, 10, 0.95, 1, 0.5},
        {15, 45, 3, 0.6, 1, 0.5},    {45, 15, 10, 0.3, 0.05, 0.2}, {15, 15, 3, 0.6, 0.05, 0.5},
        {75, 75, 5, 0.8, 0.25, 0.7},
    };
    for (std::size_t k = 0; k < impacts.size(); ++k) {
        const Impact& i = impacts[k];
        engines::ImpactSetup s;
        s.radius1_m = i.r1_um * 1e-6;
        s.radius2_m = i.r2_um * 1e-6;
        s.relative_speed_m_s = i.v;
        s.impact_parameter = i.b;
        s.timestep_factor = i.f;
        s.onset_phase = i.phase;
        s.contact_case = model::default_case();
        const engines::ImpactResult r = engines::simulate_impact(s);
        Digest d;
        d.add(r.deflection_deg[0]).add(r.deflection_deg[1]).add(r.contact_seconds).add(r.contact_steps);
        d.add(r.energy_ratio).add(r.timestep_s);
        for (const auto& p : r.pair_parameters) d.add(p.value);
        d.add(r.normal_impulse_n_s).add(r.tangential_impulse_n_s).add(r.max_overlap_m).add(std::int64_t{r.sliding});
        for (int g = 0; g < 2; ++g) d.add(r.pre_velocity[g]).add(r.post_velocity[g]).add(r.post_spin[g]);
        d.add(r.angular_momentum_before).add(r.angular_momentum_after);
        char name[32];
        std::snprintf(name, sizeof name, "collide_%02zu", k);
        out[name] = d.hex();
    }
}

// Every point of the paper's campaigns (as results.csv holds them), at few grains.
void record_campaigns(Entries& out) {
    toml::table base;
    io::apply_override(base, "powder.grains=150");
    for (const sweep::Campaign& c : sweep::paper_sweeps(base, {4, 5, 6, 8})) {
        Digest d;
        for (const sweep::SweepPoint& p : sweep::expand(c.spec)) {
            RunOptions o;
            o.keep_contacts = false;
            const RunResult r = run_case(p.case_, o);
            for (const auto& [k, v] : p.values) d.text(k).text("=").text(v).text(";");
            d.add(static_cast<std::int64_t>(r.case_.run.seed)).add(r.contacts).add(r.mean_rebound_deg);
            for (const auto& s : r.standoffs) d.add(s.fraction).add(s.standard_error);
        }
        out["campaign_" + c.name] = d.hex();
    }
}

Entries compute_all() {
    Entries e;
    record_streams(e);
    record_gas(e);
    record_density(e);
    record_impacts(e);
    record_campaigns(e);
    return e;
}

Entries read_golden(const std::filesystem::path& path) {
    Entries e;
    std::ifstream f(path);
    std::string line;
    while (std::getline(f, line)) {
        if (line.empty() || line[0] == '#') continue;
        const auto space = line.find(' ');
        e[line.substr(0, space)] = line.substr(space + 1);
    }
    return e;
}

void write_golden(const std::filesystem::path& path, const Entries& e) {
    std::ofstream f(path);
    f << "# Golden outputs (tests/golden/golden_output_test.cpp): name digest [headline].\n"
         "# Regenerate only for an intended change of results: DEDSTREAM_UPDATE_GOLDEN=<this file>.\n";
    for (const auto& [name, value] : e) f << name << " " << value << "\n";
}

std::string digest_of(const std::string& value) { return value.substr(0, value.find(' ')); }

}  // namespace

TEST(GoldenOutputs, EveryResultIsBitIdenticalToTheRecordedOne) {
    const Entries now = compute_all();
    if (const char* update = std::getenv("DEDSTREAM_UPDATE_GOLDEN")) {
        write_golden(update, now);
        GTEST_SKIP() << "golden outputs written to " << update;
    }
    const Entries golden = read_golden(DEDSTREAM_GOLDEN_FILE);
    ASSERT_FALSE(golden.empty()) << "no golden outputs in " << DEDSTREAM_GOLDEN_FILE;
    for (const auto& [name, value] : golden) {
        const auto it = now.find(name);
        ASSERT_NE(it, now.end()) << name << " is no longer computed";
        EXPECT_EQ(digest_of(it->second), digest_of(value))
            << name << " changed: now '" << it->second << "', recorded '" << value << "'";
    }
    EXPECT_EQ(now.size(), golden.size()) << "the test computes entries the golden file lacks: regenerate it";
}
