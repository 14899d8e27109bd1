#include "dedstream/io/results.hpp"

#include <fcntl.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/sphere.hpp"
#include "dedstream/engines/domain_box.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/io/case_error.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/io/toml.hpp"
#include "dedstream/model/size_distribution.hpp"

namespace dedstream::io {

namespace {

nlohmann::ordered_json number_or_null(double x) {
    return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json toml_to_json(const toml::node& n) {
    if (auto t = n.as_table()) {
        nlohmann::ordered_json o = nlohmann::ordered_json::object();
        for (const auto& [k, v] : *t) o[std::string(k.str())] = toml_to_json(v);
        return o;
    }
    if (auto a = n.as_array()) {
        nlohmann::ordered_json o = nlohmann::ordered_json::array();
        for (const auto& v : *a) o.push_back(toml_to_json(v));
        return o;
    }
    if (auto s = n.as_string()) return s->get();
    if (auto i = n.as_integer()) return i->get();
    if (auto f = n.as_floating_point()) return f->get();
    if (auto b = n.as_boolean()) return b->get();
    return nullptr;
}

namespace {

nlohmann::ordered_json mm(double x_m) { return number_or_null(x_m / units::mm); }

// One set of work-plane measures, in the summary's units: every measure of the table by its name.
nlohmann::ordered_json plane_values_json(const observe::PlaneValues& v, const std::vector<double>& diameters_m) {
    nlohmann::ordered_json j;
    for (const observe::MeasureInfo& m : observe::plane_measures) {
        const nlohmann::ordered_json x = number_or_null(observe::in_unit(v, m.id));
        const std::string name(m.name);
        if (m.component < 0)
            j[name] = x;
        else
            j[name][static_cast<std::size_t>(m.component)] = x;  // a list: the centroid's [x, y]
    }
    nlohmann::ordered_json catchment = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < diameters_m.size() && k < v.catchment.size(); ++k)
        catchment[exact_number(diameters_m[k], units::mm)] = number_or_null(v.catchment[k]);
    j[std::string(observe::catchment_name)] = catchment;
    return j;
}

// One plane's measures: the grain counts, every measure, their standard errors.
nlohmann::ordered_json measures_json(const observe::WorkPlaneMeasures& m, const std::vector<double>& diameters_m) {
    nlohmann::ordered_json one;
    one["grains_crossing"] = m.grains_crossing;
    one["grains_measured"] = m.grains_measured;
    one.update(plane_values_json(m.value, diameters_m));
    one["gauss_fit_r2"] = number_or_null(m.gauss_fit_r2);
    one["peak_flux_from"] = m.peak_from_largest_bin ? "largest_bin" : "gaussian_fit";
    if (!m.undefined_reason.empty()) one["null_reason"] = m.undefined_reason;
    one["standard_error"] = plane_values_json(m.standard_error, diameters_m);
    return one;
}

nlohmann::ordered_json planes_json(const std::vector<observe::PlaneReport>& planes,
                                   const std::vector<double>& diameters_m) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const observe::PlaneReport& p : planes)
        j[exact_number(p.z_m, units::mm)] = measures_json(p.measures, diameters_m);
    return j;
}

nlohmann::ordered_json caustic_json(const observe::CausticReport& c) {
    nlohmann::ordered_json j;
    auto list = [](const std::vector<double>& v) {
        nlohmann::ordered_json a = nlohmann::ordered_json::array();
        for (double x : v) a.push_back(mm(x));
        return a;
    };
    j["z_mm"] = list(c.z_m);
    j["d4sigma_mm"] = list(c.d4sigma_m);
    j["d86_mm"] = list(c.d86_m);
    j["waist_z_mm"] = mm(c.waist.z_m);
    j["waist_d86_mm"] = mm(c.waist.d86_m);
    j["waist_z_standard_error_mm"] = mm(c.waist.z_standard_error_m);
    j["waist_d86_standard_error_mm"] = mm(c.waist.d86_standard_error_m);
    j["waist_outside_domain"] = c.waist.outside_domain;
    return j;
}

nlohmann::ordered_json differences_json(const std::vector<observe::PairedDifference>& d,
                                        const std::vector<double>& standoffs_m,
                                        const std::vector<double>& diameters_m) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < d.size() && k < standoffs_m.size(); ++k) {
        nlohmann::ordered_json one = plane_values_json(d[k].value, diameters_m);
        one["standard_error"] = plane_values_json(d[k].standard_error, diameters_m);
        j[exact_number(standoffs_m[k], units::mm)] = one;
    }
    return j;
}

