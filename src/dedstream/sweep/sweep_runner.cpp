#include "dedstream/sweep/sweep_runner.hpp"

#include <chrono>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "dedstream/core/constants.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/io/results.hpp"
#include "dedstream/simulation.hpp"

namespace dedstream::sweep {

namespace {

std::filesystem::path point_path(const std::filesystem::path& dir, const SweepPoint& p) {
    return dir / "points" / (p.id + ".json");
}

void store_point(const std::filesystem::path& dir, const SweepPoint& p, const RunResult& r) {
    nlohmann::ordered_json j;
    nlohmann::ordered_json values = nlohmann::ordered_json::object();
    for (const auto& [k, v] : p.values) values[k] = v;
    j["point"] = values;
    j["results_revision"] = results_revision;
    j["case_toml"] = p.case_toml;
    j["summary"] = io::summary_json(r);
    io::write_file_atomically(point_path(dir, p), j.dump(1) + "\n");
}

int thread_count(int requested) {
    if (requested > 0) return requested;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw > 0 ? static_cast<int>(hw) : 1;
}

}  // namespace

std::optional<nlohmann::json> load_point(const std::filesystem::path& dir, const SweepPoint& point) {
    std::ifstream f(point_path(dir, point));
    if (!f) return std::nullopt;
    try {
        nlohmann::json j = nlohmann::json::parse(f);
        if (j.at("case_toml").get<std::string>() != point.case_toml) return std::nullopt;
        if (j.value("results_revision", 0) != results_revision) return std::nullopt;  // computed by older code
        j.at("summary").at("collided_fraction");
        return j;
    } catch (const std::exception&) {
        return std::nullopt;  // unreadable or foreign: run the point again
    }
}

SweepOutcome run_sweep(const std::vector<SweepPoint>& points, const std::filesystem::path& dir,
                       const SweepOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    std::filesystem::create_directories(dir / "points");
    SweepOutcome out;
    out.total = static_cast<std::int64_t>(points.size());

    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (load_point(dir, points[i]))
            ++out.reused;
        else
            todo.push_back(i);
    }

    std::atomic<std::size_t> next{0};
    std::atomic<std::int64_t> finished{0};
    std::mutex error_mutex;
    std::exception_ptr error;
    auto worker = [&] {
        while (true) {
            if (options.stop && options.stop->load()) return;
            {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (error) return;
            }
            const std::size_t k = next.fetch_add(1);
            if (k >= todo.size()) return;
            const SweepPoint& p = points[todo[k]];
            try {
                RunOptions o;
                o.keep_contacts = false;
                const RunResult r = run_case(p.case_, o);
                store_point(dir, p, r);
                if (options.after_point) options.after_point(p);
                ++finished;
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (!error) error = std::current_exception();
            }
        }
    };
    const int n = std::min<int>(thread_count(options.threads), static_cast<int>(std::max<std::size_t>(todo.size(), 1)));
    std::vector<std::thread> pool;
    for (int t = 0; t < n; ++t) pool.emplace_back(worker);
    // The main thread reports progress until the workers are done.
    while (finished.load() + out.reused < out.total) {
        if (options.progress) options.progress(finished.load() + out.reused, out.total);
        bool all_stopped = next.load() >= todo.size() || (options.stop && options.stop->load());
        {
            std::lock_guard<std::mutex> lock(error_mutex);
            all_stopped = all_stopped || error;
        }
        if (all_stopped) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    out.computed = finished.load();
    out.interrupted = out.computed + out.reused < out.total;
    if (options.progress) options.progress(out.computed + out.reused, out.total);
    if (!out.interrupted) write_results_csv(points, dir);
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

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
    csv << "grains,seed,contacts,mean_rebound_deg";
    for (const auto& s : names) csv << ",fraction_" << s << "mm";
    for (const auto& s : names) csv << ",stderr_" << s << "mm";
    csv << "\n";
    for (const auto& p : points) {
        const auto j = load_point(dir, p);
        if (!j) throw std::runtime_error("point " + p.id + " is missing from " + dir.string());
        const auto& s = j->at("summary");
        for (const auto& [k, v] : p.values) csv << v << ",";
        csv << s.at("grains").get<std::int64_t>() << "," << s.at("seed").get<std::uint64_t>() << ","
            << s.at("contacts").get<std::int64_t>() << ",";
        if (!s.at("mean_rebound_deg").is_null()) csv << fmt::format("{}", s.at("mean_rebound_deg").get<double>());
        for (const auto& n : names) csv << "," << fmt::format("{}", s.at("collided_fraction").at(n).get<double>());
        for (const auto& n : names) csv << "," << fmt::format("{}", s.at("standard_error").at(n).get<double>());
        csv << "\n";
    }
    io::write_file_atomically(dir / "results.csv", csv.str());
}

}  // namespace dedstream::sweep
