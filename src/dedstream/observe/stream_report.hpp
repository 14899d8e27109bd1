#pragma once
// The work-plane results of a run (docs/theory/work-plane.md#plane-measures), assembled after it from the
// recorded paths: the measures at every stand-off plane, for the whole batch
// and for its steady-state window, and the caustic (d86 and d4sigma against z)
// with its waist.
#include <cstdint>
#include <limits>
#include <vector>

#include "dedstream/observe/measurements.hpp"
#include "dedstream/observe/substrate_report.hpp"
#include "dedstream/observe/trajectories.hpp"
#include "dedstream/observe/waist.hpp"
#include "dedstream/observe/work_plane.hpp"

namespace dedstream::observe {

struct PlaneReport {
    double z_m = 0.0;
    WorkPlaneMeasures measures;
};

struct CausticReport {
    std::vector<double> z_m, d4sigma_m, d86_m;
    Waist waist;  // the parabola's vertex about the smallest d86, with bootstrap errors (waist.hpp)
};

struct SteadyStateReport {
    double window_begin_s = 0.0, window_end_s = 0.0;  // grains entered in [begin, end]
    double flight_time_s = 0.0;                       // T_f
    std::int64_t grains = 0;                          // in the window; 0: the batch is too short
    std::vector<std::int64_t> collided_grains;        // per stand-off
    std::vector<double> collided_fraction, standard_error;
    std::vector<PlaneReport> work_plane;  // per stand-off
};

// One stand-off's measures split by collision: the grains that collided
// before the plane (a contact at z <= s) and those that never did.
struct CollisionSplit {
    WorkPlaneMeasures collided, never_collided;
};

struct StreamReport {
    std::vector<PlaneReport> work_plane;          // per stand-off, the whole batch
    std::vector<CollisionSplit> collision_split;  // per stand-off, when asked for
    CausticReport caustic;
    SteadyStateReport steady_state;
    std::vector<std::vector<Crossing>> crossings;            // per stand-off, when kept
    std::vector<double> grain_radius_m;                      // per grain, when crossings are kept
    std::vector<std::vector<PlaneReport>> class_work_plane;  // per size class, per stand-off
    double radius_of(std::int64_t grain) const { return grain_radius_m[static_cast<std::size_t>(grain)]; }
};

struct StreamReportSettings {
    std::vector<double> standoffs_m;
    std::vector<double> caustic_planes_m;
    WorkPlaneSettings work_plane;
    double flight_time_s = 0.0;  // T_f of the steady-state window
    double density_kg_m3 = 0.0;
    bool keep_crossings = false;
    // Size classes: each grain's class (-1: none) and their number (0: none).
    const std::vector<int>* grain_class = nullptr;
    std::size_t classes = 0;
    bool split_by_collision = false;
    // A work piece at z = wall_z_m: the plane there is measured on the grains'
    // first landings on it (in increasing grain order), planes behind it have
    // no crossings.
    const std::vector<Landing>* wall_landings = nullptr;
    double wall_z_m = std::numeric_limits<double>::infinity();
    std::uint64_t seed = 1;     // the run's: the waist's bootstrap draws from it
    int waist_resamples = 200;  // the waist's bootstrap (0: no errors)
};

// From this many grains on, the report shares its caustic and stand-offs with
// the helper thread (core/helper_thread.hpp) when more than one thread is
// allowed. Below it, in a fresh process, the helper's start and its first
// touches of memory cost what sharing saves: the 1000-grain case as a whole
// process took the same time or longer with it (bench/small_runs --runs 21
// --dedstream B, each build in turn: 14.1 ms against 13.5), with 12 % more
// CPU; 5000 grains took 2-4 % less, 10^4 grains 4 % less
// (docs/notes/2026-12-25-report-on-two-threads.md).
inline constexpr std::size_t shared_report_min_grains = 4000;

// `paths` must have been finish()ed.
StreamReport make_stream_report(const TrajectoryRecorder& paths, const CollidedFraction& collided,
                                const StreamReportSettings& settings);

}  // namespace dedstream::observe