nlohmann::ordered_json steady_state_json(const observe::SteadyStateReport& s, const model::Case& c) {
    nlohmann::ordered_json j;
    // A batch shorter than 2 T_f has no window: its bounds would come out reversed, so none is written.
    if (s.window_end_s >= s.window_begin_s)
        j["window_s"] = {s.window_begin_s, s.window_end_s};
    else
        j["window_s"] = nullptr;
    j["flight_time_s"] = s.flight_time_s;
    j["grains"] = s.grains;
    nlohmann::ordered_json fraction = nlohmann::ordered_json::object(), error = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < s.collided_fraction.size(); ++k) {
        const std::string key = exact_number(c.domain.standoffs_m[k], units::mm);
        fraction[key] = number_or_null(s.collided_fraction[k]);
        error[key] = number_or_null(s.standard_error[k]);
    }
    j["collided_fraction"] = fraction;
    j["standard_error"] = error;
    j["work_plane"] = planes_json(s.work_plane, c.observe.melt_pool_diameters_m);
    return j;
}

// Per size class: its diameters, shares, collided fraction, rebound, work plane.
nlohmann::ordered_json size_classes_json(const std::vector<SizeClassResult>& classes, const model::Case& c) {
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    for (const SizeClassResult& k : classes) {
        nlohmann::ordered_json j;
        j["diameter_um"] = {k.d_lo_m / units::um, k.d_hi_m / units::um};
        j["grains"] = k.grains;
        j["number_fraction"] = k.number_fraction;
        j["mass_fraction"] = k.mass_fraction;
        nlohmann::ordered_json fraction = nlohmann::ordered_json::object(), collided = fraction, error = fraction;
        for (const auto& s : k.standoffs) {
            const std::string key = exact_number(s.standoff_m, units::mm);
            fraction[key] = number_or_null(s.fraction);
            collided[key] = s.collided_grains;
            error[key] = number_or_null(s.standard_error);
        }
        j["collided_fraction"] = fraction;
        j["collided_grains"] = collided;
        j["standard_error"] = error;
        j["mean_rebound_deg"] = number_or_null(k.mean_rebound_deg);
        j["rebounds"] = k.rebounds;
        j["mean_slip_ratio"] = number_or_null(k.mean_slip_ratio);
        j["work_plane"] = planes_json(k.work_plane, c.observe.melt_pool_diameters_m);
        all.push_back(j);
    }
    return all;
}

// The camera's view: its pixel, Q, the grains imaged and the time T they
// stand for, the darkest pixel's optical depth and the widths at 14 % of the
// row's peak at the caustic's planes (a whole number of pixels, written to 12
// digits so that 202 pixels of 0.05 mm read 10.1, not 10.100000000000001),
// and their delete-a-group jackknife standard errors.
nlohmann::ordered_json camera_json(const observe::CameraImage& image) {
    nlohmann::ordered_json j;
    j["pixel_mm"] = image.grid.pixel_m / units::mm;
    j["extinction"] = image.extinction;
    j["grains"] = image.grains;
    j["insertion_time_s"] = image.window_s;
    j["max_optical_depth"] =
        image.optical_depth.empty() ? 0.0 : *std::max_element(image.optical_depth.begin(), image.optical_depth.end());
    j["integral_mm2"] = image.integral_m2() / (units::mm * units::mm);
    nlohmann::ordered_json widths = nlohmann::ordered_json::object(), errors = nlohmann::ordered_json::object();
    for (const auto& w : image.width14) {
        widths[exact_number(w.z_m, units::mm)] =
            std::isfinite(w.width_m) ? nlohmann::ordered_json(std::stod(fmt::format("{:.12g}", w.width_m / units::mm)))
                                     : nlohmann::ordered_json(nullptr);
        errors[exact_number(w.z_m, units::mm)] = mm(w.width_se_m);
    }
    j["width14_mm"] = widths;
    j["width14_standard_error_mm"] = errors;
    return j;
}

