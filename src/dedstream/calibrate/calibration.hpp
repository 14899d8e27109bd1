#pragma once
// Calibration: the case keys that make dedstream's stream match what a user
// measured of their nozzle (dedstream calibrate, dedstream.calibrate).
//
// It minimises chi2 = sum_k ((model_k - value_k) / sigma_k)^2 over the fitted
// keys within their bounds, sigma_k^2 = the measurement's standard error^2 +
// the model's own (each measure's standard error as the run reports it).
// Every evaluation is a run of the case with the trial values and the same
// seed (common random numbers: the grains' draws stay the same, so chi2 is a
// deterministic function of the keys and its Monte-Carlo roughness is far
// below the scale of the standard errors), by NLopt's BOBYQA (bounded,
// derivative-free: quadratic models over a trust region whose final radius is
// kept above that roughness). The keys' standard errors come from chi2's
// curvature at the minimum, cov = 2 H^-1, H by finite differences whose step
// makes chi2 rise by about 2 to 12 (above the roughness); a second fit
// from another seed says how far the Monte-Carlo noise of the model alone
// moves the result.
//
// The values are set through the key schema (io::assign_key + build_case), so
// every value is checked as a case file's would be; the measured planes
// become the evaluations' stand-offs and the catchments' diameters their
// melt pools (the calibrated case keeps the user's).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "dedstream/calibrate/measured_file.hpp"
#include "dedstream/io/key_schema.hpp"
#include "dedstream/io/toml.hpp"
#include "dedstream/model/case.hpp"

namespace dedstream::calibrate {

// One fitted key and its bounds, in the key's unit.
struct FitKey {
    std::string key;
    double lo = 0.0, hi = 0.0;
};

// "KEY=LO:HI" -> FitKey; CaseError for an unknown key, a key that is not a
// number (integers, choices, lists and texts cannot vary continuously), a key
// with no effect in the case, LO >= HI, or LO or HI outside the key's range.
FitKey parse_fit(std::string_view text, const model::Case& c);

// What the calibration reports as it goes (stderr in the CLI).
struct Progress {
    std::string_view stage;  // "fit", "curvature", "second seed"
    int evaluation = 0;      // counted over all stages
    double chi2 = 0.0;
    std::vector<double> values;  // the trial's values of the fitted keys
};

struct Settings {
    std::uint64_t seed = 1;        // every evaluation's run.seed (common random numbers)
    std::uint64_t check_seed = 2;  // the second-seed check's
    bool second_seed = true;
    int max_evaluations = 200;  // of the fit (and again of the second one)
    double x_tolerance = 1e-3;  // the fit stops when a step moves no key by more than this x its range
    std::function<void(const Progress&)> progress;
};

// One measurement against the model at the fitted values.
struct Residual {
    Measurement measured;
    double model = 0.0, model_standard_error = 0.0;
    double sigma = 0.0;  // sqrt(measured SE^2 + model SE^2)
    double pull = 0.0;   // (model - value) / sigma
};

struct FittedKey {
    FitKey fit;
    double value = 0.0;
    double standard_error = 0.0;  // NaN when the curvature is not positive definite
    bool at_bound = false;        // the minimum lies on LO or HI
};

struct SecondSeed {
    std::uint64_t seed = 0;
    std::vector<double> values;
    double chi2 = 0.0;
    int evaluations = 0;
};

struct Calibration {
    std::vector<FittedKey> fitted;
    double chi2 = 0.0;
    int dof = 0;  // measurements - fitted keys
    std::vector<Residual> residuals;
    std::uint64_t seed = 0;
    std::string algorithm;     // NLopt's name
    std::string stopped;       // why the fit stopped: "converged", "max_evaluations"
    int fit_evaluations = 0;   // of the fit itself
    int evaluations = 0;       // all of them: fit, curvature, second seed
    std::string curvature;     // "hessian" or "gauss_newton" (when the Hessian was not positive definite)
    std::vector<double> step;  // the finite-difference step per key
    // Per key: halving the step did not shrink chi2's rise as a parabola's would (roughness at the minimum,
    // typical of a misfit: chi2_per_dof well above 1), so the step before the halving was kept.
    std::vector<bool> rough_curvature;
    std::vector<std::vector<double>> hessian, covariance;
    std::optional<SecondSeed> second_seed;
    double wall_seconds = 0.0;
    model::Case calibrated;  // the user's case with the fitted values
};

// The problem: the user's case (file and --set, as a TOML table), the
// measurements and the keys to fit.
struct Problem {
    toml::table table;
    std::vector<Measurement> measured;
    std::vector<FitKey> fits;
};

Calibration calibrate(const Problem& problem, const Settings& settings);

// The model's value and standard error of each measurement for a case (one
// run of it, with the measured planes as stand-offs): what chi2 compares.
struct ModelValue {
    double value = 0.0, standard_error = 0.0;
};
std::vector<ModelValue> model_values(const Problem& problem, const std::vector<double>& values, std::uint64_t seed);

// A camera width from a summary's camera section (`camera.width14_mm`: {z:
// width} at the caustic planes), linear between the planes about z_mm; its
// standard error from `camera.width14_standard_error_mm` when the summary
// has one (else 0). nullopt when the summary has no camera widths.
std::optional<ModelValue> camera_width(const nlohmann::ordered_json& summary, double z_mm);

// The command line's and Python's request: files and options as given.
struct Request {
    std::string case_file;          // empty: the built-in default case
    std::vector<std::string> sets;  // "section.key=VALUE"
    std::string measured_file;
    std::vector<std::string> fits;    // "KEY=LO:HI"
    std::vector<std::int64_t> seeds;  // none: run.seed and run.seed + 1; one: no second-seed check
    std::optional<std::filesystem::path> out;
    int max_evaluations = 200;
};
// Reads and checks everything before any run (CaseError otherwise).
struct Prepared {
    Problem problem;
    Settings settings;
    std::optional<std::filesystem::path> out;
};
Prepared prepare(const Request& request);

nlohmann::ordered_json calibration_json(const Calibration& c);
// DIR/calibration.json and DIR/case.toml (the calibrated case, as a run directory writes it).
void write_calibration(const std::filesystem::path& dir, const Calibration& c);

}  // namespace dedstream::calibrate
