#include "dedstream/slabs.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "dedstream/core/input_error.hpp"
#include "dedstream/core/parallel.hpp"
#include "dedstream/core/sphere.hpp"
#include "dedstream/inflow/entry_times.hpp"
#include "dedstream/inflow/grain_supply.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/inflow/speed.hpp"
#include "dedstream/inflow/steady_state.hpp"
#include "dedstream/model/size_distribution.hpp"
#include "dedstream/motion/flight_law.hpp"
#include "dedstream/observe/measurements.hpp"
#include "dedstream/observe/trajectories.hpp"

namespace dedstream {

std::int64_t SlabPlan::measured() const {
    std::int64_t n = 0;
    for (const Slab& s : slabs) n += s.measured();
    return n;
}

std::int64_t SlabPlan::simulated() const {
    std::int64_t n = 0;
    for (const Slab& s : slabs) n += s.simulated();
    return n;
}

SlabPlan plan_slabs(const model::Case& c) {
    SlabPlan p;
    p.grains = c.powder.grains;
    p.flight_time_s = inflow::steady_state_flight_time_s(c);
    if (p.grains <= 0 || c.run.slab_grains <= 0) return p;
    // Every entry time, as the serial run's inflow draws them (8 bytes a grain).
    std::vector<double> t(static_cast<std::size_t>(p.grains));
    inflow::EntryTimes entries(c, inflow::insertion_rate_per_s(c.powder, c.process));
    for (double& ti : t) {
        ti = entries.time_s();
        entries.next();
    }
    const inflow::SteadyWindow window = inflow::steady_state_window(p.flight_time_s, t.front(), t.back());
    p.window_begin_s = window.begin_s;
    p.window_end_s = window.end_s;
    if (window.empty()) return p;
    // The window's grains (entry times ascend): [first t >= begin, first t > end).
    auto index = [&](auto it) { return static_cast<std::int64_t>(it - t.begin()); };
    const std::int64_t first = index(std::lower_bound(t.begin(), t.end(), window.begin_s));
    const std::int64_t last = index(std::upper_bound(t.begin(), t.end(), window.end_s));
    for (std::int64_t a = first; a < last; a += c.run.slab_grains) {
        Slab s;
        s.first = a;
        s.last = std::min(last, a + c.run.slab_grains);
        // Lead-in: every grain entered up to T_f before the slab's first; lead-out: up to T_f after its last.
        const double from = t[static_cast<std::size_t>(s.first)] - p.flight_time_s;
        const double to = t[static_cast<std::size_t>(s.last - 1)] + p.flight_time_s;
        s.simulated_first = index(std::lower_bound(t.begin(), t.end(), from));
        s.simulated_last = index(std::upper_bound(t.begin(), t.end(), to));
        p.slabs.push_back(s);
    }
    return p;
}

std::string slab_refusal(const model::Case& c) {
    if (c.run.slab_grains <= 0) return "";
    if (c.substrate.enabled())
        return "a work piece (substrate.standoff_mm > 0): grains it rebounds meet grains entered long after them";
    if (c.observe.collision_effect) return "observe.collision_effect";
    if (c.observe.split_by_collision) return "observe.split_by_collision";
    // The beam's shadow is the optical depth of every grain above a plane, which no slab sees whole.
    if (c.laser.enabled()) return "a laser (laser.power_w > 0): its shadow integrates over all the grains";
    if (std::find(c.observe.outputs.begin(), c.observe.outputs.end(), "camera") != c.observe.outputs.end())
        return "the output \"camera\": its image integrates over all the grains";
    return "";
}

namespace {

// The case's inflow from grain `first` on, numbered from 0: `start` is the
// case's InflowSource after emitting grains 0 .. first-1, so that every grain
// enters as in the serial run (the source's overlap check remembers the
// grains just emitted before it).
class SlabSupply final : public inflow::GrainSupply {
public:
    SlabSupply(const inflow::InflowSource& start, std::int64_t first, std::int64_t count)
        : start_(start), source_(start), first_(first), count_(count) {}
    std::optional<inflow::InflowGrain> next() override {
        if (emitted_ >= count_) return std::nullopt;
        std::optional<inflow::InflowGrain> g = source_.next();
        if (!g) return g;
        g->id -= first_;
        ++emitted_;
        return g;
    }
    bool redraw_position(inflow::InflowGrain& g) const override { return source_.redraw_position(g); }
    std::int64_t total() const override { return count_; }
    std::unique_ptr<GrainSupply> restart() const override {
        return std::make_unique<SlabSupply>(start_, first_, count_);
    }

private:
    inflow::InflowSource start_, source_;
    std::int64_t first_, count_, emitted_ = 0;
};

// The launch speeds and the contacts of a slab's measured grains ([from, to) in the slab's numbers).
class SlabTally final : public observe::Observer {
public:
    SlabTally(std::int64_t from, std::int64_t to) : from_(from), to_(to) {
        speed_m_s.assign(static_cast<std::size_t>(to - from), 0.0);
    }
    void on_grain_inserted(std::int64_t g, double, const Vec3&, const Vec3& v, double) override {
        if (g >= from_ && g < to_) speed_m_s[static_cast<std::size_t>(g - from_)] = norm(v);
    }
    void on_contact_ended(const observe::ContactRecord& c) override {
        if (c.grain_i < from_ || c.grain_i >= to_) return;  // counted in the slab that measures its lower grain
        if (c.ended_by_exit) ++ended_by_exit;
        rebound_deg.push_back(c.rebound_i_deg());
        rebound_deg.push_back(c.rebound_j_deg());
    }
    std::vector<double> speed_m_s, rebound_deg;
    std::int64_t ended_by_exit = 0;

private:
    std::int64_t from_, to_;
};

SlabRecord run_one_slab(const model::Case& c, const inflow::ResolvedStream& stream, const Slab& slab,
                        const inflow::InflowSource& start, engines::ProgressSink* progress) {
    const auto began = std::chrono::steady_clock::now();
    model::Case own = c;
    own.run.slab_grains = 0;
    own.powder.grains = slab.simulated();
    SlabSupply supply(start, slab.simulated_first, slab.simulated());
    const std::int64_t n = slab.simulated();
    const std::int64_t from = slab.first - slab.simulated_first, to = slab.last - slab.simulated_first;
    observe::ObserverList observers;
    observe::CollidedFraction fractions(c.domain.standoffs_m, n);
    observe::TrajectoryRecorder paths(stream.law, n, c.domain.standoffs_m, stream.drag, c.domain.standoffs_m);
    SlabTally tally(from, to);
    observers.add(fractions);
    observers.add(paths);
    observers.add(tally);
    const std::unique_ptr<engines::Engine> engine = engines::make_engine(own.run.engine);
    SlabRecord r;
    r.stats = engine->run(own, stream, supply, observers, progress);
    paths.finish();
    r.first = slab.first;
    const auto m = static_cast<std::size_t>(to - from);
    for (std::int64_t g = from; g < to; ++g) r.radius_m.push_back(paths.radius_m(g));
    r.speed_m_s = std::move(tally.speed_m_s);
    r.hit.assign(c.domain.standoffs_m.size() * m, 0);
    for (std::size_t s = 0; s < c.domain.standoffs_m.size(); ++s) {
        for (std::int64_t g = from; g < to; ++g)
            r.hit[s * m + static_cast<std::size_t>(g - from)] = fractions.collided(s, g) ? 1 : 0;
        SlabRecord::Crossings& plane = r.planes.emplace_back();
        paths.for_each_first_crossing(c.domain.standoffs_m[s], [&](std::int64_t g, double, const Vec3& x,
                                                                   const Vec3& v) {
            if (g < from || g >= to) return;
            plane.points.push_back({x.x, x.y, sphere_mass_kg(c.powder.density_kg_m3, paths.radius_m(g)),
                                    g + slab.simulated_first, v.x, v.y, v.z});
        });
    }
    r.rebound_deg = std::move(tally.rebound_deg);
    r.contacts_ended_by_exit = tally.ended_by_exit;
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return r;
}

// The progress of several slabs at once, as one fraction of their simulated grains.
class SlabProgress {
public:
    SlabProgress(engines::ProgressSink* out, const SlabPlan& plan, const std::vector<std::size_t>& which)
        : out_(out), done_(which.size(), 0.0) {
        for (std::size_t k : which) {
            weight_.push_back(static_cast<double>(plan.slabs[k].simulated()));
            total_ += weight_.back();
        }
    }
    void update(std::size_t i, double fraction, double simulated_s) {
        if (!out_) return;
        const std::lock_guard<std::mutex> lock(mutex_);
        done_[i] = std::clamp(fraction, 0.0, 1.0);
        double sum = 0.0;
        for (std::size_t k = 0; k < done_.size(); ++k) sum += done_[k] * weight_[k];
        latest_s_ = std::max(latest_s_, simulated_s);
        out_->update(total_ > 0 ? sum / total_ : 1.0, latest_s_);
    }
    class Sink final : public engines::ProgressSink {
    public:
        Sink(SlabProgress& all, std::size_t i) : all_(all), i_(i) {}
        void update(double fraction, double simulated_s) override { all_.update(i_, fraction, simulated_s); }