// The work piece's measures; the rebounded grains' contacts by height in
// bins of a twentieth of the stand-off.
nlohmann::ordered_json substrate_json(const observe::SubstrateReport& s, const model::Case& c) {
    nlohmann::ordered_json j;
    j["standoff_mm"] = c.substrate.standoff_m / units::mm;
    j["behaviour"] = model::to_string(c.substrate.behaviour);
    j["impacts"] = s.impacts;
    j["landed_grains"] = s.landed_grains;
    j["caught_grains"] = s.caught_grains;
    j["rebounded_grains"] = s.rebounded_grains;
    j["landed_mass_fraction"] = s.landed_mass_fraction;
    j["caught_mass_fraction"] = s.caught_mass_fraction;
    j["rebounded_mass_fraction"] = s.rebounded_mass_fraction;
    j["rebounded_fraction"] =
        s.grains_inserted > 0 ? static_cast<double>(s.rebounded_grains) / static_cast<double>(s.grains_inserted) : 0.0;
    nlohmann::ordered_json contacts;
    contacts["count"] = s.rebounded_contacts;
    const std::vector<double>& z = s.rebounded_contact_z_m;
    double sum = 0.0;
    for (double v : z) sum += v;
    contacts["z_mean_mm"] = number_or_null(z.empty() ? std::nan("") : sum / static_cast<double>(z.size()) / units::mm);
    contacts["z_p10_mm"] = mm(observe::quantile_m(z, 0.1));
    contacts["z_p50_mm"] = mm(observe::quantile_m(z, 0.5));
    contacts["z_p90_mm"] = mm(observe::quantile_m(z, 0.9));
    constexpr int bins = 20;
    const double width = c.substrate.standoff_m / bins;
    std::vector<std::int64_t> counts(bins, 0);
    std::vector<double> edges;
    for (int k = 0; k <= bins; ++k) edges.push_back(k * width / units::mm);
    for (double v : z) counts[static_cast<std::size_t>(std::clamp(static_cast<int>(v / width), 0, bins - 1))] += 1;
    contacts["z_histogram_edges_mm"] = edges;
    contacts["z_histogram_counts"] = counts;
    j["rebounded_contacts"] = contacts;
    return j;
}

// The laser's measures per stand-off (docs/theory/laser.md).
nlohmann::ordered_json laser_json(const observe::LaserReport& l, const RunResult& r) {
    const model::Case& c = r.case_;
    nlohmann::ordered_json j;
    j["power_w"] = l.power_w;
    j["profile"] = model::to_string(c.laser.profile);
    j["pixel_mm"] = l.pixel_m / units::mm;
    const auto per_plane = [&](auto value) {
        nlohmann::ordered_json o = nlohmann::ordered_json::object();
        for (const observe::LaserPlane& p : l.planes) o[exact_number(p.z_m, units::mm)] = value(p);
        return o;
    };
    const auto percentiles = [](const observe::Percentiles& t) {
        return nlohmann::ordered_json{{"mean", number_or_null(t.mean)},
                                      {"p10", number_or_null(t.p10)},
                                      {"p50", number_or_null(t.p50)},
                                      {"p90", number_or_null(t.p90)}};
    };
    // Each measure, then its delete-a-group jackknife standard error (null without groups).
    j["jackknife_groups"] = l.groups;
    j["attenuation"] = per_plane([](const observe::LaserPlane& p) { return number_or_null(p.attenuation); });
    j["attenuation_standard_error"] =
        per_plane([](const observe::LaserPlane& p) { return number_or_null(p.attenuation_se); });
    j["power_at_plane_w"] = per_plane([](const observe::LaserPlane& p) { return number_or_null(p.power_w); });
    j["power_at_plane_standard_error_w"] =
        per_plane([](const observe::LaserPlane& p) { return number_or_null(p.power_se_w); });
    j["absorbed_w"] = per_plane([](const observe::LaserPlane& p) { return number_or_null(p.absorbed_w); });
    j["absorbed_standard_error_w"] =
        per_plane([](const observe::LaserPlane& p) { return number_or_null(p.absorbed_se_w); });
    j["scattered_w"] = per_plane([](const observe::LaserPlane& p) { return number_or_null(p.scattered_w); });
    j["scattered_standard_error_w"] =
        per_plane([](const observe::LaserPlane& p) { return number_or_null(p.scattered_se_w); });
    j["energy_balance"] = number_or_null(l.energy_balance);
    j["grain_temperature_k"] = per_plane([&](const observe::LaserPlane& p) { return percentiles(p.temperature_k); });
    j["grain_temperature_standard_error_k"] =
        per_plane([&](const observe::LaserPlane& p) { return percentiles(p.temperature_se_k); });
    j["melted_mass_fraction"] =
        per_plane([](const observe::LaserPlane& p) { return number_or_null(p.melted_mass_fraction); });
    j["melted_mass_fraction_standard_error"] =
        per_plane([](const observe::LaserPlane& p) { return number_or_null(p.melted_mass_fraction_se); });
    if (!r.size_classes.empty()) {
        nlohmann::ordered_json classes = nlohmann::ordered_json::array();
        for (std::size_t k = 0; k < r.size_classes.size(); ++k) {
            nlohmann::ordered_json one;
            one["diameter_um"] = {r.size_classes[k].d_lo_m / units::um, r.size_classes[k].d_hi_m / units::um};
            one["melted_mass_fraction"] = per_plane([k](const observe::LaserPlane& p) {
                return number_or_null(k < p.class_melted_mass_fraction.size() ? p.class_melted_mass_fraction[k]
                                                                              : std::nan(""));
            });
            classes.push_back(one);
        }
        j["size_classes"] = classes;
    }
    return j;
}

}  // namespace

