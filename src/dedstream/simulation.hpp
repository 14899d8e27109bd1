#pragma once
// The library's front door: run one case and collect the paper's measurements.
// Front ends (CLI, sweeps, Python) call this; none of them touches an engine.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dedstream/engines/engine.hpp"
#include "dedstream/model/case.hpp"
#include "dedstream/observe/camera.hpp"
#include "dedstream/observe/events.hpp"
#include "dedstream/observe/laser_report.hpp"
#include "dedstream/observe/stream_report.hpp"
#include "dedstream/observe/substrate_report.hpp"

namespace dedstream {

class SlabStore;  // slabs.hpp

// Bumped whenever a change to the engines can change results, so that stored
// sweep points from an older revision are run again instead of reused.
// 2: the fast engine keeps spins through free flight; 3: simultaneous touches
// taken in the order of grain ids, defaults exactly value * unit (one ulp);
// 4: summaries gain the work plane, caustic, steady state (the paper's
// numbers unchanged, but stored points without them must be run again);
// 5: work-plane measures gain the grains' mean axial and radial velocities
// (every earlier number unchanged; tests/golden does not digest work_plane).
// 6: the caustic's waist is the parabola's vertex about the smallest d86,
// with bootstrap errors and waist_outside_domain (was the grid plane).
// 7: the jets combine by momentum flux (Reichardt) and turn above a work piece
// (stagnation flow), their potential core is 3 outlet diameters (was 5):
// every gas.model = "jets" result changes. A plane at the work piece is
// measured where the grains land on it; a work-plane profile that is no
// Gaussian spot (R² of the fit below 0.9) reports the largest bin's flux as
// its peak.
// 8: the camera's widths gain their jackknife standard errors
// (camera.width14_standard_error_mm; every earlier number unchanged, but
// stored points without them would leave the sweep's column and the
// calibration's model errors empty).
// 9: the laser's measures gain their jackknife standard errors
// (laser.attenuation_standard_error and its kin; every earlier number
// unchanged, but stored points without them would leave the sweep's
// laser_*_se columns empty).
inline constexpr int results_revision = 9;

struct StandoffResult {
    double standoff_m = 0.0;
    std::int64_t collided_grains = 0;
    double fraction = 0.0;
    double standard_error = 0.0;  // sqrt(2 f (1 - f) / G): docs/theory/statistics.md
};

// One size class of a polydisperse powder (observe.size_classes_um): its
// grains' share and every measure over them alone.
struct SizeClassResult {
    double d_lo_m = 0.0, d_hi_m = 0.0;  // diameters; the outer ends are the powder's range
    std::int64_t grains = 0;
    double number_fraction = 0.0, mass_fraction = 0.0;  // of the inserted grains
    std::vector<StandoffResult> standoffs;              // collided fraction over the class's grains
    double mean_rebound_deg = 0.0;                      // NaN without contacts
    std::int64_t rebounds = 0;
    double mean_slip_ratio = 0.0;                  // the class's mean launch speed / the carrier gas's
    std::vector<observe::PlaneReport> work_plane;  // per stand-off (when the work plane is measured)
};

// How strongly the powder would push the gas it rides in, at the outlets (the
// model's gas is one-way: above one_way_coupling_limit the gas would be
// carried by the powder, which the model leaves out).
inline constexpr double one_way_coupling_limit = 0.1;
struct Coupling {
    double mass_loading = 0.0;    // powder mass flow / carrier gas mass flow
    double momentum_ratio = 0.0;  // powder / carrier gas momentum flux
};

struct RunResult {
    model::Case case_;
    std::string engine;
    engines::RunStats stats;
    std::vector<StandoffResult> standoffs;
    std::int64_t contacts = 0;
    std::int64_t contacts_ended_by_exit = 0;
    double mean_rebound_deg = 0.0;  // NaN without contacts
    // Its standard error: the angles' standard deviation over sqrt(contacts),
    // a contact's two angles counted as one sample (they are correlated). NaN
    // below two contacts.
    double rebound_standard_error_deg = 0.0;
    double wall_seconds = 0.0;
    // Derived inflow quantities, for the report.
    double grain_speed_m_s = 0.0;
    double insertion_rate_per_s = 0.0;
    double carrier_gas_speed_m_s = 0.0;  // v_g at the outlets
    double mean_slip_ratio = 0.0;        // the grains' mean launch speed / v_g
    Coupling coupling;
    std::vector<observe::ContactRecord> contact_log;  // filled when requested
    // Where the powder lands: work-plane measures per stand-off, the caustic,
    // the steady-state window's values (and the crossings, when requested).
    observe::StreamReport stream;
    // With observe.collision_effect: the same inflow without contacts, and
    // the difference (with contacts - without) of every work-plane measure.
    struct CollisionEffect {
        observe::StreamReport without_contacts;
        std::vector<observe::PairedDifference> work_plane;    // per stand-off
        std::vector<observe::PairedDifference> steady_state;  // per stand-off, when the window has grains
    };
    std::optional<CollisionEffect> collision_effect;
    // Per size class (empty for a mono powder).
    std::vector<SizeClassResult> size_classes;
    // With a work piece (substrate.standoff_mm > 0): where the powder went at it.
    std::optional<observe::SubstrateReport> substrate;
    // With the "camera" output: the time-averaged side view and its widths
    // at the caustic's planes (docs/guide/camera.md).
    std::optional<observe::CameraImage> camera;
    // With a laser (laser.power_w > 0): its attenuation, the grains' heating, the energy budget.
    std::optional<observe::LaserReport> laser;
};

struct RunOptions {
    bool keep_contacts = true;
    bool keep_crossings = false;  // every grain's crossing of each stand-off plane (RunResult::stream)
    bool keep_influence = false;  // every grain's influence on the work-plane measures (paired differences)
    // Record every grain's path and measure the work plane, caustic and steady
    // state (off: the paper's numbers only, e.g. to time the observers' cost).
    bool work_plane = true;
    engines::ProgressSink* progress = nullptr;
    std::vector<observe::Observer*> observers;  // more observers (outputs, tests), not owned
    inflow::GrainSupply* supply = nullptr;      // grains from elsewhere than the case's inflow
    engines::Engine* engine = nullptr;          // instead of run.engine's (tests, benchmarks)
    const SlabStore* slab_store = nullptr;      // with run.slab_grains: finished slabs kept there (resumable)
};

// With run.slab_grains > 0 the run is cut into time slabs (slabs.hpp).
RunResult run_case(const model::Case& c, const RunOptions& options = {});

namespace detail {
// The standard error of the mean of `values` with `samples` independent
// samples among them; NaN below two.
double mean_standard_error(const std::vector<double>& values, std::int64_t samples);
}  // namespace detail

// The caustic's planes: every observe.caustic_step_mm from the first plane
// below the outlet discs (the highest spawn point, spawn_height_m above
// z = 0: a run's inflow::ResolvedStream holds it) to the domain depth.
std::vector<double> caustic_planes_m(const model::Case& c, double spawn_height_m);
std::vector<double> caustic_planes_m(const model::Case& c);

}  // namespace dedstream