    private:
        SlabProgress& all_;
        std::size_t i_;
    };

private:
    engines::ProgressSink* out_;
    std::vector<double> done_, weight_;
    double total_ = 0.0, latest_s_ = 0.0;
    std::mutex mutex_;
};

}  // namespace

std::vector<SlabRecord> run_slabs(const model::Case& c, const SlabPlan& plan, const std::vector<std::size_t>& which,
                                  int threads, engines::ProgressSink* progress,
                                  const std::function<void(std::size_t, const SlabRecord&)>& done) {
    // The inflow source as each slab starts it: one pass over the case's inflow, copied at each slab's first
    // grain. A worker takes its slab and advances the pass to it in one step (the slabs in order), while the
    // others run theirs.
    for (std::size_t i = 1; i < which.size(); ++i)
        if (plan.slabs[which[i]].simulated_first < plan.slabs[which[i - 1]].simulated_first)
            throw std::logic_error("run_slabs: the slabs out of order");
    // One stream for every slab: a slab's case differs from c in its grain count alone.
    const inflow::ResolvedStream stream(c);
    inflow::InflowSource pass(c, stream);
    std::mutex pass_mutex;
    std::size_t next = 0;
    std::vector<SlabRecord> records(which.size());
    std::vector<std::exception_ptr> errors(which.size());
    std::mutex done_mutex;
    SlabProgress all(progress, plan, which);
    auto work = [&] {
        set_parallel_threads(1);  // one slab per thread: its loops stay on it
        while (true) {
            std::size_t i = 0;
            std::optional<inflow::InflowSource> start;
            try {
                const std::lock_guard<std::mutex> lock(pass_mutex);
                if (next >= which.size()) return;
                i = next++;
                while (pass.emitted() < plan.slabs[which[i]].simulated_first) (void)pass.next();
                start.emplace(pass);
            } catch (...) {
                errors[i] = std::current_exception();
                continue;
            }
            try {
                SlabProgress::Sink sink(all, i);
                records[i] = run_one_slab(c, stream, plan.slabs[which[i]], *start, progress ? &sink : nullptr);
                start.reset();
                all.update(i, 1.0, records[i].stats.simulated_s);
                if (done) {
                    const std::lock_guard<std::mutex> lock(done_mutex);
                    done(which[i], records[i]);
                }
            } catch (...) {
                errors[i] = std::current_exception();
            }
        }
    };
    const auto workers = static_cast<std::size_t>(
        std::clamp<std::int64_t>(threads, 1, static_cast<std::int64_t>(std::max<std::size_t>(which.size(), 1))));
    std::vector<std::thread> pool;
    for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
    const int own_threads = parallel_threads();
    work();
    set_parallel_threads(own_threads);
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);  // the lowest slab's
    return records;
}