std::string seed_hex(std::uint64_t seed) { return fmt::format("0x{:016x}", seed); }

nlohmann::ordered_json case_to_json(const model::Case& c) { return toml_to_json(toml::parse(case_to_toml(c))); }

nlohmann::ordered_json summary_json(const RunResult& r) {
    const model::Case& c = r.case_;
    nlohmann::ordered_json j;
    j["grains"] = c.powder.grains;
    j["seed"] = c.run.seed;
    j["seed_hex"] = seed_hex(c.run.seed);  // 19 digits survive no spreadsheet (15) or JavaScript (2^53)
    j["engine"] = r.engine;
    j["insertion"] = model::to_string(c.process.insertion);
    j["timestep_factor"] = c.run.timestep_factor;
    nlohmann::ordered_json fraction = nlohmann::ordered_json::object();
    nlohmann::ordered_json collided = nlohmann::ordered_json::object();
    nlohmann::ordered_json error = nlohmann::ordered_json::object();
    for (const auto& s : r.standoffs) {
        const std::string key = exact_number(s.standoff_m, units::mm);  // distinct stand-offs, distinct keys
        fraction[key] = s.fraction;
        collided[key] = s.collided_grains;
        error[key] = s.standard_error;
    }
    j["collided_fraction"] = fraction;
    j["collided_grains"] = collided;
    j["standard_error"] = error;
    j["contacts"] = r.contacts;
    j["contacts_ended_by_exit"] = r.contacts_ended_by_exit;
    j["mean_rebound_deg"] = number_or_null(r.mean_rebound_deg);
    j["rebound_standard_error_deg"] = number_or_null(r.rebound_standard_error_deg);
    j["simulated_seconds"] = r.stats.simulated_s;
    j["wall_seconds"] = r.wall_seconds;
    j["timestep_s"] = r.stats.timestep_s;
    j["steps"] = r.stats.steps;
    j["grain_steps"] = r.stats.grain_steps;
    j["grain_steps_per_second"] = r.wall_seconds > 0 ? r.stats.grain_steps / r.wall_seconds : 0.0;
    j["insertion_redraws"] = r.stats.insertion_redraws;
    j["events"] = r.stats.events;
    j["grain_speed_m_s"] = r.grain_speed_m_s;
    j["insertion_rate_per_s"] = r.insertion_rate_per_s;
    j["focus_depth_mm"] = inflow::focus_depth_m(c.nozzle) / units::mm;
    j["carrier_gas_speed_m_s"] = r.carrier_gas_speed_m_s;
    j["mean_slip_ratio"] = number_or_null(r.mean_slip_ratio);
    j["coupling"] = {{"mass_loading", number_or_null(r.coupling.mass_loading)},
                     {"momentum_ratio", number_or_null(r.coupling.momentum_ratio)},
                     {"one_way_doubtful", r.coupling.mass_loading > one_way_coupling_limit ||
                                              r.coupling.momentum_ratio > one_way_coupling_limit}};
    j["results_revision"] = results_revision;
    j["work_plane"] = planes_json(r.stream.work_plane, c.observe.melt_pool_diameters_m);
    for (std::size_t k = 0; k < r.stream.collision_split.size() && k < r.stream.work_plane.size(); ++k) {
        const observe::CollisionSplit& split = r.stream.collision_split[k];
        nlohmann::ordered_json& plane = j["work_plane"][exact_number(r.stream.work_plane[k].z_m, units::mm)];
        plane["collided"] = measures_json(split.collided, c.observe.melt_pool_diameters_m);
        plane["never_collided"] = measures_json(split.never_collided, c.observe.melt_pool_diameters_m);
    }
    j["caustic"] = caustic_json(r.stream.caustic);
    j["steady_state"] = steady_state_json(r.stream.steady_state, c);
    if (r.collision_effect) {
        // With contacts minus without, paired over the same grains.
        const auto& e = *r.collision_effect;
        nlohmann::ordered_json effect;
        effect["work_plane"] = differences_json(e.work_plane, c.domain.standoffs_m, c.observe.melt_pool_diameters_m);
        effect["steady_state"] =
            differences_json(e.steady_state, c.domain.standoffs_m, c.observe.melt_pool_diameters_m);
        nlohmann::ordered_json without;
        without["work_plane"] = planes_json(e.without_contacts.work_plane, c.observe.melt_pool_diameters_m);
        without["caustic"] = caustic_json(e.without_contacts.caustic);
        without["steady_state"] = steady_state_json(e.without_contacts.steady_state, c);
        effect["without_contacts"] = without;
        j["collision_effect"] = effect;
    }
    if (!r.size_classes.empty()) j["size_classes"] = size_classes_json(r.size_classes, c);
    if (r.substrate) j["substrate"] = substrate_json(*r.substrate, c);
    if (r.camera) j["camera"] = camera_json(*r.camera);
    if (r.laser) j["laser"] = laser_json(*r.laser, r);
    j["case"] = case_to_json(c);
    return j;
}

