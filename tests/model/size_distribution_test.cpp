#include "dedstream/model/size_distribution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "dedstream/contact/contact_law.hpp"
#include "dedstream/core/constants.hpp"
#include "dedstream/engines/time_stepper.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/model/presets.hpp"

using namespace dedstream;

namespace {

constexpr double um = units::um;

std::vector<double> sample_diameters(const model::SizeDistribution& s, int n, std::uint64_t seed = 7) {
    std::vector<double> d;
    d.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        RandomGenerator rng(seed, RandomStream::grain_size, static_cast<std::uint64_t>(i));
        d.push_back(2.0 * s.sample_radius_m(rng));
    }
    std::sort(d.begin(), d.end());
    return d;
}

// The volume-weighted quantile of sorted diameters and its standard error by
// the delta method: SE = sqrt(sum w_i^2 (1{d_i <= q} - p)^2) / (sum w_i f_v(q)),
// f_v the volume density at q (of the exact distribution).
struct Quantile {
    double value, standard_error;
};
Quantile volume_quantile(const std::vector<double>& sorted, double p, const model::SizeDistribution& s) {
    double total = 0.0;
    for (double d : sorted) total += d * d * d;
    double below = 0.0, q = sorted.back();
    for (double d : sorted) {
        below += d * d * d;
        if (below >= p * total) {
            q = d;
            break;
        }
    }
    double var = 0.0;
    for (double d : sorted) {
        const double w = d * d * d, e = (d <= q ? 1.0 : 0.0) - p;
        var += w * w * e * e;
    }
    const double h = 1e-3 * q;
    const double density = (s.volume_cdf(q + h) - s.volume_cdf(q - h)) / (2 * h);
    return {q, std::sqrt(var) / (total * density)};
}

model::Case lognormal_case() {
    model::Case c = model::default_case();
    c.powder.size_distribution = model::SizeDistributionKind::lognormal;
    c.powder.d10_m = 20 * um;
    c.powder.d50_m = 32 * um;
    c.powder.d90_m = 45 * um;
    return c;
}

}  // namespace

TEST(NormalQuantile, InvertsTheCdf) {
    for (double p : {1e-12, 1e-6, 0.01, 0.02425, 0.1, 0.3, 0.5, 0.77, 0.9, 0.97575, 0.999, 1 - 1e-9})
        EXPECT_NEAR(model::normal_cdf(model::normal_quantile(p)) / p, 1.0, 1e-13) << p;
    EXPECT_NEAR(model::normal_quantile(0.9), 1.2815515655446004, 1e-14);
}

TEST(MonoPowder, DrawsNothingAndKeepsThePapersMass) {
    const model::Powder p = model::default_case().powder;
    const auto s = model::SizeDistribution::of(p);
    EXPECT_TRUE(s.is_mono());
    RandomGenerator a(1, RandomStream::grain_size), b(1, RandomStream::grain_size);
    EXPECT_EQ(s.sample_radius_m(a), p.radius_m);
    EXPECT_EQ(a.next_u64(), b.next_u64());  // no draw consumed
    EXPECT_EQ(s.mean_mass_kg(8170.0), sphere_mass_kg(8170.0, p.radius_m));
    EXPECT_TRUE(s.default_class_edges_m().empty());
}

// A certificate's D10/D50/D90 come back from 10^5 sampled grains, weighted by
// volume: within four standard errors of the truncated distribution's exact
// values, and those within 3 % of the request (the truncation to the 1st-99th
// volume percentiles moves them a little).
TEST(LognormalPowder, SampledVolumeWeightedDValuesMatchTheRequest) {
    const auto s = model::SizeDistribution::of(lognormal_case().powder);
    ASSERT_FALSE(s.is_mono());
    const std::vector<double> d = sample_diameters(s, 100000);
    const double request[] = {20 * um, 32 * um, 45 * um};
    const double p[] = {0.1, 0.5, 0.9};
    for (int k = 0; k < 3; ++k) {
        const Quantile q = volume_quantile(d, p[k], s);
        const double exact = s.volume_quantile_m(p[k]);
        EXPECT_LT(q.standard_error / exact, 0.01) << p[k];
        EXPECT_NEAR(q.value, exact, 4 * q.standard_error) << "D" << 100 * p[k];
        EXPECT_NEAR(exact / request[k], 1.0, 0.03) << "D" << 100 * p[k];
    }
    // Truncation: every grain within [d_min, d_max] = D50 exp(-/+2.326 sigma).
    const double s_lo = std::log(32.0 / 20.0) / 1.2816, s_hi = std::log(45.0 / 32.0) / 1.2816;
    EXPECT_NEAR(2 * s.min_radius_m() / (32 * um * std::exp(-2.326 * s_lo)), 1.0, 1e-14);
    EXPECT_NEAR(2 * s.max_radius_m() / (32 * um * std::exp(2.326 * s_hi)), 1.0, 1e-14);
    EXPECT_GE(d.front(), 2 * s.min_radius_m());
    EXPECT_LE(d.back(), 2 * s.max_radius_m());
}