RunResult merge_slabs(const model::Case& c, const SlabPlan& plan, const std::vector<SlabRecord>& records) {
    if (records.size() != plan.slabs.size())
        throw std::logic_error(fmt::format("merge_slabs: {} records for {} slabs", records.size(), plan.slabs.size()));
    RunResult r;
    r.case_ = c;
    r.engine = engines::make_engine(c.run.engine)->name();
    const std::size_t planes = c.domain.standoffs_m.size();
    // The measured grains in order, their crossings and collisions.
    std::vector<observe::SampleGrain> sample;
    std::vector<std::vector<observe::PlaneSample>> hits(planes);
    std::vector<std::int64_t> collided(planes, 0);
    std::vector<double> angles;
    double speed = 0.0, cubed = 0.0, cubed_speed = 0.0;
    for (std::size_t k = 0; k < records.size(); ++k) {
        const SlabRecord& s = records[k];
        const Slab& slab = plan.slabs[k];
        if (s.first != slab.first || static_cast<std::int64_t>(s.grains()) != slab.measured() ||
            s.planes.size() != planes || s.hit.size() != planes * s.grains() || s.speed_m_s.size() != s.grains())
            throw std::runtime_error(fmt::format("slab {}: its record does not fit the case's slab", k));
        for (std::size_t i = 0; i < s.grains(); ++i) {
            sample.push_back(
                {s.first + static_cast<std::int64_t>(i), sphere_mass_kg(c.powder.density_kg_m3, s.radius_m[i])});
            const double d3 = s.radius_m[i] * s.radius_m[i] * s.radius_m[i];
            speed += s.speed_m_s[i];
            cubed += d3;
            cubed_speed += d3 * s.speed_m_s[i];
        }
        for (std::size_t p = 0; p < planes; ++p) {
            hits[p].insert(hits[p].end(), s.planes[p].points.begin(), s.planes[p].points.end());
            for (std::size_t i = 0; i < s.grains(); ++i) collided[p] += s.hit[p * s.grains() + i];
        }
        angles.insert(angles.end(), s.rebound_deg.begin(), s.rebound_deg.end());
        r.contacts_ended_by_exit += s.contacts_ended_by_exit;
        // The engines' work, summed (the lead-ins and lead-outs included).
        engines::RunStats& t = r.stats;
        t.timestep_s = s.stats.timestep_s;
        t.simulated_s = std::max(t.simulated_s, s.stats.simulated_s);
        t.steps += s.stats.steps;
        t.grain_steps += s.stats.grain_steps;
        t.grains_inserted += s.stats.grains_inserted;
        t.grains_left += s.stats.grains_left;
        t.insertion_redraws += s.stats.insertion_redraws;
        t.neighbour_rebuilds += s.stats.neighbour_rebuilds;
        t.events += s.stats.events;
        for (int e = 0; e < 6; ++e) t.work.events[e] += s.stats.work.events[e];
        t.work.crossings_lateral += s.stats.work.crossings_lateral;
        t.work.crossings_axial += s.stats.work.crossings_axial;
        t.work.pair_predictions += s.stats.work.pair_predictions;
        t.work.pairs_apart_by_tubes += s.stats.work.pairs_apart_by_tubes;
        t.work.touch_bounds += s.stats.work.touch_bounds;
        t.work.path_plans += s.stats.work.path_plans;
        t.work.path_renewals += s.stats.work.path_renewals;
        t.work.pieces += s.stats.work.pieces;
    }
    const auto n = static_cast<std::int64_t>(sample.size());
    const double nd = static_cast<double>(n);
    const double nan = std::numeric_limits<double>::quiet_NaN();

    observe::SteadyStateReport& steady = r.stream.steady_state;
    steady.window_begin_s = plan.window_begin_s;
    steady.window_end_s = plan.window_end_s;
    steady.flight_time_s = plan.flight_time_s;
    steady.grains = n;
    observe::WorkPlaneSettings settings;
    settings.melt_pool_diameters_m = c.observe.melt_pool_diameters_m;
    settings.profile_bin_m = c.observe.profile_bin_m;
    settings.insertion_rate_per_s = inflow::insertion_rate_per_s(c.powder, c.process);
    const inflow::LaunchSpeeds speeds(c);
    for (std::size_t p = 0; p < planes; ++p) {
        const double f = n > 0 ? static_cast<double>(collided[p]) / nd : nan;
        const double se = n > 0 ? std::sqrt(2.0 * f * (1.0 - f) / nd) : nan;
        steady.collided_grains.push_back(collided[p]);
        steady.collided_fraction.push_back(f);
        steady.standard_error.push_back(se);
        if (n > 0)
            steady.work_plane.push_back(
                {c.domain.standoffs_m[p], observe::measure_work_plane(hits[p], sample, settings)});
        // The run's batch is its measured grains: its collided fractions and work plane are the steady state's.
        r.standoffs.push_back({c.domain.standoffs_m[p], collided[p], f, se});
    }
    r.stream.work_plane = steady.work_plane;
    r.case_.powder.grains = plan.grains;

    r.contacts = static_cast<std::int64_t>(angles.size() / 2);
    r.mean_rebound_deg = angles.empty() ? nan : [&] {
        double sum = 0.0;
        for (double a : angles) sum += a;
        return sum / static_cast<double>(angles.size());
    }();
    r.rebound_standard_error_deg = detail::mean_standard_error(angles, r.contacts);
    r.grain_speed_m_s = speeds.typical_m_s();
    r.insertion_rate_per_s = settings.insertion_rate_per_s;
    // Launch speeds and coupling as a serial run gives them (a mono powder: its one speed; else the measured grains').
    const bool mono = model::SizeDistribution::of(c.powder).is_mono();
    const double mean_speed = mono ? speeds.of_radius_m_s(c.powder.radius_m) : (n > 0 ? speed / nd : nan);
    const double mass_mean_speed = mono ? mean_speed : (cubed > 0 ? cubed_speed / cubed : nan);
    const double v_gas = speeds.carrier_gas_m_s();
    r.carrier_gas_speed_m_s = v_gas;
    r.mean_slip_ratio = mean_speed / v_gas;
    const double gas_mass_flow = c.gas.density_kg_m3 * c.process.carrier_gas_m3_s;
    r.coupling.mass_loading = c.process.deposition_rate_kg_s / gas_mass_flow;
    r.coupling.momentum_ratio = c.process.deposition_rate_kg_s * mass_mean_speed / (gas_mass_flow * v_gas);
    return r;
}