void write_contacts_csv(std::ostream& out, const std::vector<observe::ContactRecord>& records, bool with_substrate) {
    // Every column with its unit (positions in m, as in inflow.csv and samples.csv).
    out << "grain_i,grain_j,onset_time_s,x_m,y_m,z_m,end_time_s,duration_s,rebound_i_deg,rebound_j_deg,"
           "vx_i_before_m_s,vy_i_before_m_s,vz_i_before_m_s,vx_j_before_m_s,vy_j_before_m_s,vz_j_before_m_s,"
           "vx_i_after_m_s,vy_i_after_m_s,vz_i_after_m_s,vx_j_after_m_s,vy_j_after_m_s,vz_j_after_m_s,"
           "max_overlap_m,steps,sliding,ended_by_exit"
        << (with_substrate ? ",wall_rebounded_count\n" : "\n");
    auto v3 = [](const Vec3& v) { return fmt::format("{},{},{}", v.x, v.y, v.z); };
    for (const auto& c : records) {
        out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", c.grain_i, c.grain_j, c.onset_time_s,
                           v3(c.point), c.end_time_s, c.duration_s(), c.rebound_i_deg(), c.rebound_j_deg(),
                           v3(c.velocity_before_i), v3(c.velocity_before_j), v3(c.velocity_after_i),
                           v3(c.velocity_after_j), c.max_overlap_m, c.steps, c.sliding ? 1 : 0,
                           c.ended_by_exit ? 1 : 0);
        out << (with_substrate ? fmt::format(",{}\n", c.rebounded_grains) : "\n");
    }
}

void write_camera_csv(std::ostream& out, const observe::CameraImage& image) {
    out << "x_mm,z_mm,optical_depth\n";
    const observe::CameraGrid& g = image.grid;
    for (std::int64_t k = 0; k < g.rows; ++k)
        for (std::int64_t i = 0; i < g.columns; ++i)
            out << fmt::format("{:.6g},{:.6g},{:.6g}\n", g.x_m(i) / units::mm, g.z_m(k) / units::mm, image.at(i, k));
}

void write_substrate_csv(std::ostream& out, const std::vector<observe::WallImpact>& impacts) {
    // Normal speeds towards the wall before and away from it after; tangential: along the wall.
    out << "grain,impact,onset_time_s,end_time_s,x_m,y_m,vn_in_m_s,vt_in_m_s,vn_out_m_s,vt_out_m_s,radius_m,"
           "max_overlap_m,steps,sliding,outcome\n";
    auto tangential = [](const Vec3& v) { return std::hypot(v.x, v.y); };
    for (const auto& w : impacts) {
        const char* outcome = w.outcome == observe::WallOutcome::caught   ? "caught"
                              : w.outcome == observe::WallOutcome::landed ? "landed"
                                                                          : "rebounded";
        out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", w.grain, w.impact, w.onset_time_s,
                           w.end_time_s, w.point.x, w.point.y, w.velocity_before.z, tangential(w.velocity_before),
                           -w.velocity_after.z, tangential(w.velocity_after), w.radius_m, w.max_overlap_m, w.steps,
                           w.sliding ? 1 : 0, outcome);
    }
}

void write_crossings_csv(std::ostream& out, const RunResult& r) {
    // With the laser, each crossing's temperature and melt fraction too (only
    // then: the columns of a run without it stay as they were).
    const observe::LaserReport* laser = r.laser ? &*r.laser : nullptr;
    out << "grain,standoff_m,time_s,x_m,y_m,vx_m_s,vy_m_s,vz_m_s,radius_m,mass_kg,contacts_before"
        << (laser ? ",temperature_k,melt_fraction\n" : "\n");
    const auto& planes = r.stream.crossings;
    const double density = r.case_.powder.density_kg_m3;
    for (std::size_t k = 0; k < planes.size(); ++k)
        for (const observe::Crossing& c : planes[k]) {
            const double radius = r.stream.radius_of(c.grain);
            out << fmt::format("{},{},{},{},{},{},{},{},{},{},{}", c.grain, r.case_.domain.standoffs_m[k], c.time_s,
                               c.position.x, c.position.y, c.velocity.x, c.velocity.y, c.velocity.z, radius,
                               sphere_mass_kg(density, radius), c.contacts_before);
            if (laser) {
                const auto g = static_cast<std::size_t>(c.grain);
                const bool known =
                    k < laser->crossing_temperature_k.size() && g < laser->crossing_temperature_k[k].size();
                out << fmt::format(",{},{}", known ? laser->crossing_temperature_k[k][g] : std::nan(""),
                                   known ? laser->crossing_melt_fraction[k][g] : std::nan(""));
            }
            out << "\n";
        }
}

