#include "dedstream/observe/work_plane.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/random.hpp"

using namespace dedstream;
using namespace dedstream::observe;

namespace {

constexpr double sigma = 0.3e-3;  // per axis [m]
constexpr double grain_mass = 1.1e-10;

// A standard normal variate (Box-Muller, from the counter-based generator).
double normal(RandomGenerator& rng) {
    return std::sqrt(-2.0 * std::log(rng.uniform_open_zero())) * std::cos(2.0 * pi * rng.uniform());
}

struct Synthetic {
    std::vector<PlaneSample> crossings;
    std::vector<SampleGrain> sample;
};

// n grains; each crosses with probability `p_cross` at a 2-D Gaussian point
// about (x0, y0) of per-axis spread sigma; masses vary by `mass_spread`
// (uniformly, by that fraction), and as the cube of a diameter uniform in
// [smallest_diameter, 1] (of the largest) when that is below 1.
Synthetic gaussian_sample(std::size_t n, std::uint64_t seed, double p_cross = 1.0, double x0 = 0.0, double y0 = 0.0,
                          double mass_spread = 0.0, double smallest_diameter = 1.0) {
    RandomGenerator rng(seed, RandomStream::grain_placement);
    Synthetic s;
    for (std::size_t i = 0; i < n; ++i) {
        double m = grain_mass * (1.0 + mass_spread * (rng.uniform() - 0.5));
        if (smallest_diameter < 1.0) m *= std::pow(smallest_diameter + (1.0 - smallest_diameter) * rng.uniform(), 3);
        s.sample.push_back({static_cast<std::int64_t>(i), m});
        const double x = x0 + sigma * normal(rng), y = y0 + sigma * normal(rng);
        // Velocities: axial about 9 m/s, radial (about the axis) about 0.3 m/s outwards, tangential noise.
        const double vz = 9.0 + 0.5 * normal(rng), vr = 0.3 + 0.2 * normal(rng), vt = 0.2 * normal(rng);
        const double rho = std::hypot(x, y), ex = x / rho, ey = y / rho;
        if (rng.uniform() < p_cross)
            s.crossings.push_back({x, y, m, static_cast<std::int64_t>(i), vr * ex - vt * ey, vr * ey + vt * ex, vz});
    }
    return s;
}

WorkPlaneSettings settings(double rate = 7.2e6) {
    WorkPlaneSettings w;
    w.insertion_rate_per_s = rate;
    w.profile_bin_m = 0.02e-3;
    return w;
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }
double stddev(const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / (v.size() - 1));
}

}  // namespace

// A 2-D Gaussian spot: D4sigma = d86 = 1/e^2 diameter = 4 sigma, eta(D) =
// 1 - exp(-D^2 / (8 sigma^2)), q0 = flow / (2 pi sigma^2), to sampling error.
TEST(WorkPlane, AGaussianSpotHasItsClosedForms) {
    const Synthetic s = gaussian_sample(100000, 1);
    const WorkPlaneMeasures m = measure_work_plane(s.crossings, s.sample, settings());
    const PlaneValues& v = m.value;
    EXPECT_EQ(m.grains_crossing, 100000);
    EXPECT_DOUBLE_EQ(v.mass_fraction, 1.0);
    EXPECT_NEAR(v.centroid_x_m, 0.0, 4 * sigma / std::sqrt(1e5));
    EXPECT_NEAR(v.d4sigma_m, 4 * sigma, 0.01 * 4 * sigma);
    EXPECT_NEAR(v.d86_m, 4 * sigma * std::sqrt(2.0 * std::log(1 / (1 - 0.865))) / 2.0, 0.01 * 4 * sigma);
    EXPECT_NEAR(v.gauss_1e2_m, 4 * sigma, 0.01 * 4 * sigma);
    const double flow = 100000 * grain_mass / (100000 / 7.2e6);
    EXPECT_NEAR(v.peak_flux_kg_m2_s, flow / (2 * pi * sigma * sigma), 0.02 * flow / (2 * pi * sigma * sigma));
    const std::vector<double> diameters = settings().melt_pool_diameters_m;
    for (std::size_t k = 0; k < diameters.size(); ++k) {
        const double want = 1.0 - std::exp(-diameters[k] * diameters[k] / (8 * sigma * sigma));
        EXPECT_NEAR(v.catchment[k], want, 4 * std::sqrt(want * (1 - want) / 1e5) + 1e-12) << diameters[k];
    }
    // Mean flux over the d86 disc: 0.865 of the flow over its area.
    EXPECT_NEAR(v.mean_flux_kg_m2_s, 0.865 * flow / (pi * v.d86_m * v.d86_m / 4), 1e-9 * v.mean_flux_kg_m2_s);
}