SlabPlan checked_slab_plan(const model::Case& c) {
    if (const std::string no = slab_refusal(c); !no.empty())
        throw InputError(
            fmt::format("invalid combination of run.slab_grains = {} and {} (allowed: run.slab_grains = 0, "
                        "one serial run, for that)",
                        c.run.slab_grains, no));
    SlabPlan plan = plan_slabs(c);
    if (plan.measured() == 0)
        throw InputError(fmt::format(
            "run.slab_grains = {}: the batch of {} grains has no steady-state window (its entries span less than "
            "twice the longest flight, {:.3g} ms; allowed: a longer batch, e.g. run.steady_state_grains)",
            c.run.slab_grains, c.powder.grains, plan.flight_time_s * 1e3));
    return plan;
}

RunResult run_in_slabs(const model::Case& c, const RunOptions& options) {
    const auto began = std::chrono::steady_clock::now();
    if (options.supply || options.engine || !options.observers.empty() || options.keep_crossings ||
        options.keep_influence)
        throw InputError(
            fmt::format("run.slab_grains = {}: a replayed inflow, another engine, more observers, kept "
                        "crossings or influences are for one serial run (allowed: run.slab_grains = 0)",
                        c.run.slab_grains));
    const SlabPlan plan = checked_slab_plan(c);
    std::vector<SlabRecord> records(plan.slabs.size());
    std::vector<std::size_t> todo;
    for (std::size_t k = 0; k < plan.slabs.size(); ++k) {
        std::optional<SlabRecord> kept = options.slab_store ? options.slab_store->load(k) : std::nullopt;
        if (kept)
            records[k] = std::move(*kept);
        else
            todo.push_back(k);
    }
    std::function<void(std::size_t, const SlabRecord&)> save;
    if (options.slab_store) save = [&](std::size_t k, const SlabRecord& r) { options.slab_store->save(k, r); };
    std::vector<SlabRecord> ran = run_slabs(c, plan, todo, parallel_threads(), options.progress, save);
    for (std::size_t i = 0; i < todo.size(); ++i) records[todo[i]] = std::move(ran[i]);
    RunResult r = merge_slabs(c, plan, records);
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return r;
}