void write_profiles_csv(std::ostream& out, const RunResult& r) {
    out << "standoff_m,r_inner_m,r_outer_m,flux_kg_m2_s,grains\n";
    for (const observe::PlaneReport& p : r.stream.work_plane)
        for (const observe::RadialBin& b : p.measures.profile)
            out << fmt::format("{},{},{},{},{}\n", p.z_m, b.r_inner_m, b.r_outer_m, b.flux_kg_m2_s, b.grains);
}

namespace {
// A cell for a message: control characters (a NUL, say) as \xNN.
std::string printable(const std::string& cell) {
    std::string out;
    for (unsigned char ch : cell.substr(0, 60))
        out += (ch < 0x20 || ch == 0x7f) ? fmt::format("\\x{:02x}", ch) : std::string(1, static_cast<char>(ch));
    return cell.size() > 60 ? out + "..." : out;
}

// Where and how a listed grain enters: at a time after the start, inside the
// domain, at a speed a grain can have. (A negative time or a position 1e23 m
// away broke the engines' step grid and cells.)
void check_entry(const inflow::InflowGrain& g, const model::Case& c, const std::filesystem::path& path,
                 std::size_t line) {
    constexpr double max_speed_m_s = 1000.0;
    if (!(g.time_s >= 0.0))
        throw CaseError(fmt::format("{}:{}: invalid time_s {} (allowed: >= 0, seconds after the start)", path.string(),
                                    line, short_number(g.time_s)));
    const engines::DomainBox box = engines::domain_box_of(c);
    if (!box.contains(g.position))
        throw CaseError(
            fmt::format("{}:{}: position ({}, {}, {}) m is outside the domain (allowed: |x|, |y| <= {} m "
                        "and {} <= z <= {} m, domain.half_width_mm and domain.depth_mm)",
                        path.string(), line, short_number(g.position.x), short_number(g.position.y),
                        short_number(g.position.z), short_number(box.half_width_m), short_number(box.top_m),
                        short_number(box.bottom_m)));
    const double speed = std::hypot(g.velocity.x, g.velocity.y, g.velocity.z);  // 1e300 m/s, not inf
    if (!(speed <= max_speed_m_s))
        throw CaseError(fmt::format("{}:{}: speed {} m/s (allowed: at most {} m/s; DED grains fly at 1-100 m/s)",
                                    path.string(), line, short_number(speed), max_speed_m_s));
}

constexpr const char* inflow_header = "grain,time_s,outlet,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,radius_m\n";

void write_inflow_row(std::ostream& out, const inflow::InflowGrain& g) {
    out << fmt::format("{},{},{},{},{},{},{},{},{},{}\n", g.id, g.time_s, g.outlet, g.position.x, g.position.y,
                       g.position.z, g.velocity.x, g.velocity.y, g.velocity.z, g.radius_m);
}
}  // namespace

void write_inflow_csv(std::ostream& out, const model::Case& c) {
    out << inflow_header;
    inflow::InflowSource source(c);
    while (auto g = source.next()) write_inflow_row(out, *g);
}

void write_inflow_csv(std::ostream& out, const std::vector<inflow::InflowGrain>& grains) {
    out << inflow_header;
    for (const auto& g : grains) write_inflow_row(out, g);
}