// The profile's bins hold the crossing mass, and its fluxes are mass per area per second of insertion.
TEST(WorkPlane, TheProfileHoldsTheCrossingMass) {
    const Synthetic s = gaussian_sample(20000, 2);
    const WorkPlaneMeasures m = measure_work_plane(s.crossings, s.sample, settings());
    double mass = 0;
    std::int64_t grains = 0;
    const double duration = 20000 / 7.2e6;
    for (const RadialBin& b : m.profile) {
        mass += b.flux_kg_m2_s * pi * (b.r_outer_m * b.r_outer_m - b.r_inner_m * b.r_inner_m) * duration;
        grains += b.grains;
    }
    ASSERT_GT(m.profile.size(), 10u);
    EXPECT_NEAR(m.profile.back().r_outer_m, 1.5 * m.value.d4sigma_m, settings().profile_bin_m);
    // Out to 1.5 d4sigma = 6 sigma: all but exp(-18) of the mass.
    EXPECT_EQ(grains, 20000);
    EXPECT_NEAR(mass, 20000 * grain_mass, 1e-9 * 20000 * grain_mass);
}

// The fit recovers an exact Gaussian from its bin averages.
TEST(WorkPlane, TheGaussianFitRecoversExactBinAverages) {
    const double q0 = 250.0, w = 0.7e-3;
    std::vector<RadialBin> bins;
    for (int k = 0; k < 60; ++k) {
        const double a = k * 0.03e-3, b = (k + 1) * 0.03e-3;
        const double avg =
            q0 * w * w / 2 * (std::exp(-2 * a * a / (w * w)) - std::exp(-2 * b * b / (w * w))) / (b * b - a * a);
        bins.push_back({a, b, avg, 1});
    }
    std::vector<GaussianFit> sensitivity;
    const GaussianFit fit = fit_gaussian_profile(bins, 1.4e-3, 0.5e-3, &sensitivity);
    EXPECT_NEAR(fit.q0, q0, 1e-8 * q0);
    EXPECT_NEAR(fit.w_m, w, 1e-10 * w);
    // The linearised fit: scaling every flux by (1 + e) scales q0 by (1 + e), w not at all.
    double dq = 0, dw = 0;
    for (std::size_t k = 0; k < bins.size(); ++k) {
        dq += sensitivity[k].q0 * bins[k].flux_kg_m2_s;
        dw += sensitivity[k].w_m * bins[k].flux_kg_m2_s;
    }
    EXPECT_NEAR(dq, q0, 1e-6 * q0);
    EXPECT_NEAR(dw, 0.0, 1e-9 * w);
    // Bins beyond the fit radius do not count, and too few bins give no fit.
    EXPECT_EQ(sensitivity.back().q0, 0.0);
    EXPECT_TRUE(std::isnan(fit_gaussian_profile({bins[0]}, 1e-3, 0.5e-3).q0));
}