SlabStore::SlabStore(std::filesystem::path dir, const std::string& key) : dir_(std::move(dir)) {
    std::filesystem::create_directories(dir_);
    const std::filesystem::path key_file = dir_ / "key";
    std::string old;
    if (std::ifstream in(key_file, std::ios::binary); in) old.assign(std::istreambuf_iterator<char>(in), {});
    if (old == key) return;
    for (const auto& entry : std::filesystem::directory_iterator(dir_)) std::filesystem::remove(entry.path());
    const std::filesystem::path part = dir_ / "key.part";
    {
        std::ofstream out(part, std::ios::binary);
        out << key;
        if (!out) throw std::runtime_error(fmt::format("cannot write {}", part.string()));
    }
    std::filesystem::rename(part, key_file);
}

std::filesystem::path SlabStore::file(std::size_t k) const { return dir_ / fmt::format("slab-{:06d}.bin", k); }

std::optional<SlabRecord> SlabStore::load(std::size_t k) const {
    std::ifstream in(file(k), std::ios::binary);
    if (!in) return std::nullopt;
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    try {
        return SlabRecord::from_bytes(bytes);
    } catch (const std::runtime_error&) {
        return std::nullopt;  // run again
    }
}

void SlabStore::save(std::size_t k, const SlabRecord& r) const {
    const std::filesystem::path part = fmt::format("{}.part", file(k).string());
    {
        std::ofstream out(part, std::ios::binary);
        const std::string bytes = r.to_bytes();
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        if (!out) throw std::runtime_error(fmt::format("cannot write {}", part.string()));
    }
    std::filesystem::rename(part, file(k));
}

