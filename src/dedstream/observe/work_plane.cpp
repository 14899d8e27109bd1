#include "dedstream/observe/work_plane.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "dedstream/core/constants.hpp"

namespace dedstream::observe {

const std::array<MeasureInfo, measure_count> plane_measures = {{
    {Measure::mass_fraction, "mass_fraction", "", 1.0, &PlaneValues::mass_fraction,
     "the crossing mass / the inserted mass", -1, "mass", 3},
    {Measure::centroid_x, "centroid_mm", "mm", units::mm, &PlaneValues::centroid_x_m,
     "the mass-weighted mean crossing point, x", 0},
    {Measure::centroid_y, "centroid_mm", "mm", units::mm, &PlaneValues::centroid_y_m,
     "the mass-weighted mean crossing point, y", 1},
    {Measure::d4sigma, "d4sigma_mm", "mm", units::mm, &PlaneValues::d4sigma_m,
     "2 sqrt(2) sqrt(<r^2>), r about the centroid (ISO 11146, circular form)", -1, "d4sigma", 3},
    {Measure::d86, "d86_mm", "mm", units::mm, &PlaneValues::d86_m,
     "the diameter of the centroid-centred disc holding 86.5 % of the crossing mass", -1, "d86", 3, true},
    {Measure::gauss_1e2, "gauss_1e2_mm", "mm", units::mm, &PlaneValues::gauss_1e2_m,
     "2 w of the least-squares fit q(r) = q0 exp(-2 r^2 / w^2) to the radial flux profile", -1, "1/e2", 3},
    {Measure::peak_flux, "peak_flux_kg_m2_s", "kg/m2/s", 1.0, &PlaneValues::peak_flux_kg_m2_s,
     "q0 of that fit: the flux on the spot's centre", -1, "peak flux", 0},
    {Measure::mean_flux, "mean_flux_kg_m2_s", "kg/m2/s", 1.0, &PlaneValues::mean_flux_kg_m2_s,
     "0.865 x the crossing mass flow / (pi d86^2 / 4)"},
    {Measure::axial_velocity, "axial_velocity_m_s", "m/s", 1.0, &PlaneValues::axial_velocity_m_s,
     "the crossing mass's mean v_z (+z down the head axis)"},
    {Measure::radial_velocity, "radial_velocity_m_s", "m/s", 1.0, &PlaneValues::radial_velocity_m_s,
     "the crossing mass's mean velocity away from the nozzle axis"},
}};

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// A measure's slot in the flat arrays of influences: its place in the table.
constexpr std::size_t at(Measure m) { return static_cast<std::size_t>(m); }

// PlaneValues as a flat array (and back), so that influences can be summed member by member.
std::vector<double> flat(const PlaneValues& v) {
    std::vector<double> f;
    f.reserve(measure_count + v.catchment.size());
    for (const MeasureInfo& m : plane_measures) f.push_back(v.*m.member);
    f.insert(f.end(), v.catchment.begin(), v.catchment.end());
    return f;
}
PlaneValues unflat(const double* f, std::size_t n) {
    PlaneValues v;
    for (std::size_t k = 0; k < measure_count; ++k) v.*plane_measures[k].member = f[k];
    v.catchment.assign(f + measure_count, f + n);
    return v;
}

double bin_area(const RadialBin& b) { return pi * (b.r_outer_m * b.r_outer_m - b.r_inner_m * b.r_inner_m); }

// A crossing in the frame of the centroid.
struct Centred {
    double dx, dy, r2, r, mass, axis_r2, vz, v_radial;
    std::size_t sample_index;  // its grain's place in the sample
};

// The measures' quantities that the influences are built from.
struct Estimate {
    PlaneValues value;
    double inserted_mass = 0, mass = 0, r2_mean = 0, q = nan, density_at_q = nan, flow = nan;
    std::vector<double> flux;              // per profile bin
    std::vector<GaussianFit> sensitivity;  // d(q0, w)/d(flux_k)
    GaussianFit g_dot_flux;                // sum_k sensitivity_k flux_k
};

}  // namespace