// The delta-method standard errors match the spread of the measures over
// independent samples (Monte Carlo, 1000 samples of 2000 grains, 70 %
// crossing): every measure within 10 % (the spread's own error is about 3 %;
// measured: within 5.5 %, the Gaussian fit's width the farthest). The masses
// are a powder's, the cube of a diameter uniform in 5..45 um (coefficient of
// variation 1.02), so that errors which ignored the weights would be 30 %
// too small.
TEST(WorkPlane, StandardErrorsMatchTheSpreadOverRepeatedSamples) {
    constexpr int repeats = 1000;
    std::vector<std::vector<double>> values, errors;
    auto flat = [](const PlaneValues& v) {
        std::vector<double> f = {v.mass_fraction, v.centroid_x_m, v.centroid_y_m,      v.d4sigma_m,
                                 v.d86_m,         v.gauss_1e2_m,  v.peak_flux_kg_m2_s, v.mean_flux_kg_m2_s};
        f.insert(f.end(), v.catchment.begin(), v.catchment.end());
        f.push_back(v.axial_velocity_m_s);
        f.push_back(v.radial_velocity_m_s);
        return f;
    };
    for (int r = 0; r < repeats; ++r) {
        const Synthetic s = gaussian_sample(2000, 100 + r, 0.7, 0.2e-3, -0.1e-3, 0.0, 5.0 / 45.0);
        const WorkPlaneMeasures m = measure_work_plane(s.crossings, s.sample, settings());
        values.push_back(flat(m.value));
        errors.push_back(flat(m.standard_error));
    }
    const char* names[] = {"mass_fraction", "centroid_x", "centroid_y",     "d4sigma",        "d86",
                           "gauss_1e2",     "peak_flux",  "mean_flux",      "eta(0.5)",       "eta(1)",
                           "eta(2)",        "eta(3)",     "axial_velocity", "radial_velocity"};
    for (std::size_t k = 0; k < values[0].size(); ++k) {
        std::vector<double> v, e;
        for (int r = 0; r < repeats; ++r) {
            v.push_back(values[r][k]);
            e.push_back(errors[r][k]);
        }
        const double spread = stddev(v), reported = mean(e);
        EXPECT_NEAR(reported / spread, 1.0, 0.1) << names[k] << ": reported " << reported << ", spread " << spread;
    }
}

// Paired differences: two runs of the same grains, of which a fifth moved in
// the second. The paired standard error matches the spread of the difference
// over repetitions, and is far below the unpaired one.
TEST(WorkPlane, PairedDifferencesHavePairedStandardErrors) {
    constexpr int repeats = 300;
    std::vector<double> d86, eta1, paired_d86, paired_eta1, unpaired_d86;
    WorkPlaneSettings w = settings();
    w.keep_influence = true;
    for (int r = 0; r < repeats; ++r) {
        const Synthetic a = gaussian_sample(2000, 1000 + r);
        Synthetic b = a;
        RandomGenerator rng(5000 + r, RandomStream::grain_placement);
        for (auto& c : b.crossings)
            if (rng.uniform() < 0.2) {  // moved towards the axis by a fifth of its distance
                c.x_m *= 0.8;
                c.y_m *= 0.8;
            }
        const WorkPlaneMeasures ma = measure_work_plane(a.crossings, a.sample, w);
        const WorkPlaneMeasures mb = measure_work_plane(b.crossings, b.sample, w);
        const PairedDifference d = paired_difference(mb, ma);
        d86.push_back(d.value.d86_m);
        eta1.push_back(d.value.catchment[1]);
        paired_d86.push_back(d.standard_error.d86_m);
        paired_eta1.push_back(d.standard_error.catchment[1]);
        unpaired_d86.push_back(std::hypot(ma.standard_error.d86_m, mb.standard_error.d86_m));
    }
    EXPECT_LT(mean(d86), 0.0);   // moving grains inwards narrows the spot
    EXPECT_GT(mean(eta1), 0.0);  // and the melt pool catches more
    EXPECT_NEAR(mean(paired_d86) / stddev(d86), 1.0, 0.25);
    EXPECT_NEAR(mean(paired_eta1) / stddev(eta1), 1.0, 0.2);
    EXPECT_LT(mean(paired_d86), 0.6 * mean(unpaired_d86));
    // Not over the same grains: refused.
    WorkPlaneMeasures other = measure_work_plane(gaussian_sample(10, 1).crossings, gaussian_sample(10, 1).sample, w);
    const Synthetic a = gaussian_sample(2000, 1);
    EXPECT_THROW(paired_difference(measure_work_plane(a.crossings, a.sample, w), other), std::invalid_argument);
}

