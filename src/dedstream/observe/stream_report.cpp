#include "dedstream/observe/stream_report.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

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
// distances from the mass-weighted centroid, ascending.
PlaneRadii plane_radii(const TrajectoryRecorder::PlanePoints& p, const std::vector<double>& mass,
                       const std::vector<std::uint32_t>& sample_index) {
    double m = 0, mx = 0, my = 0;
    for (const auto& q : p) {
        const double w = mass[static_cast<std::size_t>(q.grain)];
        m += w;
        mx += w * q.x;
        my += w * q.y;
    }
    const double cx = m > 0 ? mx / m : 0.0, cy = m > 0 ? my / m : 0.0;
    // Sorted as (r2, crossing) pairs by r2 alone: std::sort makes the same comparisons and the same moves as on
    // the crossings' indices compared by their r2 (what it sorted before), so equal radii keep the same order,
    // without looking each r2 up through an index.
    struct Radius {
        double r2;
        std::uint32_t sample_index;
    };
    std::vector<Radius> radii(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        radii[k] = {(p[k].x - cx) * (p[k].x - cx) + (p[k].y - cy) * (p[k].y - cy),
                    sample_index[static_cast<std::size_t>(p[k].grain)]};
    std::sort(radii.begin(), radii.end(), [](const Radius& a, const Radius& b) { return a.r2 < b.r2; });
    PlaneRadii out;
    out.r2.resize(radii.size());
    out.sample_index.resize(radii.size());
    for (std::size_t k = 0; k < radii.size(); ++k) {
        out.r2[k] = radii[k].r2;
        out.sample_index[k] = radii[k].sample_index;
    }
    return out;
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
    const auto block = static_cast<std::size_t>(
        std::max(1.0, std::floor(max_points_per_block / std::max<double>(1.0, static_cast<double>(paths.grains())))));
    std::vector<TrajectoryRecorder::PlanePoints> points;
    std::vector<PlaneSample> hits;
    // A mono powder's planes need no masses per point (spot_size would find them all equal).
    const bool one_mass = !all.grains.empty() &&
                          std::all_of(all.grains.begin(), all.grains.end(),
                                      [&](const SampleGrain& g) { return g.mass_kg == all.grains.front().mass_kg; });
    const std::vector<double>& planes = settings.caustic_planes_m;
    for (std::size_t plane = 0; plane < planes.size(); ++plane) {
        if (plane % block == 0) {
            const auto first = planes.begin() + static_cast<std::ptrdiff_t>(plane);
            paths.first_crossing_points(std::vector<double>(first, first + static_cast<std::ptrdiff_t>(
                                                                               std::min(block, planes.size() - plane))),
                                        points);
        }
        const double z = planes[plane];
        const TrajectoryRecorder::PlanePoints& p = points[plane % block];
        const SpotSize spot = one_mass ? equal_mass_spot_size(p.size(), all.grains.front().mass_kg,
                                                              [&](std::size_t k) {
                                                                  return std::pair{p[k].x, p[k].y};
                                                              })
                                       : spot_size(hits_of(p, mass, hits));
        c.z_m.push_back(z);
        c.d4sigma_m.push_back(spot.d4sigma_m);
        c.d86_m.push_back(spot.d86_m);
    }
    c.waist = waist_of(c.z_m, c.d86_m);
    // The bootstrap's planes: each one's crossings about its centroid, nearest first.
    std::vector<std::uint32_t> sample_index(static_cast<std::size_t>(paths.grains()), 0);
    std::vector<double> sample_mass(all.grains.size());
    for (std::size_t k = 0; k < all.grains.size(); ++k) {
        sample_index[static_cast<std::size_t>(all.grains[k].grain)] = static_cast<std::uint32_t>(k);
        sample_mass[k] = all.grains[k].mass_kg;
    }
    bootstrap_waist_errors(c.waist, c.z_m, sample_mass, settings.seed, settings.waist_resamples,
                           [&](std::size_t first, std::size_t last, std::vector<PlaneRadii>& out) {
                               if (block >= planes.size()) {  // every plane's points still at hand: no second walk
                                   for (std::size_t k = first; k <= last; ++k)
                                       out.push_back(plane_radii(points[k], mass, sample_index));
                                   return;
                               }
                               std::vector<TrajectoryRecorder::PlanePoints> window;
                               paths.first_crossing_points(
                                   std::vector<double>(planes.begin() + static_cast<std::ptrdiff_t>(first),
                                                       planes.begin() + static_cast<std::ptrdiff_t>(last + 1)),
                                   window);
                               for (const TrajectoryRecorder::PlanePoints& p : window)
                                   out.push_back(plane_radii(p, mass, sample_index));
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
    r.work_plane = measure_planes(paths, all, settings, settings.keep_crossings ? &r.crossings : nullptr);
    if (settings.keep_crossings)
        for (std::int64_t g = 0; g < paths.grains(); ++g) r.grain_radius_m.push_back(paths.radius_m(g));
    r.caustic = caustic_of(paths, all, settings);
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