// The exact volume quantiles in closed form. The volume distribution is a
// normal in ln d split at D50 (sigma_lo below, sigma_hi above, half the volume
// each) cut at z = -/+2.326 on either side: both halves lose the same tail
// share, so the truncated CDF in either half is (Phi(z) - Phi(-2.326)) /
// (Phi(2.326) - Phi(-2.326)) with z = ln(d / D50) / sigma_half, and
// D_p = D50 exp(sigma_half Phi^-1(lo + (hi - lo) p)), lo/hi = Phi(-/+2.326).
TEST(LognormalPowder, VolumeQuantilesAreTheTruncatedSplitLognormals) {
    const auto s = model::SizeDistribution::of(lognormal_case().powder);
    const double s_lo = std::log(32.0 / 20.0) / 1.2816, s_hi = std::log(45.0 / 32.0) / 1.2816;
    const auto phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
    const double lo = phi(-2.326), hi = phi(2.326);
    for (double p : {0.0, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 1.0}) {
        const double z = model::normal_quantile(lo + (hi - lo) * p);
        const double expected = 32 * um * std::exp((p < 0.5 ? s_lo : s_hi) * z);
        EXPECT_NEAR(s.volume_quantile_m(p) / expected, 1.0, 1e-12) << "D" << 100 * p;
        EXPECT_NEAR(s.volume_cdf(expected), p, 1e-12) << "D" << 100 * p;
    }
}

// Hatch-Choate: for one sigma the number median is D50 exp(-3 sigma^2).
// (Without truncation to speak of: d_min, d_max far out.)
TEST(LognormalPowder, NumberMedianIsHatchChoate) {
    const double sigma = std::log(1.5) / 1.2816;
    const auto s = model::SizeDistribution::lognormal(30 * um / 1.5, 30 * um, 30 * um * 1.5, 0.1 * um, 9000 * um);
    EXPECT_NEAR(s.number_cdf(30 * um * std::exp(-3 * sigma * sigma)), 0.5, 1e-9);
    EXPECT_NEAR(s.volume_cdf(30 * um), 0.5, 1e-9);
    // <d^3>_N = D50^3 exp(-4.5 sigma^2) for a plain lognormal volume distribution.
    EXPECT_NEAR(s.mean_cubed_diameter_m3() / (std::pow(30 * um, 3) * std::exp(-4.5 * sigma * sigma)), 1.0, 1e-9);
}

// One class from a to b with the cumulative volume linear in ln d: the volume
// density per d is 1/(d ln(b/a)), the number density ~ d^-4, so
// F_N(d) = (a^-3 - d^-3) / (a^-3 - b^-3) and <d^3>_N = 3 ln(b/a) / (a^-3 - b^-3).
TEST(TablePowder, NumberVolumeConversionHasItsClosedForm) {
    const double a = 20 * um, b = 60 * um;
    const auto s = model::SizeDistribution::table({a, b}, {0.0, 100.0});
    const double A = std::pow(a, -3), B = std::pow(b, -3);
    for (double d : {20.0, 25.0, 30.0, 41.0, 59.0})
        EXPECT_NEAR(s.number_cdf(d * um), (A - std::pow(d * um, -3)) / (A - B), 1e-12) << d;
    EXPECT_NEAR(s.volume_cdf(30 * um), std::log(1.5) / std::log(3.0), 1e-12);
    EXPECT_NEAR(s.volume_quantile_m(0.5), std::sqrt(a * b), 1e-12 * b);
    EXPECT_NEAR(s.mean_cubed_diameter_m3() / (3 * std::log(b / a) / (A - B)), 1.0, 1e-12);
    // Sampled grains follow F_N: Kolmogorov-Smirnov at the 0.1 % level.
    const std::vector<double> d = sample_diameters(s, 100000, 3);
    double ks = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) {
        const double F = (A - std::pow(d[i], -3)) / (A - B);
        ks = std::max(
            {ks, std::abs(F - static_cast<double>(i) / d.size()), std::abs(F - static_cast<double>(i + 1) / d.size())});
    }
    EXPECT_LT(ks, 1.95 / std::sqrt(static_cast<double>(d.size())));
}