// The caustic's spot size is the work plane's, for equal and for unequal masses.
TEST(WorkPlane, SpotSizeEqualsTheWorkPlanesD4sigmaAndD86) {
    for (double spread : {0.0, 0.8}) {
        for (std::size_t n : {1u, 2u, 7u, 1000u, 1001u, 4000u}) {
            const Synthetic s = gaussian_sample(n, 7 + n, 1.0, 1e-3, 2e-3, spread);
            const WorkPlaneMeasures m = measure_work_plane(s.crossings, s.sample, settings());
            const SpotSize spot = spot_size(s.crossings);
            EXPECT_NEAR(spot.d4sigma_m, m.value.d4sigma_m, 1e-12 * m.value.d4sigma_m + 1e-18) << n << " " << spread;
            EXPECT_EQ(spot.d86_m, m.value.d86_m) << n << " " << spread;
        }
    }
    // 1000 grains at the same mass: d86 is the 865th radius (0.865 n whole).
    Synthetic ring;
    for (int i = 0; i < 1000; ++i) {
        const double r = (i + 1) * 1e-6, a = 2.4 * i;
        ring.crossings.push_back({r * std::cos(a), r * std::sin(a), grain_mass, i});
        ring.sample.push_back({i, grain_mass});
    }
    // (the centroid is not exactly 0: compare with the spot computed about it)
    const SpotSize spot = spot_size(ring.crossings);
    EXPECT_EQ(spot.d86_m, measure_work_plane(ring.crossings, ring.sample, settings()).value.d86_m);
}

// The binned selection gives the k-th smallest exactly as std::nth_element does: every k, on values
// with ties, zeros, a far outlier (which crowds nearly all values into the first bin), all equal, all zero.
TEST(WorkPlane, KthSmallestEqualsNthElement) {
    RandomGenerator rng(11, RandomStream::grain_placement);
    std::vector<std::vector<double>> cases;
    std::vector<double> spread(3001);
    for (double& x : spread) x = std::pow(rng.uniform(), 3.0) * 1e-6;
    cases.push_back(spread);
    std::vector<double> ties(500);
    for (double& x : ties) x = std::floor(rng.uniform() * 7.0) * 1e-8;  // 7 distinct values, zero among them
    cases.push_back(ties);
    std::vector<double> outlier = spread;
    outlier[17] = 1.0;  // 10^6 times the others
    cases.push_back(outlier);
    cases.push_back(std::vector<double>(100, 2.5e-7));
    cases.push_back(std::vector<double>(50, 0.0));
    cases.push_back({3e-9});
    for (const auto& values : cases) {
        const double largest = *std::max_element(values.begin(), values.end());
        for (std::size_t k = 0; k < values.size(); k += 1 + values.size() / 200) {
            std::vector<double> sorted = values;
            std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
            EXPECT_EQ(kth_smallest_nonnegative(values, k, largest), sorted[k]) << values.size() << " k " << k;
        }
        const std::size_t last = values.size() - 1;
        EXPECT_EQ(kth_smallest_nonnegative(values, last, largest), largest);
        // A range below the largest (the values beyond share the last bin) or far above it: still exact.
        for (double range : {0.01 * largest, 0.5 * largest, 1e6 * largest, 0.0})
            for (std::size_t k : {std::size_t{0}, values.size() / 2, last}) {
                std::vector<double> sorted = values;
                std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
                EXPECT_EQ(kth_smallest_nonnegative(values, k, range), sorted[k]) << values.size() << " range " << range;
            }
    }
}