std::vector<inflow::InflowGrain> read_inflow_csv(const std::filesystem::path& path, const model::Case& c,
                                                 std::vector<std::string>* origins) {
    const double case_radius_m = c.powder.radius_m;
    const model::SizeDistribution sizes = model::SizeDistribution::of(c.powder);
    const int outlets = inflow::outlet_count(c.nozzle);
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!ec && std::filesystem::is_directory(status))
        throw CaseError(
            fmt::format("cannot read inflow file {}: it is a directory (allowed: a regular file)", path.string()));
    if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
        throw CaseError(fmt::format(
            "cannot read inflow file {}: not a regular file (a FIFO, device or socket; allowed: a regular file)",
            path.string()));
    std::ifstream f(path);
    if (!f) throw CaseError(fmt::format("cannot read inflow file {}: no such file", path.string()));
    const std::vector<std::string> columns = {"grain", "time_s", "outlet", "x_m",    "y_m",
                                              "z_m",   "vx_m_s", "vy_m_s", "vz_m_s", "radius_m"};
    std::string line;
    std::getline(f, line);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::string expected;
    for (const auto& c : columns) expected += (expected.empty() ? "" : ",") + c;
    if (line != expected) throw CaseError(fmt::format("{}:1: the header must be {}", path.string(), expected));
    std::vector<inflow::InflowGrain> grains;
    for (std::size_t number = 2; std::getline(f, line); ++number) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        std::stringstream row(line);
        std::string cell;
        double v[10];
        for (std::size_t k = 0; k < columns.size(); ++k) {
            if (!std::getline(row, cell, ','))
                throw CaseError(fmt::format("{}:{}: missing column {}", path.string(), number, columns[k]));
            char* end = nullptr;
            v[k] = std::strtod(cell.c_str(), &end);
            // The whole cell must be the number: "9\0999" is not 9.
            if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v[k]))
                throw CaseError(fmt::format("{}:{}: invalid {} '{}' (allowed: a finite number)", path.string(), number,
                                            columns[k], printable(cell)));
        }
        if (std::getline(row, cell, ',') || line.back() == ',')  // (a last, empty cell leaves no field to read)
            throw CaseError(fmt::format("{}:{}: more than the header's {} columns (allowed: exactly {})", path.string(),
                                        number, columns.size(), columns.size()));
        // grain and outlet are whole numbers in range (checked before any cast)
        if (!(v[0] >= 0 && v[0] < 9.0e15 && v[0] == std::floor(v[0])))
            throw CaseError(fmt::format("{}:{}: invalid grain {} (allowed: a whole number 0, 1, 2, ...)", path.string(),
                                        number, short_number(v[0])));
        if (!(v[2] >= 0 && v[2] < outlets && v[2] == std::floor(v[2])))
            throw CaseError(fmt::format("{}:{}: invalid outlet {} (allowed: a whole number from 0 to {}, {})",
                                        path.string(), number, short_number(v[2]), outlets - 1,
                                        c.nozzle.kind == model::NozzleKind::annular
                                            ? std::string("0 for an annular nozzle's gap")
                                            : fmt::format("nozzle.outlets = {}", outlets)));
        inflow::InflowGrain g;
        g.id = static_cast<std::int64_t>(v[0]);
        g.time_s = v[1];
        g.outlet = static_cast<int>(v[2]);
        g.position = {v[3], v[4], v[5]};
        g.velocity = {v[6], v[7], v[8]};
        g.radius_m = v[9];
        if (g.id != static_cast<std::int64_t>(grains.size()))
            throw CaseError(
                fmt::format("{}:{}: grain {} out of order (allowed: grains numbered 0, 1, 2, ... in "
                            "order of entry)",
                            path.string(), number, cell.empty() ? 0 : g.id));
        check_entry(g, c, path, number);
        if (!grains.empty() && g.time_s < grains.back().time_s)
            throw CaseError(fmt::format("{}:{}: time_s {} is before the previous grain's (allowed: non-decreasing)",
                                        path.string(), number, g.time_s));
        if (!(g.radius_m > 0))
            throw CaseError(
                fmt::format("{}:{}: invalid radius_m {} (allowed: > 0)", path.string(), number, g.radius_m));
        if (!sizes.is_mono()) {
            if (g.radius_m < sizes.min_radius_m() * (1 - 1e-9) || g.radius_m > sizes.max_radius_m() * (1 + 1e-9))
                throw CaseError(fmt::format(
                    "{}:{}: radius_m {} is outside the powder's size range (allowed: {} to {} m, the case's "
                    "powder.size_distribution = \"{}\")",
                    path.string(), number, short_number(g.radius_m), short_number(sizes.min_radius_m()),
                    short_number(sizes.max_radius_m()), model::to_string(c.powder.size_distribution)));
        } else if (std::abs(g.radius_m - case_radius_m) > 1e-9 * case_radius_m)
            throw CaseError(
                fmt::format("{}:{}: radius_m {} differs from the case's powder.radius_um = {} (allowed: "
                            "the case's radius, {} m, for a mono powder; set powder.radius_um, or "
                            "powder.size_distribution for mixed sizes)",
                            path.string(), number, short_number(g.radius_m), short_number(case_radius_m / units::um),
                            short_number(case_radius_m)));
        grains.push_back(g);
        if (origins) origins->push_back(fmt::format("{}:{}", path.string(), number));
    }
    if (grains.empty()) throw CaseError(fmt::format("{}: no grains", path.string()));
    return grains;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
    // A temporary name of this writer's own: two threads or processes writing
    // one file (a sweep point, results.csv) must not rename each other's.
    static std::atomic<std::uint64_t> counter{0};
    const std::filesystem::path tmp = fmt::format("{}.partial.{}.{}", path.string(), getpid(), counter.fetch_add(1));
    try {
        // POSIX calls, so that a failure says why (a full disk: "No space left on device").
        const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd < 0) throw std::runtime_error(fmt::format("cannot write {}: {}", tmp.string(), std::strerror(errno)));
        std::size_t done = 0;
        int error = 0;
        while (done < text.size()) {
            const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                error = n < 0 ? errno : EIO;
                break;
            }
            done += static_cast<std::size_t>(n);
        }
        if (::close(fd) != 0 && error == 0) error = errno;  // NFS reports a full disk at close
        if (error != 0)
            throw std::runtime_error(fmt::format("failed writing {}: {}", tmp.string(), std::strerror(error)));
        std::filesystem::rename(tmp, path);
    } catch (...) {
        std::error_code ignored;  // leave no half-written file behind
        std::filesystem::remove(tmp, ignored);
        throw;
    }
}

