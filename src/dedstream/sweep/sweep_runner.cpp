#include "dedstream/sweep/sweep_runner.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/input_error.hpp"
#include "dedstream/core/parallel.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/io/results.hpp"
#include "dedstream/observe/work_plane.hpp"
#include "dedstream/simulation.hpp"
#include "dedstream/sweep/point_store.hpp"

namespace dedstream::sweep {

namespace {

nlohmann::ordered_json point_record(const SweepPoint& p, const RunResult& r) {
    nlohmann::ordered_json j;
    nlohmann::ordered_json values = nlohmann::ordered_json::object();
    for (const auto& [k, v] : p.values) values[k] = v;
    j["point"] = values;
    j["results_revision"] = results_revision;
    j["case_toml"] = p.case_toml;
    j["summary"] = io::summary_json(r);
    return j;
}

int thread_count(int requested) {
    if (requested > 0) return requested;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw > 0 ? static_cast<int>(hw) : 1;
}

// Which sweep DIR/results.csv belongs to: the results revision and the ids of
// its rows, written just before it.
std::string manifest_of(const std::vector<SweepPoint>& points) {
    std::string m = fmt::format("results_revision {}\n", results_revision);
    for (const auto& p : points) m += p.id + "\n";
    return m;
}

std::string slurp(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

// A table from another sweep (or older code) must not outlive this sweep's
// start: interrupted, the directory would hold a complete-looking table of
// something else.
void remove_foreign_table(const std::vector<SweepPoint>& points, const std::filesystem::path& dir) {
    if (!std::filesystem::exists(dir / "results.csv")) return;
    if (slurp(dir / "results.manifest") == manifest_of(points)) return;
    std::filesystem::remove(dir / "results.csv");
    std::filesystem::remove(dir / "results.manifest");
}

// The work shared by this process's threads: points not yet tried, and
// points another worker holds (retried until they are stored).
class WorkList {
public:
    explicit WorkList(std::vector<std::size_t> todo) : fresh_(todo.begin(), todo.end()) {}
    // The next point to try; none when every point is settled.
    std::optional<std::size_t> next(bool& retrying) {
        std::lock_guard<std::mutex> lock(m_);
        retrying = fresh_.empty();
        auto& from = fresh_.empty() ? held_ : fresh_;
        if (from.empty()) return std::nullopt;
        const std::size_t i = from.front();
        from.pop_front();
        return i;
    }
    void held_elsewhere(std::size_t i) {
        std::lock_guard<std::mutex> lock(m_);
        held_.push_back(i);
    }

private:
    std::mutex m_;
    std::deque<std::size_t> fresh_, held_;
};

}  // namespace

std::optional<nlohmann::json> load_point(const std::filesystem::path& dir, const SweepPoint& point) {
    return PointStore(dir).load(point);
}

void prepare_sweep_directory(const std::vector<SweepPoint>& points, const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir / "points");
    remove_foreign_table(points, dir);
    PointStore(dir).remove_abandoned_temporaries();
}

PointResult run_point(PointStore& store, const SweepPoint& p, const SweepOptions& options) {
    const PointStore::Claim claim = store.claim(p);
    if (claim == PointStore::Claim::done) return PointResult::done_elsewhere;
    if (claim == PointStore::Claim::busy) return PointResult::busy;
    try {
        RunOptions o;
        o.keep_contacts = false;
        store.store(p, point_record(p, run_case(p.case_, o)));
        if (options.after_point) options.after_point(p);
        return PointResult::computed;
    } catch (const InputError& e) {  // found while running (a grain outside a field): which point it was
        store.release(p);
        throw InputError(fmt::format("sweep point ({}): {}", point_label(p), e.what()));
    } catch (...) {
        store.release(p);
        throw;
    }
}

bool all_stored(const std::vector<SweepPoint>& points, const std::filesystem::path& dir) {
    const PointStore store(dir);
    return std::all_of(points.begin(), points.end(), [&](const SweepPoint& p) { return store.load(p).has_value(); });
}

SweepOutcome run_sweep(const std::vector<SweepPoint>& points, const std::filesystem::path& dir,
                       const SweepOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    prepare_sweep_directory(points, dir);
    PointStore store(dir);
    SweepOutcome out;
    out.total = static_cast<std::int64_t>(points.size());

    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (store.load(points[i]))
            ++out.reused;
        else
            todo.push_back(i);
    }