void SlabStore::remove() const { std::filesystem::remove_all(dir_); }

// --- the record as bytes: a tag, then each field as its length and raw contents (one machine's layout) ---

namespace {

constexpr std::uint64_t record_tag = 0x64736c6162303031ULL;  // "dslab001"

class Writer {
public:
    template <typename T>
    void put(const T& v) {
        out.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    template <typename T>
    void put_vector(const std::vector<T>& v) {
        put(static_cast<std::uint64_t>(v.size()));
        if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    std::string out;
};

class Reader {
public:
    explicit Reader(const std::string& s) : s_(s) {}
    template <typename T>
    T get() {
        T v;
        need(sizeof v);
        std::memcpy(&v, s_.data() + at_, sizeof v);
        at_ += sizeof v;
        return v;
    }
    template <typename T>
    std::vector<T> get_vector() {
        const auto n = get<std::uint64_t>();
        if (n > (s_.size() - at_) / sizeof(T)) throw std::runtime_error("a slab record is cut short");
        std::vector<T> v(static_cast<std::size_t>(n));
        if (n > 0) std::memcpy(v.data(), s_.data() + at_, v.size() * sizeof(T));
        at_ += v.size() * sizeof(T);
        return v;
    }
    bool at_end() const { return at_ == s_.size(); }

private:
    void need(std::size_t n) const {
        if (s_.size() - at_ < n) throw std::runtime_error("a slab record is cut short");
    }
    const std::string& s_;
    std::size_t at_ = 0;
};

}  // namespace

std::string SlabRecord::to_bytes() const {
    Writer w;
    w.put(record_tag);
    w.put(first);
    w.put_vector(radius_m);
    w.put_vector(speed_m_s);
    w.put_vector(hit);
    w.put(static_cast<std::uint64_t>(planes.size()));
    for (const Crossings& p : planes) w.put_vector(p.points);
    w.put_vector(rebound_deg);
    w.put(contacts_ended_by_exit);
    w.put(stats);
    w.put(wall_seconds);
    return std::move(w.out);
}

SlabRecord SlabRecord::from_bytes(const std::string& bytes) {
    Reader in(bytes);
    if (in.get<std::uint64_t>() != record_tag) throw std::runtime_error("not a slab record");
    SlabRecord r;
    r.first = in.get<std::int64_t>();
    r.radius_m = in.get_vector<double>();
    r.speed_m_s = in.get_vector<double>();
    r.hit = in.get_vector<std::uint8_t>();
    const auto planes = in.get<std::uint64_t>();
    if (planes > 1024) throw std::runtime_error("a slab record with too many planes");
    for (std::uint64_t p = 0; p < planes; ++p) r.planes.push_back({in.get_vector<observe::PlaneSample>()});
    r.rebound_deg = in.get_vector<double>();
    r.contacts_ended_by_exit = in.get<std::int64_t>();
    r.stats = in.get<engines::RunStats>();
    r.wall_seconds = in.get<double>();
    if (!in.at_end()) throw std::runtime_error("a slab record with trailing bytes");
    return r;
}

}  // namespace dedstream