// The caustic's equal-mass spot (from bare points) is spot_size's, bit for bit.
TEST(WorkPlane, EqualMassSpotSizeIsSpotSizeBitForBit) {
    for (std::size_t n : {0u, 1u, 2u, 999u, 4000u}) {
        const Synthetic s = gaussian_sample(n, 40 + n, 1.0, -1e-3, 0.5e-3);
        const SpotSize a = spot_size(s.crossings);
        const SpotSize b = equal_mass_spot_size(s.crossings.size(), grain_mass, [&](std::size_t i) {
            return std::pair{s.crossings[i].x_m, s.crossings[i].y_m};
        });
        if (n == 0) {
            EXPECT_TRUE(std::isnan(a.d86_m) && std::isnan(b.d86_m));
            continue;
        }
        EXPECT_EQ(a.d86_m, b.d86_m) << n;
        EXPECT_EQ(a.d4sigma_m, b.d4sigma_m) << n;
    }
}

// No crossings: the measures are undefined (NaN), the mass fraction and catchments zero.
TEST(WorkPlane, NoCrossingsGiveUndefinedMeasures) {
    const Synthetic s = gaussian_sample(100, 3, 0.0);
    ASSERT_TRUE(s.crossings.empty());
    const WorkPlaneMeasures m = measure_work_plane(s.crossings, s.sample, settings());
    EXPECT_EQ(m.value.mass_fraction, 0.0);
    EXPECT_TRUE(std::isnan(m.value.d86_m));
    EXPECT_TRUE(std::isnan(m.value.d4sigma_m));
    EXPECT_TRUE(std::isnan(m.value.gauss_1e2_m));
    EXPECT_TRUE(std::isnan(m.standard_error.d86_m));
    EXPECT_EQ(m.value.catchment[1], 0.0);
    EXPECT_TRUE(m.profile.empty());
    EXPECT_EQ(m.undefined_reason, "no grain crosses the plane");
    EXPECT_TRUE(measure_work_plane(gaussian_sample(100, 3).crossings, gaussian_sample(100, 3).sample, settings())
                    .undefined_reason.empty());
}

// R^2 of the fit: 1 for exact bin averages, 1 - SS_res / SS_tot otherwise.
TEST(WorkPlane, TheGaussianFitsR2IsItsCoefficientOfDetermination) {
    std::vector<RadialBin> bins;
    const double q0 = 250.0, w = 0.7e-3;
    for (int k = 0; k < 40; ++k) {
        const double a = k * 0.03e-3, b = (k + 1) * 0.03e-3;
        bins.push_back(
            {a, b, q0 * w * w / 2 * (std::exp(-2 * a * a / (w * w)) - std::exp(-2 * b * b / (w * w))) / (b * b - a * a),
             1});
    }
    EXPECT_NEAR(fit_gaussian_profile(bins, 1.2e-3, 0.5e-3).r2, 1.0, 1e-12);
    // A flat profile plus a step: the fit's residual against the bins' own spread.
    std::vector<RadialBin> ring = bins;
    for (std::size_t k = 0; k < ring.size(); ++k) ring[k].flux_kg_m2_s = k >= 20 && k < 30 ? 100.0 : 10.0;
    const GaussianFit fit = fit_gaussian_profile(ring, 1.2e-3, 0.5e-3);
    double mean = 0, ss_tot = 0, ss_res = 0;
    for (const RadialBin& b : ring) mean += b.flux_kg_m2_s / 40.0;
    for (const RadialBin& b : ring) {
        const double a2 = b.r_inner_m * b.r_inner_m, b2 = b.r_outer_m * b.r_outer_m, w2 = fit.w_m * fit.w_m;
        const double model = fit.q0 * w2 * (std::exp(-2 * a2 / w2) - std::exp(-2 * b2 / w2)) / (2 * (b2 - a2));
        ss_tot += (b.flux_kg_m2_s - mean) * (b.flux_kg_m2_s - mean);
        ss_res += (model - b.flux_kg_m2_s) * (model - b.flux_kg_m2_s);
    }
    EXPECT_NEAR(fit.r2, 1.0 - ss_res / ss_tot, 1e-9);
    EXPECT_LT(fit.r2, poor_fit_r2);
}

