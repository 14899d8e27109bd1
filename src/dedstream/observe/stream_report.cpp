#include "dedstream/observe/stream_report.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "dedstream/core/helper_thread.hpp"
#include "dedstream/core/radix_sort.hpp"
#include "dedstream/core/sphere.hpp"
#include "dedstream/inflow/steady_state.hpp"

namespace dedstream::observe {

namespace {

struct Sample {
    std::vector<SampleGrain> grains;
    std::vector<std::uint8_t> in;  // per grain id
};

Sample sample_of(const TrajectoryRecorder& paths, double density, auto&& keep) {
    Sample s;
    s.in.assign(static_cast<std::size_t>(paths.grains()), 0);
    for (std::int64_t g = 0; g < paths.grains(); ++g)
        if (paths.inserted(g) && keep(g)) {
            s.grains.push_back({g, sphere_mass_kg(density, paths.radius_m(g))});
            s.in[static_cast<std::size_t>(g)] = 1;
        }
    return s;
}

// Under gas drag the recorder's finish() has kept the stand-offs' and the
// caustic's crossings (one walk of the paths for all): every search below
// reads them. Without drag a search is a parabola's root per grain.
// Is z the work piece's plane (to a relative 1e-12: both from the same millimetres)?
bool at_wall(double z, const StreamReportSettings& settings) {
    return settings.wall_landings && std::abs(z - settings.wall_z_m) <= 1e-12 * settings.wall_z_m;
}
bool behind_wall(double z, const StreamReportSettings& settings) {
    return settings.wall_landings && !at_wall(z, settings) && z > settings.wall_z_m;
}

std::vector<PlaneSample> crossings_at(const TrajectoryRecorder& paths, double z, const StreamReportSettings& settings,
                                      const Sample& s, std::vector<Crossing>* kept) {
    const double density = settings.density_kg_m3;
    std::vector<PlaneSample> out;
    out.reserve(s.grains.size());
    if (at_wall(z, settings)) {
        // The grains' centres never reach the wall's plane: where they land on it stands for their crossing.
        for (const Landing& l : *settings.wall_landings) {
            if (!s.in[static_cast<std::size_t>(l.grain)]) continue;
            const Vec3& x = l.point;
            const Vec3& v = l.velocity;
            out.push_back({x.x, x.y, sphere_mass_kg(density, paths.radius_m(l.grain)), l.grain, v.x, v.y, v.z});
            if (kept) kept->push_back({l.grain, l.time_s, x, v, paths.contacts_before(l.grain, l.time_s)});
        }
        return out;
    }
    paths.for_each_first_crossing(z, [&](std::int64_t g, double t, const Vec3& x, const Vec3& v) {
        if (!s.in[static_cast<std::size_t>(g)]) return;
        out.push_back({x.x, x.y, sphere_mass_kg(density, paths.radius_m(g)), g, v.x, v.y, v.z});
        if (kept) kept->push_back({g, t, x, v, paths.contacts_before(g, t)});
    });
    return out;
}

void explain_behind_wall(PlaneReport& p, const StreamReportSettings& settings) {
    if (behind_wall(p.z_m, settings) && p.measures.grains_crossing == 0)
        p.measures.undefined_reason = fmt::format("behind the work piece at {:.12g} mm", settings.wall_z_m / 1e-3);
}

std::vector<PlaneReport> measure_planes(const TrajectoryRecorder& paths, const Sample& s,
                                        const StreamReportSettings& settings,
                                        std::vector<std::vector<Crossing>>* kept) {
    std::vector<PlaneReport> out;
    for (const double z : settings.standoffs_m) {
        std::vector<Crossing>* keep = nullptr;
        if (kept) keep = &kept->emplace_back();
        const auto hits = crossings_at(paths, z, settings, s, keep);
        out.push_back({z, measure_work_plane(hits, s.grains, settings.work_plane)});
        explain_behind_wall(out.back(), settings);
    }
    return out;
}

const std::vector<PlaneSample>& hits_of(const TrajectoryRecorder::PlanePoints& p, const std::vector<double>& mass,
                                        std::vector<PlaneSample>& hits) {
    hits.resize(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        hits[k] = {p[k].x, p[k].y, mass[static_cast<std::size_t>(p[k].grain)], p[k].grain};
    return hits;
}

// A plane's crossings as the waist's bootstrap takes them (waist.hpp): squared
// distances from the mass-weighted centroid, ascending; equal distances in
// the order of their grains (the points' order: a stable sort).
struct Radius {
    double r2;
    std::uint32_t sample_index;
};
struct RadiiScratch {
    std::vector<Radius> radii, spare;  // the sort's two buffers
};

// Into `out`, whose vectors already hold p.size() slots, with `scratch` reserved for as many: all memory the
// caller's (on the helper thread, fresh memory is its own heap's, 4 KiB pages at ~8 us a first touch).
void plane_radii(const TrajectoryRecorder::PlanePoints& p, const std::vector<double>& mass,
                 const std::vector<std::uint32_t>& sample_index, RadiiScratch& scratch, PlaneRadii& out) {
    std::vector<Radius>& radii = scratch.radii;
    double m = 0, mx = 0, my = 0;
    for (const auto& q : p) {
        const double w = mass[static_cast<std::size_t>(q.grain)];
        m += w;
        mx += w * q.x;
        my += w * q.y;
    }
    const double cx = m > 0 ? mx / m : 0.0, cy = m > 0 ? my / m : 0.0;
    radii.resize(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        radii[k] = {(p[k].x - cx) * (p[k].x - cx) + (p[k].y - cy) * (p[k].y - cy),
                    sample_index[static_cast<std::size_t>(p[k].grain)]};
    // A sum of squares is +0 or positive: its bits order as it does.
    radix_sort_by_key(radii, scratch.spare, [](const Radius& r) { return std::bit_cast<std::uint64_t>(r.r2); });
    for (std::size_t k = 0; k < radii.size(); ++k) {
        out.r2[k] = radii[k].r2;
        out.sample_index[k] = radii[k].sample_index;
    }
}

// The caustic's walked planes: a block of planes in a part per worker (1, or 2: halves), each plane's crossing
// points in room reserved by the caller's thread, as plane_radii's (the same buffers block after block).
struct WalkedPlanes {
    std::size_t first = 0, count = 0, mid = 0;
    std::vector<TrajectoryRecorder::PlanePoints> part[2];

    void start_block(std::size_t first_plane, std::size_t planes, int parts, std::size_t grains) {
        first = first_plane;
        count = planes;
        mid = parts == 1 ? count : (count + 1) / 2;
        for (int k = 0; k < 2; ++k) {
            part[k].resize(k == 0 ? mid : count - mid);
            for (TrajectoryRecorder::PlanePoints& p : part[k]) p.reserve(grains);
        }
    }
    std::size_t begin(int k) const { return k == 0 ? 0 : mid; }
    std::size_t end(int k) const { return k == 0 ? mid : count; }
    // Plane `first + k`'s points.
    const TrajectoryRecorder::PlanePoints& plane(std::size_t k) const {
        return k < mid ? part[0][k] : part[1][k - mid];
    }
};

// Part k of the block: walked (a walk per half costs little more than one for all: most of it is per plane), then
// each plane's spot, into c's slots.
void walk_and_measure(const TrajectoryRecorder& paths, const Sample& all, const std::vector<double>& mass,
                      const std::vector<double>& planes, bool one_mass, WalkedPlanes& walked, int k, CausticReport& c,
                      std::vector<PlaneSample>& hits) {
    if (walked.begin(k) == walked.end(k)) return;
    const auto at = planes.begin() + static_cast<std::ptrdiff_t>(walked.first);
    paths.first_crossing_points(std::vector<double>(at + static_cast<std::ptrdiff_t>(walked.begin(k)),
                                                    at + static_cast<std::ptrdiff_t>(walked.end(k))),
                                walked.part[k]);
    for (std::size_t i = walked.begin(k); i < walked.end(k); ++i) {
        const TrajectoryRecorder::PlanePoints& p = walked.plane(i);
        const SpotSize spot = one_mass ? equal_mass_spot_size(p.size(), all.grains.front().mass_kg,
                                                              [&](std::size_t j) {
                                                                  return std::pair{p[j].x, p[j].y};
                                                              })
                                       : spot_size(hits_of(p, mass, hits));
        c.d4sigma_m[walked.first + i] = spot.d4sigma_m;
        c.d86_m[walked.first + i] = spot.d86_m;
    }
}

// The planes [first, first + count) of `points(k)` as the bootstrap takes them, appended to `out`, on this thread
// and the helper (all memory allocated here: see plane_radii).
template <class Points>
void append_plane_radii(Points&& points, std::size_t count, const std::vector<double>& mass,
                        const std::vector<std::uint32_t>& sample_index, std::vector<PlaneRadii>& out) {
    const std::size_t at = out.size();
    out.resize(at + count);
    std::size_t most = 0;
    for (std::size_t k = 0; k < count; ++k) {
        const std::size_t n = points(k).size();
        out[at + k].r2.resize(n);
        out[at + k].sample_index.resize(n);
        most = std::max(most, n);
    }
    // On two workers while their sort buffers are small (32 bytes a crossing each: 10^6 crossings would hold
    // 32 MB more), else on this thread alone.
    constexpr std::size_t second_worker_bytes = std::size_t{8} << 20;
    const int workers = most * 2 * sizeof(Radius) <= second_worker_bytes ? detail::shared_workers() : 1;
    RadiiScratch scratch[2];
    for (int w = 0; w < workers; ++w) {
        scratch[w].radii.reserve(most);
        scratch[w].spare.reserve(most);
    }
    auto sort_plane = [&](std::int64_t k, int worker) {
        const auto u = static_cast<std::size_t>(k);
        plane_radii(points(u), mass, sample_index, scratch[worker], out[at + u]);
    };
    if (workers == 2)
        for_each_shared(static_cast<std::int64_t>(count), sort_plane);
    else
        for (std::int64_t k = 0; k < static_cast<std::int64_t>(count); ++k) sort_plane(k, 0);
}

CausticReport caustic_of(const TrajectoryRecorder& paths, const Sample& all, const StreamReportSettings& settings) {
    CausticReport c;
    std::vector<double> mass(static_cast<std::size_t>(paths.grains()), 0.0);
    for (const SampleGrain& g : all.grains) mass[static_cast<std::size_t>(g.grain)] = g.mass_kg;
    // Planes in blocks of at most 10^5 points (2.4 MB, reused block after
    // block): each block walks the paths again (cheap, a few pieces a grain),
    // but its points stay in cache between the walk and the spot sizes, and
    // fresh memory is not page-faulted in plane after plane (blocks of 2e6
    // points made the caustic a quarter of a 10^4-grain run's wall time).
    // (Under gas drag the blocks are copies of the points the recorder kept.)
    const double max_points_per_block = 1e5;
    const auto grains = static_cast<std::size_t>(paths.grains());
    const auto block = static_cast<std::size_t>(
        std::max(1.0, std::floor(max_points_per_block / std::max<double>(1.0, static_cast<double>(grains)))));
    const std::vector<double>& planes = settings.caustic_planes_m;
    c.z_m = planes;
    c.d4sigma_m.assign(planes.size(), 0.0);
    c.d86_m.assign(planes.size(), 0.0);
    // The bootstrap's resamples, drawn beside the first block's walk when they are kept (a small run's: the draws
    // are a third of its bootstrap); unused if the waist turns out to be outside the domain.
    std::vector<std::uint32_t> sample_index(grains, 0);
    std::vector<double> sample_mass(all.grains.size());
    for (std::size_t k = 0; k < all.grains.size(); ++k) {
        sample_index[static_cast<std::size_t>(all.grains[k].grain)] = static_cast<std::uint32_t>(k);
        sample_mass[k] = all.grains[k].mass_kg;
    }
    const bool bootstrap = planes.size() >= 3 && settings.waist_resamples >= 2;
    Resamples weights(bootstrap ? std::move(sample_mass) : std::vector<double>{}, settings.seed,
                      bootstrap ? settings.waist_resamples : 0, Resamples::default_keep_bytes,
                      Resamples::Drawing::by_blocks);
    // A mono powder's planes need no masses per point (spot_size would find them all equal).
    const bool one_mass = !all.grains.empty() &&
                          std::all_of(all.grains.begin(), all.grains.end(),
                                      [&](const SampleGrain& g) { return g.mass_kg == all.grains.front().mass_kg; });
    WalkedPlanes walked;
    std::vector<PlaneSample> hits[2];
    for (std::size_t first = 0; first < planes.size(); first += block) {
        const int parts = detail::shared_workers();
        walked.start_block(first, std::min(block, planes.size() - first), parts, grains);
        if (!one_mass)
            for (std::vector<PlaneSample>& h : hits) h.reserve(grains);
        const std::size_t draws = first == 0 ? weights.kept_blocks() : 0;
        // The walk's parts first, then the draws' blocks.
        for_each_shared(static_cast<std::int64_t>(parts) + static_cast<std::int64_t>(draws), [&](std::int64_t item,
                                                                                                 int worker) {
            if (item < parts)
                walk_and_measure(paths, all, mass, planes, one_mass, walked, static_cast<int>(item), c, hits[worker]);
            else
                weights.draw_kept_block(static_cast<std::size_t>(item - parts));
        });
    }
    c.waist = waist_of(c.z_m, c.d86_m);
    // The bootstrap's planes: each one's crossings about its centroid, nearest first.
    bootstrap_waist_errors(
        c.waist, c.z_m, weights, [&](std::size_t first, std::size_t last, std::vector<PlaneRadii>& out) {
            const std::size_t count = last + 1 - first;
            if (block >= planes.size()) {  // every plane's points still at hand: no second walk
                append_plane_radii(
                    [&](std::size_t k) -> const auto& { return walked.plane(first + k); }, count, mass, sample_index,
                    out);
                return;
            }
            std::vector<TrajectoryRecorder::PlanePoints> window;
            paths.first_crossing_points(std::vector<double>(planes.begin() + static_cast<std::ptrdiff_t>(first),
                                                            planes.begin() + static_cast<std::ptrdiff_t>(last + 1)),
                                        window);
            append_plane_radii(
                [&](std::size_t k) -> const auto& { return window[k]; }, count, mass, sample_index, out);
        });
    return c;
}

SteadyStateReport steady_state_of(const TrajectoryRecorder& paths, const CollidedFraction& collided,
                                  const StreamReportSettings& settings) {
    SteadyStateReport s;
    s.flight_time_s = settings.flight_time_s;
    double first = std::numeric_limits<double>::infinity(), last = -first;
    for (std::int64_t g = 0; g < paths.grains(); ++g)
        if (paths.inserted(g)) {
            first = std::min(first, paths.entry_time_s(g));
            last = std::max(last, paths.entry_time_s(g));
        }
    const inflow::SteadyWindow window = inflow::steady_state_window(settings.flight_time_s, first, last);
    s.window_begin_s = window.begin_s;
    s.window_end_s = window.end_s;
    const Sample sample = sample_of(paths, settings.density_kg_m3,
                                    [&](std::int64_t g) { return window.contains(paths.entry_time_s(g)); });
    s.grains = static_cast<std::int64_t>(sample.grains.size());
    for (std::size_t k = 0; k < settings.standoffs_m.size(); ++k) {
        std::int64_t n = 0;
        for (const SampleGrain& g : sample.grains) n += collided.collided(k, g.grain) ? 1 : 0;
        const double f = s.grains > 0 ? static_cast<double>(n) / static_cast<double>(s.grains)
                                      : std::numeric_limits<double>::quiet_NaN();
        s.collided_grains.push_back(n);
        s.collided_fraction.push_back(f);
        s.standard_error.push_back(s.grains > 0 ? std::sqrt(2.0 * f * (1.0 - f) / static_cast<double>(s.grains))
                                                : std::numeric_limits<double>::quiet_NaN());
    }
    if (s.grains > 0) s.work_plane = measure_planes(paths, sample, settings, nullptr);
    return s;
}

// A sample's measures at plane z, its fluxes at its share of the rate (its
// grains enter over the whole insertion, as a size class's do).
WorkPlaneMeasures measure_subset(const TrajectoryRecorder& paths, double z, const Sample& subset, std::size_t all,
                                 const StreamReportSettings& settings) {
    WorkPlaneSettings own = settings.work_plane;
    if (all > 0) own.insertion_rate_per_s *= static_cast<double>(subset.grains.size()) / static_cast<double>(all);
    WorkPlaneMeasures m = measure_work_plane(crossings_at(paths, z, settings, subset, nullptr), subset.grains, own);
    PlaneReport p{z, std::move(m)};
    explain_behind_wall(p, settings);
    return std::move(p.measures);
}

std::vector<CollisionSplit> collision_split_of(const TrajectoryRecorder& paths, const CollidedFraction& collided,
                                               std::size_t all, const StreamReportSettings& settings) {
    std::vector<CollisionSplit> out;
    for (std::size_t k = 0; k < settings.standoffs_m.size(); ++k) {
        const double z = settings.standoffs_m[k];
        const Sample hit =
            sample_of(paths, settings.density_kg_m3, [&](std::int64_t g) { return collided.collided(k, g); });
        const Sample missed =
            sample_of(paths, settings.density_kg_m3, [&](std::int64_t g) { return !collided.collided(k, g); });
        out.push_back({measure_subset(paths, z, hit, all, settings), measure_subset(paths, z, missed, all, settings)});
    }
    return out;
}

}  // namespace

StreamReport make_stream_report(const TrajectoryRecorder& paths, const CollidedFraction& collided,
                                const StreamReportSettings& settings) {
    StreamReport r;
    const Sample all = sample_of(paths, settings.density_kg_m3, [](std::int64_t) { return true; });
    std::optional<detail::HelperOff> alone;
    if (all.grains.size() < shared_report_min_grains) alone.emplace();
    auto measure_standoffs = [&] {
        r.work_plane = measure_planes(paths, all, settings, settings.keep_crossings ? &r.crossings : nullptr);
    };
    // The stand-offs' measures on the helper, when it is free, while the caustic shares the rest; only for a
    // small sample: their memory (~160 bytes a grain) is then held beside the caustic's, not after it.
    constexpr std::size_t standoffs_beside_caustic_max_grains = 20000;
    if (all.grains.size() <= standoffs_beside_caustic_max_grains) {
        SharedTask standoffs(measure_standoffs);
        r.caustic = caustic_of(paths, all, settings);
        standoffs.finish();
    } else {
        measure_standoffs();
        r.caustic = caustic_of(paths, all, settings);
    }
    if (settings.keep_crossings)
        for (std::int64_t g = 0; g < paths.grains(); ++g) r.grain_radius_m.push_back(paths.radius_m(g));
    r.steady_state = steady_state_of(paths, collided, settings);
    if (settings.split_by_collision)
        r.collision_split = collision_split_of(paths, collided, all.grains.size(), settings);
    for (std::size_t k = 0; k < settings.classes && settings.grain_class; ++k) {
        const auto& of = *settings.grain_class;
        const Sample in_class = sample_of(paths, settings.density_kg_m3, [&](std::int64_t g) {
            return of[static_cast<std::size_t>(g)] == static_cast<int>(k);
        });
        // A class's grains enter over the whole insertion, at its share of the rate:
        // its fluxes are per second of the same insertion time.
        StreamReportSettings own = settings;
        if (!all.grains.empty())
            own.work_plane.insertion_rate_per_s *=
                static_cast<double>(in_class.grains.size()) / static_cast<double>(all.grains.size());
        r.class_work_plane.push_back(measure_planes(paths, in_class, own, nullptr));
    }
    return r;
}

}  // namespace dedstream::observe