    // A shard tries its own points first and leaves points others hold to them.
    const bool shard = options.shard.has_value();
    WorkList work(shard ? shard_order(*options.shard, todo) : todo);
    std::atomic<std::int64_t> finished{0}, by_others{0}, left_to_others{0};
    std::mutex error_mutex;
    std::exception_ptr error;
    auto failed = [&] {
        std::lock_guard<std::mutex> lock(error_mutex);
        return static_cast<bool>(error);
    };
    const int n = std::min<int>(thread_count(options.threads), static_cast<int>(std::max<std::size_t>(todo.size(), 1)));
    auto worker = [&] {
        if (n > 1) set_parallel_threads(1);  // the points already share the cores: a run's own loops stay on its thread
        bool retrying = false;
        while (!(options.stop && options.stop->load()) && !failed()) {
            const std::optional<std::size_t> k = work.next(retrying);
            if (!k) return;
            try {
                switch (run_point(store, points[*k], options)) {
                    case PointResult::computed: ++finished; break;
                    case PointResult::done_elsewhere: ++by_others; break;
                    case PointResult::busy:  // another process runs it: look again later (a shard: never)
                        if (shard) {
                            ++left_to_others;
                            break;
                        }
                        work.held_elsewhere(*k);
                        if (retrying) std::this_thread::sleep_for(std::chrono::milliseconds(200));
                        break;
                }
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (!error) error = std::current_exception();
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < n; ++t) pool.emplace_back(worker);
    // The main thread reports progress until the workers are done.
    auto settled = [&] { return finished.load() + by_others.load() + out.reused; };
    while (settled() + left_to_others.load() < out.total && !(options.stop && options.stop->load()) && !failed()) {
        if (options.progress) options.progress(settled(), out.total);
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    out.computed = finished.load();
    out.by_others = by_others.load();
    out.interrupted = settled() + left_to_others.load() < out.total;
    if (options.progress) options.progress(settled(), out.total);
    // Points left to others may have been stored meanwhile: the shard storing the last one writes the table.
    if (!out.interrupted) {
        for (const auto& p : points) out.pending += store.load(p) ? 0 : 1;
        if (out.pending == 0) write_results_csv(points, dir);
    }
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

namespace {

// The spot's columns of results.csv, per stand-off: every work-plane measure of
// the library's table and its standard error ("d86_mm@13", "d86_mm_se@13"; the
// centroid as centroid_x_mm and centroid_y_mm), each catchment ("eta_1mm@13"),
// the camera's width and the laser's measures, then the caustic's waist (last:
// never empty where a caustic is measured). A value the summary does not hold (null, or a point
// stored by an older version) is an empty cell.
struct SpotColumn {
    std::string header;
    std::function<const nlohmann::json*(const nlohmann::json& summary)> find;
};

const nlohmann::json* at_path(const nlohmann::json& j, const std::vector<std::string>& path, int component = -1) {
    const nlohmann::json* x = &j;
    for (const std::string& p : path) {
        if (!x->is_object() || !x->contains(p)) return nullptr;
        x = &x->at(p);
    }
    if (component >= 0) {
        if (!x->is_array() || x->size() <= static_cast<std::size_t>(component)) return nullptr;
        x = &x->at(static_cast<std::size_t>(component));
    }
    return x;
}

std::vector<SpotColumn> spot_columns(const std::vector<std::string>& standoffs, const std::vector<double>& pools_m) {
    std::vector<SpotColumn> out;
    for (const std::string& s : standoffs) {
        for (const observe::MeasureInfo& m : observe::plane_measures) {
            // A list's components by name: centroid_mm -> centroid_x_mm, centroid_y_mm.
            const std::string_view stem = m.name.substr(0, m.name.rfind('_')), unit = m.name.substr(m.name.rfind('_'));
            const std::string name = m.component < 0 ? std::string(m.name)
                                                     : fmt::format("{}_{}{}", stem, m.component == 0 ? "x" : "y", unit);
            const std::string key(m.name);
            const int component = m.component;
            out.push_back({fmt::format("{}@{}", name, s), [=](const nlohmann::json& j) {
                               return at_path(j, {"work_plane", s, key}, component);
                           }});
            out.push_back({fmt::format("{}_se@{}", name, s), [=](const nlohmann::json& j) {
                               return at_path(j, {"work_plane", s, "standard_error", key}, component);
                           }});
        }
        for (double d : pools_m) {
            const std::string pool = io::exact_number(d, units::mm);
            out.push_back({fmt::format("eta_{}mm@{}", pool, s), [=](const nlohmann::json& j) {
                               return at_path(j, {"work_plane", s, "catchment", pool});
                           }});
            out.push_back({fmt::format("eta_{}mm_se@{}", pool, s), [=](const nlohmann::json& j) {
                               return at_path(j, {"work_plane", s, "standard_error", "catchment", pool});
                           }});
        }
    }
    // The camera's width and the laser's measures per stand-off (empty cells for runs without them).
    for (const std::string& s : standoffs) {
        out.push_back({fmt::format("camera_width14_mm@{}", s), [=](const nlohmann::json& j) {
                           return at_path(j, {"camera", "width14_mm", s});
                       }});
        out.push_back({fmt::format("camera_width14_mm_se@{}", s), [=](const nlohmann::json& j) {
                           return at_path(j, {"camera", "width14_standard_error_mm", s});
                       }});
        // Each laser measure, then its jackknife standard error ("laser_attenuation_se@13").
        const std::pair<const char*, const char*> laser_measures[] = {{"attenuation", "attenuation_standard_error"},
                                                                      {"power_at_plane_w",
                                                                       "power_at_plane_standard_error_w"},
                                                                      {"melted_mass_fraction",
                                                                       "melted_mass_fraction_standard_error"}};
        for (const auto& [key, error_key] : laser_measures) {
            const std::string k(key), e(error_key);
            out.push_back({fmt::format("laser_{}@{}", k, s), [=](const nlohmann::json& j) {
                               return at_path(j, {"laser", k, s});
                           }});
            out.push_back({fmt::format("laser_{}_se@{}", k, s), [=](const nlohmann::json& j) {
                               return at_path(j, {"laser", e, s});
                           }});
        }
        for (const char* p : {"p50", "p90"}) {
            const std::string q(p);
            out.push_back({fmt::format("laser_temperature_{}_k@{}", q, s), [=](const nlohmann::json& j) {
                               return at_path(j, {"laser", "grain_temperature_k", s, q});
                           }});
            out.push_back({fmt::format("laser_temperature_{}_k_se@{}", q, s), [=](const nlohmann::json& j) {
                               return at_path(j, {"laser", "grain_temperature_standard_error_k", s, q});
                           }});
        }
    }
    out.push_back({"laser_energy_balance", [](const nlohmann::json& j) {
                       return at_path(j, {"laser", "energy_balance"});
                   }});
    for (const char* waist : {"waist_z_mm", "waist_z_standard_error_mm", "waist_d86_mm", "waist_d86_standard_error_mm"})
        out.push_back({waist, [waist](const nlohmann::json& j) { return at_path(j, {"caustic", waist}); }});
    return out;
}

std::string cell(const nlohmann::json* x) {
    if (!x || x->is_null()) return "";
    if (x->is_number()) return fmt::format("{}", x->get<double>());
    return x->dump();
}

}  // namespace

void write_results_csv(const std::vector<SweepPoint>& points, const std::filesystem::path& dir) {
    if (points.empty()) return;
    const std::vector<double>& standoffs = points.front().case_.domain.standoffs_m;
    for (const auto& p : points)
        if (p.case_.domain.standoffs_m != standoffs)
            throw std::runtime_error("all points of a sweep must share domain.standoffs_mm to fill one table");
    std::vector<std::string> names;
    for (double s : standoffs) names.push_back(io::exact_number(s, units::mm));  // as summary.json names them

    std::ostringstream csv;
    for (const auto& [k, v] : points.front().values) csv << k << ",";
    csv << "grains,seed,seed_hex,contacts,mean_rebound_deg";
    for (const auto& s : names) csv << ",fraction_" << s << "mm";
    for (const auto& s : names) csv << ",stderr_" << s << "mm";
    // Melt pools and stand-offs of the first point name the spot's columns; a point without them leaves its cells empty.
    const std::vector<SpotColumn> spot = spot_columns(names, points.front().case_.observe.melt_pool_diameters_m);
    for (const SpotColumn& c : spot) csv << "," << c.header;
    csv << "\n";
    const PointStore store(dir);
    for (const auto& p : points) {
        const auto j = store.load(p);
        if (!j) throw std::runtime_error("point " + p.id + " is missing from " + dir.string());
        const auto& s = j->at("summary");
        for (const auto& [k, v] : p.values) csv << v << ",";
        const auto seed = s.at("seed").get<std::uint64_t>();
        csv << s.at("grains").get<std::int64_t>() << "," << seed << "," << io::seed_hex(seed) << ","
            << s.at("contacts").get<std::int64_t>() << ",";
        if (!s.at("mean_rebound_deg").is_null()) csv << fmt::format("{}", s.at("mean_rebound_deg").get<double>());
        for (const auto& n : names) csv << "," << fmt::format("{}", s.at("collided_fraction").at(n).get<double>());
        for (const auto& n : names) csv << "," << fmt::format("{}", s.at("standard_error").at(n).get<double>());
        for (const SpotColumn& c : spot) csv << "," << cell(c.find(s));
        csv << "\n";
    }
    io::write_file_atomically(dir / "results.manifest", manifest_of(points));
    io::write_file_atomically(dir / "results.csv", csv.str());
}

}  // namespace dedstream::sweep