// A ring of crossings is no Gaussian spot: its peak flux is the largest bin's
// (with the standard error of that bin's flux), a Gaussian spot's the fit's.
TEST(WorkPlane, ARingsPeakFluxIsItsLargestBins) {
    Synthetic gauss = gaussian_sample(20000, 11);
    const WorkPlaneMeasures g = measure_work_plane(gauss.crossings, gauss.sample, settings());
    EXPECT_GT(g.gauss_fit_r2, 0.95);
    EXPECT_FALSE(g.peak_from_largest_bin);

    Synthetic ring;
    RandomGenerator rng(5, RandomStream::grain_placement);
    for (std::int64_t i = 0; i < 20000; ++i) {
        const double r = 1.0e-3 + 0.05e-3 * normal(rng), phi = 2.0 * pi * rng.uniform();
        ring.sample.push_back({i, grain_mass});
        ring.crossings.push_back({r * std::cos(phi), r * std::sin(phi), grain_mass, i, 0.0, 0.0, 9.0});
    }
    const WorkPlaneMeasures m = measure_work_plane(ring.crossings, ring.sample, settings());
    EXPECT_LT(m.gauss_fit_r2, poor_fit_r2);
    ASSERT_TRUE(m.peak_from_largest_bin);
    double largest = 0;
    std::int64_t grains = 0;
    for (const RadialBin& b : m.profile)
        if (b.flux_kg_m2_s > largest) largest = b.flux_kg_m2_s, grains = b.grains;
    EXPECT_EQ(m.value.peak_flux_kg_m2_s, largest);
    ASSERT_GT(grains, 100);
    // Of N grains, n in the bin (multinomial): SE = flux sqrt((1 - n/N) / n).
    const double n = static_cast<double>(grains), N = 20000.0;
    EXPECT_NEAR(m.standard_error.peak_flux_kg_m2_s, largest * std::sqrt((1.0 - n / N) / n), 1e-9 * largest);
}

// The mean velocities are the crossing mass's: <v_z>, and the radial
// component about the nozzle axis (x v_x + y v_y) / sqrt(x^2 + y^2), written
// out here for three grains (one not crossing, one on the axis: radial 0).
TEST(WorkPlane, MeanVelocitiesAreMassWeightedOverTheCrossingGrains) {
    const std::vector<SampleGrain> sample = {{0, 1.0}, {1, 3.0}, {2, 2.0}, {3, 5.0}};
    const std::vector<PlaneSample> crossings = {
        {1e-3, 0.0, 1.0, 0, 0.5, 7.0, 8.0},    // radial +0.5
        {0.0, -2e-3, 3.0, 1, 1.0, 0.4, 10.0},  // radial -0.4
        {0.0, 0.0, 2.0, 2, 3.0, 3.0, 9.0},     // on the axis: radial 0
    };
    const WorkPlaneMeasures m = measure_work_plane(crossings, sample, settings());
    EXPECT_NEAR(m.value.axial_velocity_m_s, (1 * 8.0 + 3 * 10.0 + 2 * 9.0) / 6.0, 1e-12);
    EXPECT_NEAR(m.value.radial_velocity_m_s, (1 * 0.5 - 3 * 0.4 + 0.0) / 6.0, 1e-12);
    // Delta method: SE^2 = sum over crossing grains of (m_i (v_i - mean) / M)^2.
    const double mean_z = m.value.axial_velocity_m_s;
    const double se_z = std::sqrt(std::pow(1 * (8.0 - mean_z) / 6, 2) + std::pow(3 * (10.0 - mean_z) / 6, 2) +
                                  std::pow(2 * (9.0 - mean_z) / 6, 2));
    EXPECT_NEAR(m.standard_error.axial_velocity_m_s, se_z, 1e-12);
}

