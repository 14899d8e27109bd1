#include "dedstream/io/results.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "dedstream/core/constants.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/io/case_file.hpp"

namespace dedstream::io {

namespace {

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

nlohmann::ordered_json number_or_null(double x) {
    return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json case_to_json(const model::Case& c) {
    return toml_to_json(toml::parse(case_to_toml(c)));
}

nlohmann::ordered_json summary_json(const RunResult& r) {
    const model::Case& c = r.case_;
    nlohmann::ordered_json j;
    j["grains"] = c.powder.grains;
    j["seed"] = c.run.seed;
    j["engine"] = r.engine;
    j["insertion"] = model::to_string(c.process.insertion);
    j["timestep_factor"] = c.run.timestep_factor;
    nlohmann::ordered_json fraction = nlohmann::ordered_json::object();
    nlohmann::ordered_json collided = nlohmann::ordered_json::object();
    nlohmann::ordered_json error = nlohmann::ordered_json::object();
    for (const auto& s : r.standoffs) {
        const std::string key = short_number(s.standoff_m / units::mm);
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
    j["case"] = case_to_json(c);
    return j;
}

void write_contacts_csv(std::ostream& out, const std::vector<observe::ContactRecord>& records) {
    out << "grain_i,grain_j,onset_time_s,x_m,y_m,z_m,end_time_s,duration_s,rebound_i_deg,rebound_j_deg,"
           "vx_i_before,vy_i_before,vz_i_before,vx_j_before,vy_j_before,vz_j_before,"
           "vx_i_after,vy_i_after,vz_i_after,vx_j_after,vy_j_after,vz_j_after,"
           "max_overlap_m,steps,sliding,ended_by_exit\n";
    auto v3 = [](const Vec3& v) { return fmt::format("{},{},{}", v.x, v.y, v.z); };
    for (const auto& c : records)
        out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", c.grain_i, c.grain_j,
                           c.onset_time_s, v3(c.point), c.end_time_s, c.duration_s(), c.rebound_i_deg(),
                           c.rebound_j_deg(), v3(c.velocity_before_i), v3(c.velocity_before_j),
                           v3(c.velocity_after_i), v3(c.velocity_after_j), c.max_overlap_m, c.steps,
                           c.sliding ? 1 : 0, c.ended_by_exit ? 1 : 0);
}

void write_inflow_csv(std::ostream& out, const model::Case& c) {
    out << "grain,time_s,outlet,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,radius_m\n";
    inflow::InflowSource source(c);
    while (auto g = source.next())
        out << fmt::format("{},{},{},{},{},{},{},{},{},{}\n", g->id, g->time_s, g->outlet, g->position.x,
                           g->position.y, g->position.z, g->velocity.x, g->velocity.y, g->velocity.z, g->radius_m);
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
    const std::filesystem::path tmp = path.string() + ".partial";
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) throw std::runtime_error("cannot write " + tmp.string());
        f << text;
        f.flush();
        if (!f) throw std::runtime_error("failed writing " + tmp.string());
    }
    std::filesystem::rename(tmp, path);
}

void write_run_directory(const std::filesystem::path& dir, const RunResult& r, bool with_inflow) {
    std::filesystem::create_directories(dir);
    std::filesystem::remove(dir / "summary.json");  // the marker of a complete directory goes last
    write_file_atomically(dir / "case.toml", case_to_toml(r.case_));
    std::ostringstream contacts;
    write_contacts_csv(contacts, r.contact_log);
    write_file_atomically(dir / "contacts.csv", contacts.str());
    if (with_inflow) {
        std::ostringstream inflow;
        write_inflow_csv(inflow, r.case_);
        write_file_atomically(dir / "inflow.csv", inflow.str());
    }
    write_file_atomically(dir / "summary.json", summary_json(r).dump(2) + "\n");
}

}  // namespace dedstream::io