// A table of several classes: empty classes at the ends are no grain's size,
// the volume shares are the table's, the D-values interpolate in ln d.
TEST(TablePowder, ClassesAndRangeAreTheTables) {
    const auto s = model::SizeDistribution::table({10 * um, 15 * um, 20 * um, 30 * um, 45 * um, 60 * um},
                                                  {0.0, 0.0, 10.0, 60.0, 100.0, 100.0});
    EXPECT_NEAR(2 * s.min_radius_m(), 15 * um, 1e-12 * um);
    EXPECT_NEAR(2 * s.max_radius_m(), 45 * um, 1e-12 * um);
    EXPECT_NEAR(s.volume_cdf(30 * um), 0.6, 1e-12);
    EXPECT_NEAR(s.volume_quantile_m(0.1), 20 * um, 1e-9 * um);
    EXPECT_NEAR(s.volume_quantile_m(0.35), 20 * um * std::pow(1.5, 0.5), 1e-9 * um);
    const auto edges = s.default_class_edges_m();
    ASSERT_EQ(edges.size(), 3u);
    EXPECT_NEAR(edges[1], s.volume_quantile_m(0.5), 1e-18);
}

// N_dot = m_dot / <m>, <m> over the number distribution: the sampled grains'
// mean mass, and (independently) 1 / sum over thin classes of volume share / m.
TEST(LognormalPowder, InsertionRateIsFromTheNumberMeanMass) {
    const model::Case c = lognormal_case();
    const auto s = model::SizeDistribution::of(c.powder);
    const double rho = c.powder.density_kg_m3;
    double inverse = 0.0;  // sum dV / m(d): grains per unit mass
    const int n = 20000;
    const double lo = std::log(2 * s.min_radius_m()), hi = std::log(2 * s.max_radius_m());
    for (int k = 0; k < n; ++k) {
        const double d0 = std::exp(lo + (hi - lo) * k / n), d1 = std::exp(lo + (hi - lo) * (k + 1) / n);
        const double dm = std::sqrt(d0 * d1);
        inverse += (s.volume_cdf(d1) - s.volume_cdf(d0)) / (rho * pi / 6 * dm * dm * dm);
    }
    const double mean_mass = 1.0 / inverse;
    EXPECT_NEAR(s.mean_mass_kg(rho) / mean_mass, 1.0, 1e-5);
    EXPECT_NEAR(inflow::insertion_rate_per_s(c.powder, c.process), c.process.deposition_rate_kg_s / mean_mass,
                1e-5 * c.process.deposition_rate_kg_s / mean_mass);
    const std::vector<double> d = sample_diameters(s, 100000);
    double sum = 0.0, sum2 = 0.0;
    for (double x : d) {
        const double m = rho * pi / 6 * x * x * x;
        sum += m;
        sum2 += m * m;
    }
    const double mean = sum / d.size(), se = std::sqrt((sum2 / d.size() - mean * mean) / d.size());
    EXPECT_NEAR(mean, s.mean_mass_kg(rho), 4 * se);
    // Much more than a D50 grain's mass would give: the fine grains dominate the count.
    EXPECT_GT(inflow::insertion_rate_per_s(c.powder, c.process),
              1.5 * c.process.deposition_rate_kg_s / sphere_mass_kg(rho, 16 * um));
}

// dt = f r_min sqrt(rho / E) with r_min the smallest grain the distribution allows.
TEST(LognormalPowder, TimeStepIsTheSmallestGrains) {
    model::Case c = lognormal_case();
    c.run.timestep_factor = 0.5;
    const double s_lo = std::log(32.0 / 20.0) / 1.2816;
    const double r_min = 0.5 * 32 * um * std::exp(-2.326 * s_lo);
    const double want = 0.5 * r_min * std::sqrt(c.powder.density_kg_m3 / c.powder.youngs_modulus_pa);
    EXPECT_NEAR(contact::time_step_s(c) / want, 1.0, 1e-14);
    EXPECT_EQ(engines::stepper_config(c).timestep_s, contact::time_step_s(c));
    c.powder.d_min_m = 12 * um;
    EXPECT_NEAR(contact::time_step_s(c) / (0.5 * 6 * um * std::sqrt(8170.0 / 208e9)), 1.0, 1e-14);
    EXPECT_NEAR(engines::stepper_config(c).max_radius_m, model::SizeDistribution::of(c.powder).max_radius_m(), 0);
}

// Each grain's radius is its own draw (seed, grain): the same whoever asks, in any order.
TEST(LognormalPowder, EveryGrainsRadiusIsItsOwnDraw) {
    model::Case c = lognormal_case();
    c.powder.grains = 300;
    const auto s = model::SizeDistribution::of(c.powder);
    inflow::InflowSource source(c);
    std::vector<double> radii;
    while (auto g = source.next()) radii.push_back(g->radius_m);
    for (std::size_t i = radii.size(); i-- > 0;) {
        RandomGenerator rng(c.run.seed, RandomStream::grain_size, i);
        EXPECT_EQ(radii[i], s.sample_radius_m(rng)) << i;
    }
    EXPECT_NE(*std::min_element(radii.begin(), radii.end()), *std::max_element(radii.begin(), radii.end()));
}