// The table of measures: in Measure's order (the influences are indexed by it),
// each name ending in its unit, each member a distinct field of PlaneValues.
TEST(WorkPlane, TheMeasureTableIsInTheEnumsOrderAndNamesItsUnits) {
    PlaneValues v;
    for (std::size_t k = 0; k < measure_count; ++k) {
        const MeasureInfo& m = plane_measures[k];
        EXPECT_EQ(static_cast<std::size_t>(m.id), k) << m.name;
        EXPECT_FALSE(m.description.empty()) << m.name;
        if (m.unit == "mm") {
            EXPECT_TRUE(m.name.ends_with("_mm")) << m.name;
        }
        v.*m.member = static_cast<double>(k + 1);
    }
    for (std::size_t k = 0; k < measure_count; ++k)
        EXPECT_EQ(value_of(v, plane_measures[k].id), static_cast<double>(k + 1)) << "a member used twice";
    EXPECT_DOUBLE_EQ(in_unit(v, Measure::d86), value_of(v, Measure::d86) / 1e-3);
}

namespace {

// The Gaussian fit as it was written before the bins' shared edges shared their exponentials: every bin's
// shape from two calls to exp of its own edges (the plain path the fit's fast one must equal).
GaussianFit plain_gaussian_fit(const std::vector<RadialBin>& bins, double fit_radius_m, double w_guess_m,
                               std::vector<GaussianFit>& sensitivity) {
    std::vector<std::size_t> used;
    for (std::size_t k = 0; k < bins.size(); ++k)
        if (bins[k].r_outer_m <= fit_radius_m * (1 + 1e-12)) used.push_back(k);
    sensitivity.assign(bins.size(), GaussianFit{0.0, 0.0});
    auto shape = [&](std::size_t k, double w, double* dg_dw) {
        const RadialBin& b = bins[k];
        const double a2 = b.r_inner_m * b.r_inner_m, b2 = b.r_outer_m * b.r_outer_m, w2 = w * w;
        const double ea = std::exp(-2.0 * a2 / w2), eb = std::exp(-2.0 * b2 / w2);
        if (dg_dw) *dg_dw = (2.0 * w * (ea - eb) + (4.0 / w) * (ea * a2 - eb * b2)) / (2.0 * (b2 - a2));
        return w2 * (ea - eb) / (2.0 * (b2 - a2));
    };
    auto residual = [&](double w, double& q0) {
        double gf = 0, gg = 0;
        std::vector<double> g(used.size());
        for (std::size_t u = 0; u < used.size(); ++u) {
            g[u] = shape(used[u], w, nullptr);
            gf += g[u] * bins[used[u]].flux_kg_m2_s;
            gg += g[u] * g[u];
        }
        q0 = gg > 0 ? gf / gg : 0.0;
        double r2 = 0;
        for (std::size_t u = 0; u < used.size(); ++u) {
            const double e = q0 * g[u] - bins[used[u]].flux_kg_m2_s;
            r2 += e * e;
        }
        return r2;
    };
    double w = w_guess_m, q0 = 0.0;
    double best = residual(w, q0);
    for (int iteration = 0; iteration < 100; ++iteration) {
        double jqq = 0, jqw = 0, jww = 0, rq = 0, rw = 0;
        for (const std::size_t k : used) {
            double dg = 0;
            const double g = shape(k, w, &dg);
            const double e = q0 * g - bins[k].flux_kg_m2_s;
            const double dw = q0 * dg;
            jqq += g * g;
            jqw += g * dw;
            jww += dw * dw;
            rq += g * e;
            rw += dw * e;
        }
        const double det = jqq * jww - jqw * jqw;
        if (!(det > 0)) break;
        double step = -(jqq * rw - jqw * rq) / det;
        bool moved = false, converged = false;
        for (int halving = 0; halving < 30 && !moved; ++halving, step *= 0.5) {
            if (!(w + step > 0)) continue;
            double q_new = 0;
            const double r = residual(w + step, q_new);
            if (r < best || step == 0.0) {
                moved = true;
                converged = std::abs(step) <= 1e-10 * w;
                w += step;
                q0 = q_new;
                best = r;
            }
        }
        if (!moved || converged) break;
    }
    double jqq = 0, jqw = 0, jww = 0;
    std::vector<std::pair<double, double>> j(used.size());
    for (std::size_t u = 0; u < used.size(); ++u) {
        double dg = 0;
        const double g = shape(used[u], w, &dg);
        j[u] = {g, q0 * dg};
        jqq += g * g;
        jqw += g * q0 * dg;
        jww += q0 * dg * q0 * dg;
    }
    const double det = jqq * jww - jqw * jqw;
    for (std::size_t u = 0; u < used.size() && det > 0; ++u)
        sensitivity[used[u]] = {(jww * j[u].first - jqw * j[u].second) / det,
                                (jqq * j[u].second - jqw * j[u].first) / det};
    double mean = 0;
    for (const std::size_t k : used) mean += bins[k].flux_kg_m2_s;
    mean /= static_cast<double>(used.size());
    double total = 0;
    for (const std::size_t k : used) total += (bins[k].flux_kg_m2_s - mean) * (bins[k].flux_kg_m2_s - mean);
    return {q0, w, total > 0 ? 1.0 - best / total : std::numeric_limits<double>::quiet_NaN()};
}

}  // namespace