void prepare_output_directory(const std::filesystem::path& dir, std::string_view option) {
    if (dir.empty()) throw CaseError(fmt::format("invalid value for {}: \"\" (allowed: a directory path)", option));
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw CaseError(fmt::format("cannot write into {} {}: {}", option, dir.string(), ec.message()));
    const std::filesystem::path probe = dir / fmt::format(".dedstream-write-test.{}", getpid());
    {
        std::ofstream f(probe);
        if (!f || !(f << "x") || !f.flush())
            throw CaseError(fmt::format("cannot write into {} {}: {}", option, dir.string(), std::strerror(errno)));
    }
    std::filesystem::remove(probe, ec);
}

namespace {
// Markdown's punctuation escaped, so that a text reads as written (<r^2>, a_b).
std::string md_text(std::string_view text) {
    std::string out;
    for (char ch : text) {
        if (std::string_view("\\`*_[]<>|#{}").find(ch) != std::string_view::npos) out += '\\';
        out += ch;
    }
    return out;
}
}  // namespace

std::string measures_markdown() {
    std::string out = fmt::format(
        "# Work-plane measures\n\n"
        "<!-- Generated by `dedstream measures --markdown` from the library's table of measures "
        "(src/dedstream/observe/work_plane.cpp, plane_measures); do not edit: scripts/update-key-reference.sh "
        "regenerates it. -->\n\n"
        "What summary.json gives at every stand-off plane (`work_plane.\"s\"`, the steady state's and each size "
        "class's too), each mass-weighted, with its standard error under `standard_error` by the same name. "
        "A measure that does not exist at a plane (no grain crosses it) is `null`, and the plane's "
        "`null_reason` says why. Beside the measures: `gauss_fit_r2`, the Gaussian fit's coefficient of "
        "determination over the profile bins it used, and `peak_flux_from`, `\"gaussian_fit\"` or, where "
        "`gauss_fit_r2` is below {} (a ring or a spike, not a Gaussian spot), `\"largest_bin\"`: the peak flux is "
        "then the largest profile bin's. With a work piece at the plane's stand-off, a plane's crossings are the "
        "grains' first landings on it (where each first touched the wall, at the velocity it came with); a plane "
        "behind the work piece has none.\n\n"
        "| name | unit | meaning |\n|---|---|---|\n",
        observe::poor_fit_r2);
    std::string_view last;
    for (const observe::MeasureInfo& m : observe::plane_measures) {
        if (m.component > 0 && m.name == last) continue;  // the list's other components: one row
        last = m.name;
        // A list's row: "the mass-weighted mean crossing point, [x, y]".
        const std::string meaning = m.component < 0
                                        ? std::string(m.description)
                                        : fmt::format("{}, [x, y]", m.description.substr(0, m.description.rfind(", ")));
        out += fmt::format("| `{}` | {} | {} |\n", m.name, m.unit.empty() ? "1" : m.unit, md_text(meaning));
    }
    out += fmt::format(
        "| `{}` | 1 | `{{\"D\": eta}}` per melt-pool diameter D in mm (observe.melt\\_pool\\_diameters\\_mm): {} |\n",
        observe::catchment_name, md_text(observe::catchment_description));
    return out;
}

nlohmann::ordered_json measures_json() {
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    for (const observe::MeasureInfo& m : observe::plane_measures) {
        nlohmann::ordered_json j;
        j["name"] = std::string(m.name);
        if (m.component >= 0) j["component"] = m.component;
        j["unit"] = std::string(m.unit);
        j["description"] = std::string(m.description);
        all.push_back(j);
    }
    all.push_back({{"name", std::string(observe::catchment_name)},
                   {"unit", ""},
                   {"per", "melt-pool diameter in mm"},
                   {"description", std::string(observe::catchment_description)}});
    return all;
}

}  // namespace dedstream::io