GaussianFit fit_gaussian_profile(const std::vector<RadialBin>& bins, double fit_radius_m, double w_guess_m,
                                 std::vector<GaussianFit>* sensitivity) {
    std::vector<std::size_t> used;
    for (std::size_t k = 0; k < bins.size(); ++k)
        if (bins[k].r_outer_m <= fit_radius_m * (1 + 1e-12)) used.push_back(k);
    if (sensitivity) sensitivity->assign(bins.size(), GaussianFit{0.0, 0.0});
    if (used.size() < 2 || !(w_guess_m > 0)) return {nan, nan, nan};
    // The bin average of q0 exp(-2 r^2 / w^2) over the annulus [a, b] is q0 g(w),
    //   g(w) = w^2 (e^{-2a^2/w^2} - e^{-2b^2/w^2}) / (2 (b^2 - a^2)).
    // For a given w the best q0 is linear, q0 = sum(g f) / sum(g g); Gauss-Newton
    // steps in w (from the joint normal equations) are taken while they lower
    // the residual.
    // The shapes g(w) (and dg/dw) of the bins used, in order. A bin whose inner edge is the one before's outer
    // edge (every profile's bins) takes that edge's exponential from it: the same argument, so the same value,
    // with half the calls to exp (most of the fit's cost).
    std::vector<double> g(used.size()), dg(used.size());
    auto shapes = [&](double w, bool with_derivative) {
        const double w2 = w * w;
        double shared_edge = nan, shared_exp = 0.0;
        for (std::size_t u = 0; u < used.size(); ++u) {
            const RadialBin& b = bins[used[u]];
            const double a2 = b.r_inner_m * b.r_inner_m, b2 = b.r_outer_m * b.r_outer_m;
            const double ea = b.r_inner_m == shared_edge ? shared_exp : std::exp(-2.0 * a2 / w2);
            const double eb = std::exp(-2.0 * b2 / w2);
            shared_edge = b.r_outer_m;
            shared_exp = eb;
            if (with_derivative) dg[u] = (2.0 * w * (ea - eb) + (4.0 / w) * (ea * a2 - eb * b2)) / (2.0 * (b2 - a2));
            g[u] = w2 * (ea - eb) / (2.0 * (b2 - a2));
        }
    };
    auto residual = [&](double w, double& q0) {
        double gf = 0, gg = 0;
        shapes(w, false);
        for (std::size_t u = 0; u < used.size(); ++u) {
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
        shapes(w, true);
        for (std::size_t u = 0; u < used.size(); ++u) {
            const double e = q0 * g[u] - bins[used[u]].flux_kg_m2_s;
            const double dw = q0 * dg[u];
            jqq += g[u] * g[u];
            jqw += g[u] * dw;
            jww += dw * dw;
            rq += g[u] * e;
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
    if (sensitivity) {
        // d theta / d f = (J^T J)^-1 J^T at the solution, J = [g, q0 dg/dw].
        double jqq = 0, jqw = 0, jww = 0;
        std::vector<std::pair<double, double>> j(used.size());
        shapes(w, true);
        for (std::size_t u = 0; u < used.size(); ++u) {
            j[u] = {g[u], q0 * dg[u]};
            jqq += g[u] * g[u];
            jqw += g[u] * q0 * dg[u];
            jww += q0 * dg[u] * q0 * dg[u];
        }
        const double det = jqq * jww - jqw * jqw;
        for (std::size_t u = 0; u < used.size() && det > 0; ++u)
            (*sensitivity)[used[u]] = {(jww * j[u].first - jqw * j[u].second) / det,
                                       (jqq * j[u].second - jqw * j[u].first) / det};
    }
    // R^2 over the bins used, each bin one point (as the fit weighs them).
    double mean = 0;
    for (const std::size_t k : used) mean += bins[k].flux_kg_m2_s;
    mean /= static_cast<double>(used.size());
    double total = 0;
    for (const std::size_t k : used) total += (bins[k].flux_kg_m2_s - mean) * (bins[k].flux_kg_m2_s - mean);
    const double r2 = total > 0 ? 1.0 - best / total : nan;
    return {q0, w, r2};
}

WorkPlaneMeasures measure_work_plane(const std::vector<PlaneSample>& crossings, const std::vector<SampleGrain>& sample,
                                     const WorkPlaneSettings& settings) {
    WorkPlaneMeasures out;
    const std::size_t n = crossings.size(), N = sample.size(), nd = settings.melt_pool_diameters_m.size();
    const std::size_t K = measure_count + nd;
    out.grains_crossing = static_cast<std::int64_t>(n);
    out.grains_measured = static_cast<std::int64_t>(N);
    Estimate e;
    for (const SampleGrain& g : sample) e.inserted_mass += g.mass_kg;

    // Centroid, then every crossing about it (and its grain's place in the sample).
    double mx = 0, my = 0;
    for (const PlaneSample& p : crossings) {
        e.mass += p.mass_kg;
        mx += p.mass_kg * p.x_m;
        my += p.mass_kg * p.y_m;
    }
    const double cx = e.mass > 0 ? mx / e.mass : nan, cy = e.mass > 0 ? my / e.mass : nan;
    std::vector<Centred> c;
    c.reserve(n);
    for (std::size_t i = 0, s = 0; i < n; ++i) {
        while (s < N && sample[s].grain < crossings[i].grain) ++s;
        if (s == N || sample[s].grain != crossings[i].grain)
            throw std::invalid_argument("measure_work_plane: a crossing's grain is not in the sample");
        const PlaneSample& p = crossings[i];
        const double dx = p.x_m - cx, dy = p.y_m - cy, r2 = dx * dx + dy * dy;
        const double axis_r2 = p.x_m * p.x_m + p.y_m * p.y_m;
        const double v_radial = axis_r2 > 0.0 ? (p.x_m * p.vx_m_s + p.y_m * p.vy_m_s) / std::sqrt(axis_r2) : 0.0;
        c.push_back({dx, dy, r2, std::sqrt(r2), p.mass_kg, axis_r2, p.vz_m_s, v_radial, s});
    }
    PlaneValues& v = e.value;
    v.mass_fraction = e.inserted_mass > 0 ? e.mass / e.inserted_mass : nan;
    v.centroid_x_m = cx;
    v.centroid_y_m = cy;
    double mr2 = 0;
    for (const Centred& k : c) mr2 += k.mass * k.r2;
    e.r2_mean = e.mass > 0 ? mr2 / e.mass : nan;
    v.d4sigma_m = 2.0 * std::sqrt(2.0) * std::sqrt(e.r2_mean);

    // d86: the radius where the cumulative mass first reaches 86.5 %, and the
    // density of radii there from the order statistics sqrt(n) either side.
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c[a].r < c[b].r; });
    v.d86_m = nan;
    if (n > 0) {
        std::vector<double> cum(n);
        double acc = 0;
        for (std::size_t j = 0; j < n; ++j) cum[j] = (acc += c[order[j]].mass);
        const auto j = static_cast<std::size_t>(
            std::lower_bound(cum.begin(), cum.end(), d86_fraction * e.mass * (1.0 - d86_slack)) - cum.begin());
        const std::size_t at = std::min(j, n - 1);
        e.q = c[order[at]].r;
        v.d86_m = 2.0 * e.q;
        const auto half = std::max<std::size_t>(5, static_cast<std::size_t>(std::sqrt(static_cast<double>(n))));
        const std::size_t lo = at >= half ? at - half : 0, hi = std::min(n - 1, at + half);
        const double r_lo = c[order[lo]].r, r_hi = c[order[hi]].r;
        if (r_hi > r_lo) e.density_at_q = (cum[hi] - cum[lo]) / e.mass / (r_hi - r_lo);
    }

    // Catchment about the nozzle axis.
    std::vector<double> catch_r2;
    for (double d : settings.melt_pool_diameters_m) catch_r2.push_back(0.25 * d * d);
    v.catchment.assign(nd, 0.0);
    for (const Centred& k : c)
        for (std::size_t d = 0; d < nd; ++d)
            if (k.axis_r2 < catch_r2[d]) v.catchment[d] += k.mass;
    for (double& eta : v.catchment) eta = e.inserted_mass > 0 ? eta / e.inserted_mass : nan;

    // Mean velocities of the crossing mass.
    double m_vz = 0, m_vr = 0;
    for (const Centred& k : c) {
        m_vz += k.mass * k.vz;
        m_vr += k.mass * k.v_radial;
    }
    v.axial_velocity_m_s = e.mass > 0 ? m_vz / e.mass : nan;
    v.radial_velocity_m_s = e.mass > 0 ? m_vr / e.mass : nan;

    // The radial flux profile (out to 1.5 d4sigma) and its Gaussian fit.
    const double width = settings.profile_bin_m, rate = settings.insertion_rate_per_s;
    const double duration_s = static_cast<double>(N) / rate;
    const std::size_t nbins = e.mass > 0 ? static_cast<std::size_t>(std::ceil(1.5 * v.d4sigma_m / width)) : 0;
    out.profile.resize(nbins);
    for (std::size_t k = 0; k < nbins; ++k) out.profile[k] = {k * width, (k + 1) * width, 0.0, 0};
    std::vector<double> bin_mass(nbins, 0.0);
    for (const Centred& k : c) {
        const auto bin = static_cast<std::size_t>(k.r / width);
        if (bin < nbins) {
            bin_mass[bin] += k.mass;
            ++out.profile[bin].grains;
        }
    }
    for (std::size_t k = 0; k < nbins; ++k)
        out.profile[k].flux_kg_m2_s = bin_mass[k] / bin_area(out.profile[k]) / duration_s;
    const GaussianFit fit = fit_gaussian_profile(out.profile, v.d4sigma_m, 0.5 * v.d4sigma_m, &e.sensitivity);
    v.gauss_1e2_m = 2.0 * fit.w_m;
    v.peak_flux_kg_m2_s = fit.q0;
    out.gauss_fit_r2 = fit.r2;
    // A ring or a spike: the fit's q0 is no peak flux; the largest bin's is.
    std::size_t peak_bin = SIZE_MAX;
    if (nbins > 0 && !(fit.r2 >= poor_fit_r2)) {
        peak_bin = 0;
        for (std::size_t k = 1; k < nbins; ++k)
            if (out.profile[k].flux_kg_m2_s > out.profile[peak_bin].flux_kg_m2_s) peak_bin = k;
        v.peak_flux_kg_m2_s = out.profile[peak_bin].flux_kg_m2_s;
        out.peak_from_largest_bin = true;
    }
    for (std::size_t k = 0; k < nbins; ++k) {
        e.g_dot_flux.q0 += e.sensitivity[k].q0 * out.profile[k].flux_kg_m2_s;
        e.g_dot_flux.w_m += e.sensitivity[k].w_m * out.profile[k].flux_kg_m2_s;
    }
    e.flow = e.mass / duration_s;
    v.mean_flux_kg_m2_s = d86_fraction * e.flow / (pi * v.d86_m * v.d86_m / 4.0);
    out.value = v;

    // Influences: every sample grain's, then SE^2 = their sum of squares.
    std::vector<std::size_t> crossing_of(N, SIZE_MAX);
    for (std::size_t i = 0; i < n; ++i) crossing_of[c[i].sample_index] = i;
    std::vector<double> sum_sq(K, 0.0), inf(K);
    if (settings.keep_influence) {
        out.influence.measures = K;
        out.influence.per_grain.resize(N * K);
        for (const SampleGrain& g : sample) out.influence.grains.push_back(g.grain);
    }
    const double root8 = 2.0 * std::sqrt(2.0);
    for (std::size_t s = 0; s < N; ++s) {
        const double m = sample[s].mass_kg;
        const std::size_t i = crossing_of[s];
        const bool crossed = i != SIZE_MAX;
        const double mc = crossed ? m : 0.0;
        inf[at(Measure::mass_fraction)] = (mc - v.mass_fraction * m) / e.inserted_mass;
        inf[at(Measure::centroid_x)] = crossed ? m * c[i].dx / e.mass : 0.0;
        inf[at(Measure::centroid_y)] = crossed ? m * c[i].dy / e.mass : 0.0;
        const double d_r2 = crossed ? m * (c[i].r2 - e.r2_mean) / e.mass : 0.0;
        inf[at(Measure::d4sigma)] = root8 * d_r2 / (2.0 * std::sqrt(e.r2_mean));
        const double d_q = crossed ? m * (d86_fraction - (c[i].r <= e.q ? 1.0 : 0.0)) / (e.mass * e.density_at_q) : 0.0;
        inf[at(Measure::d86)] = 2.0 * d_q;
        // The Gaussian fit through the profile: the grain's own bin, and every
        // bin through the duration (one more grain, 1 / N_dot more seconds).
        double d_q0 = -e.g_dot_flux.q0 / static_cast<double>(N), d_w = -e.g_dot_flux.w_m / static_cast<double>(N);
        if (crossed) {
            const auto bin = static_cast<std::size_t>(c[i].r / width);
            if (bin < nbins) {
                const double d_flux = m / bin_area(out.profile[bin]) / duration_s;
                d_q0 += e.sensitivity[bin].q0 * d_flux;
                d_w += e.sensitivity[bin].w_m * d_flux;
            }
        }
        inf[at(Measure::gauss_1e2)] = 2.0 * d_w;
        inf[at(Measure::peak_flux)] = d_q0;
        if (peak_bin != SIZE_MAX) {
            // The largest bin's flux: its own grains, and every grain through the duration.
            double d_peak = -v.peak_flux_kg_m2_s / static_cast<double>(N);
            if (crossed && static_cast<std::size_t>(c[i].r / width) == peak_bin)
                d_peak += m / bin_area(out.profile[peak_bin]) / duration_s;
            inf[at(Measure::peak_flux)] = d_peak;
        }
        const double d_flow = (mc - e.mass / static_cast<double>(N)) / duration_s;
        inf[at(Measure::mean_flux)] = v.mean_flux_kg_m2_s * (d_flow / e.flow - 2.0 * inf[at(Measure::d86)] / v.d86_m);
        // A mean over the crossing mass: only crossing grains move it.
        inf[at(Measure::axial_velocity)] = crossed ? m * (c[i].vz - v.axial_velocity_m_s) / e.mass : 0.0;
        inf[at(Measure::radial_velocity)] = crossed ? m * (c[i].v_radial - v.radial_velocity_m_s) / e.mass : 0.0;
        for (std::size_t d = 0; d < nd; ++d) {
            const double inside = crossed && c[i].axis_r2 < catch_r2[d] ? m : 0.0;
            inf[measure_count + d] = (inside - v.catchment[d] * m) / e.inserted_mass;
        }
        for (std::size_t k = 0; k < K; ++k) sum_sq[k] += inf[k] * inf[k];
        if (settings.keep_influence) std::copy(inf.begin(), inf.end(), out.influence.per_grain.begin() + s * K);
    }
    for (double& x : sum_sq) x = std::sqrt(x);
    out.standard_error = unflat(sum_sq.data(), K);
    // Undefined estimates have undefined errors.
    const std::vector<double> values = flat(out.value);
    std::vector<double> se = flat(out.standard_error);
    for (std::size_t k = 0; k < K; ++k)
        if (!std::isfinite(values[k])) se[k] = nan;
    out.standard_error = unflat(se.data(), K);
    if (N == 0)
        out.undefined_reason = "no grain in the sample";
    else if (n == 0)
        out.undefined_reason = "no grain crosses the plane";
    else if (!std::isfinite(fit.r2))
        out.undefined_reason =
            "too few crossings for a radial profile (the Gaussian fit needs two bins inside d4sigma)";
    return out;
}

double kth_smallest_nonnegative(const std::vector<double>& values, std::size_t k, double range) {
    // Counts in equal bins of value over [0, range] (values beyond in the
    // last), then a selection among the values of the one bin that holds the
    // k-th: about two light passes where std::nth_element makes several
    // heavier ones (the caustic does this on 80 planes). Exact, because a
    // value's bin never decreases as the value grows, so the k-th smallest
    // lies in the bin where the running count first passes k; `range` only
    // decides how few values that bin holds.
    constexpr std::int64_t bins = 1024;
    if (!(range > 0.0) || !std::isfinite(range)) {
        std::vector<double> copy = values;
        std::nth_element(copy.begin(), copy.begin() + static_cast<std::ptrdiff_t>(k), copy.end());
        return copy[k];
    }
    const double scale = static_cast<double>(bins) / range, last = static_cast<double>(bins - 1);
    // Clamped while a double, then a signed conversion (one instruction, where
    // an unsigned one is a branchy sequence); each value's bin kept for the second pass.
    std::vector<std::uint16_t> bin_of(values.size());
    std::vector<std::uint32_t> count(bins, 0);
    for (std::size_t i = 0; i < values.size(); ++i) {
        const auto b = static_cast<std::uint16_t>(static_cast<std::int64_t>(std::min(values[i] * scale, last)));
        bin_of[i] = b;
        ++count[b];
    }
    std::size_t bin = 0, before = 0;
    while (before + count[bin] <= k) before += count[bin++];
    std::vector<double> in_bin;
    in_bin.reserve(count[bin]);
    for (std::size_t i = 0; i < values.size(); ++i)
        if (bin_of[i] == bin) in_bin.push_back(values[i]);
    const auto at = in_bin.begin() + static_cast<std::ptrdiff_t>(k - before);
    std::nth_element(in_bin.begin(), at, in_bin.end());
    return *at;
}

SpotSize spot_size(const std::vector<PlaneSample>& crossings) {
    const bool equal_masses = std::all_of(crossings.begin(), crossings.end(),
                                          [&](const PlaneSample& p) { return p.mass_kg == crossings.front().mass_kg; });
    if (crossings.empty()) return {nan, nan};
    if (equal_masses)  // the k-th smallest radius, k the count that holds 86.5 %
        return equal_mass_spot_size(crossings.size(), crossings.front().mass_kg, [&](std::size_t i) {
            return std::pair{crossings[i].x_m, crossings[i].y_m};
        });
    double m = 0, mx = 0, my = 0;
    for (const PlaneSample& p : crossings) {
        m += p.mass_kg;
        mx += p.mass_kg * p.x_m;
        my += p.mass_kg * p.y_m;
    }
    if (!(m > 0)) return {nan, nan};
    const double cx = mx / m, cy = my / m;
    std::vector<std::pair<double, double>> r2_mass;
    r2_mass.reserve(crossings.size());
    double mr2 = 0;
    for (const PlaneSample& p : crossings) {
        const double dx = p.x_m - cx, dy = p.y_m - cy, r2 = dx * dx + dy * dy;
        mr2 += p.mass_kg * r2;
        r2_mass.emplace_back(r2, p.mass_kg);
    }
    const double d4 = 2.0 * std::sqrt(2.0) * std::sqrt(mr2 / m);
    // A weighted quickselect on r^2: the smallest r_i with the mass of r_j <= r_i
    // at least 86.5 % of the total (as a sort and a cumulative sum give).
    double target = d86_fraction * m * (1.0 - d86_slack);
    auto lo = r2_mass.begin(), hi = r2_mass.end();
    while (hi - lo > 1) {
        const double a = lo->first, b = (lo + (hi - lo) / 2)->first, z = (hi - 1)->first;
        const double pivot = std::max(std::min(a, b), std::min(std::max(a, b), z));
        auto mid = std::partition(lo, hi, [&](const auto& q) { return q.first < pivot; });
        if (mid == lo) {  // none below the pivot: split off the elements equal to it
            mid = std::partition(lo, hi, [&](const auto& q) { return q.first <= pivot; });
            double equal = 0;
            for (auto it = lo; it != mid; ++it) equal += it->second;
            if (equal >= target || mid == hi) {
                lo = mid - 1;
                break;
            }
            target -= equal;
            lo = mid;
            continue;
        }
        double below = 0;
        for (auto it = lo; it != mid; ++it) below += it->second;
        if (below >= target) {
            hi = mid;
        } else {
            target -= below;
            lo = mid;
        }
    }
    return {d4, 2.0 * std::sqrt(lo->first)};
}

PlaneValues difference(const PlaneValues& a, const PlaneValues& b) {
    const std::vector<double> fa = flat(a), fb = flat(b);
    std::vector<double> d(std::min(fa.size(), fb.size()));
    for (std::size_t k = 0; k < d.size(); ++k) d[k] = fa[k] - fb[k];
    return unflat(d.data(), d.size());
}

PairedDifference paired_difference(const WorkPlaneMeasures& a, const WorkPlaneMeasures& b) {
    if (a.influence.grains != b.influence.grains || a.influence.measures != b.influence.measures)
        throw std::invalid_argument("paired_difference: the two measure sets are not over the same grains");
    PairedDifference d;
    d.value = difference(a.value, b.value);
    const std::size_t K = a.influence.measures, N = a.influence.grains.size();
    std::vector<double> sum_sq(K, 0.0);
    for (std::size_t s = 0; s < N; ++s)
        for (std::size_t k = 0; k < K; ++k) {
            const double x = a.influence.per_grain[s * K + k] - b.influence.per_grain[s * K + k];
            if (std::isfinite(x)) sum_sq[k] += x * x;
        }
    const std::vector<double> value = flat(d.value);
    for (std::size_t k = 0; k < K; ++k) sum_sq[k] = std::isfinite(value[k]) ? std::sqrt(sum_sq[k]) : nan;
    d.standard_error = unflat(sum_sq.data(), K);
    return d;
}

}  // namespace dedstream::observe