// The fit shares the exponential of an edge between the two bins it bounds: the same fit, sensitivities and R^2
// to the last bit as the plain fit, on a noisy measured profile and on bins with a gap between them (where no
// edge is shared).
TEST(WorkPlane, TheGaussianFitsSharedEdgesChangeNoBit) {
    const Synthetic s = gaussian_sample(3000, 17);
    const WorkPlaneMeasures m = measure_work_plane(s.crossings, s.sample, settings());
    std::vector<RadialBin> gapped = m.profile;
    for (std::size_t k = 0; k < gapped.size(); k += 3)
        gapped[k].r_inner_m += 0.25 * (gapped[k].r_outer_m - gapped[k].r_inner_m);
    for (const std::vector<RadialBin>* bins : std::vector<const std::vector<RadialBin>*>{&m.profile, &gapped}) {
        ASSERT_GT(bins->size(), 10u);
        const double radius = m.value.d4sigma_m, guess = 0.5 * m.value.d4sigma_m;
        std::vector<GaussianFit> fast_sensitivity, plain_sensitivity;
        const GaussianFit fast = fit_gaussian_profile(*bins, radius, guess, &fast_sensitivity);
        const GaussianFit plain = plain_gaussian_fit(*bins, radius, guess, plain_sensitivity);
        EXPECT_EQ(fast.q0, plain.q0);
        EXPECT_EQ(fast.w_m, plain.w_m);
        EXPECT_EQ(fast.r2, plain.r2);
        ASSERT_EQ(fast_sensitivity.size(), plain_sensitivity.size());
        for (std::size_t k = 0; k < fast_sensitivity.size(); ++k) {
            EXPECT_EQ(fast_sensitivity[k].q0, plain_sensitivity[k].q0) << k;
            EXPECT_EQ(fast_sensitivity[k].w_m, plain_sensitivity[k].w_m) << k;
        }
    }
}
