#include "dedstream/observe/waist.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "dedstream/core/random.hpp"
#include "dedstream/observe/work_plane.hpp"

namespace dedstream::observe {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// P(K <= k) for K ~ Poisson(1), k = 0..12 (beyond: 1 - 1e-10).
constexpr std::array<double, 13> poisson1_cdf = [] {
    std::array<double, 13> f{};
    double term = 0.36787944117144233, sum = 0.0;  // e^-1
    for (int k = 0; k < 13; ++k) {
        sum += term;
        f[static_cast<std::size_t>(k)] = sum;
        term /= static_cast<double>(k + 1);
    }
    return f;
}();

// The same cdf as thresholds on the 53-bit integer n behind a uniform draw u = n 2^-53: u >= F exactly when
// n >= ceil(F 2^53) (F 2^53 is exact: a power-of-two scaling), so the counts below are poisson1's of the same
// draws without converting each to a double.
constexpr std::array<std::uint64_t, 13> poisson1_thresholds = [] {
    std::array<std::uint64_t, 13> t{};
    for (std::size_t k = 0; k < t.size(); ++k) {
        const double scaled = poisson1_cdf[k] * 0x1.0p53;
        auto n = static_cast<std::uint64_t>(scaled);
        if (static_cast<double>(n) < scaled) ++n;
        t[k] = n;
    }
    return t;
}();

std::uint8_t poisson1(RandomGenerator& rng) {
    const std::uint64_t n = rng.next_u64() >> 11;  // uniform() is n 2^-53
    // k: how many of the rising thresholds n reaches, the first four counted without branches (98 % of draws
    // end there; a search's branch was mispredicted about once a draw, most of the resamples' drawing time).
    std::uint8_t k = static_cast<std::uint8_t>((n >= poisson1_thresholds[0]) + (n >= poisson1_thresholds[1]) +
                                               (n >= poisson1_thresholds[2]) + (n >= poisson1_thresholds[3]));
    if (k == 4)
        while (k < poisson1_thresholds.size() && n >= poisson1_thresholds[k]) ++k;
    return k;
}

double sample_sd(const std::vector<double>& x) {
    const auto n = static_cast<double>(x.size());
    if (x.size() < 2) return nan;
    double mean = 0.0;
    for (double v : x) mean += v;
    mean /= n;
    double ss = 0.0;
    for (double v : x) ss += (v - mean) * (v - mean);
    return std::sqrt(ss / (n - 1.0));
}

}  // namespace

Vertex parabola_vertex(double z0, double d0, double z1, double d1, double z2, double d2) {
    // d(z) = a (z - z1)^2 + b (z - z1) + d1 through the three points.
    const double h0 = z0 - z1, h2 = z2 - z1;
    const double s0 = (d0 - d1) / h0, s2 = (d2 - d1) / h2;  // secant slopes from the middle point
    const double a = (s2 - s0) / (h2 - h0);
    const double b = s0 - a * h0;
    if (!(a > 0.0)) return {z1, d1};
    const double dz = std::clamp(-b / (2.0 * a), h0, h2);
    return {z1 + dz, d1 + b * dz + a * dz * dz};
}

Waist waist_of(const std::vector<double>& z_m, const std::vector<double>& d86_m) {
    Waist w;
    std::size_t first = z_m.size(), last = 0, best = z_m.size();
    for (std::size_t k = 0; k < z_m.size() && k < d86_m.size(); ++k) {
        if (!std::isfinite(d86_m[k])) continue;
        first = std::min(first, k);
        last = k;
        if (best == z_m.size() || d86_m[k] < d86_m[best]) best = k;
    }
    if (best == z_m.size()) return w;  // no plane has a spot
    w.plane = best;
    if (best == first || best == last) {
        w.outside_domain = true;  // the stream still narrows (or already widens) at the domain's edge
        return w;
    }
    // The nearest planes with a spot either side (all planes between first and last have one
    // unless a wall hides some: then they are skipped).
    std::size_t lo = best - 1, hi = best + 1;
    while (!std::isfinite(d86_m[lo])) --lo;
    while (!std::isfinite(d86_m[hi])) ++hi;
    const Vertex v = parabola_vertex(z_m[lo], d86_m[lo], z_m[best], d86_m[best], z_m[hi], d86_m[hi]);
    w.z_m = v.z;
    w.d86_m = v.d;
    return w;
}

std::vector<std::vector<double>> resampled_d86(const std::vector<PlaneRadii>& planes, std::size_t sample_size,
                                               std::uint64_t seed, int resamples) {
    std::vector<std::vector<double>> out(static_cast<std::size_t>(resamples), std::vector<double>(planes.size(), nan));
    // Resamples four at a time: each one's running sum is a chain of dependent additions (its order fixes its
    // rounding), so summing four side by side, each in its own order, keeps every result and the adder busy.
    constexpr std::size_t lanes = 4;
    // Two lanes to a vector (GCC and Clang's vector extension; SSE2 on x86-64): IEEE additions and products lane
    // by lane, the same roundings as scalar code.
    using Pair = double __attribute__((vector_size(16)));
    // [grain][lane]; a lane past the last resample: 0. Doubles (32 bytes a grain), converted once per draw: bytes
    // converted in the sums took 14 of their 28 instructions a crossing (callgrind), and floats 10.
    std::vector<double> weight(lanes * sample_size);
    std::vector<double> cum;  // [crossing][lane]: one lane's sums a stride apart
    for (int b0 = 0; b0 < resamples; b0 += static_cast<int>(lanes)) {
        const std::size_t used = std::min(lanes, static_cast<std::size_t>(resamples - b0));
        for (std::size_t l = 0; l < lanes; ++l) {
            if (l >= used) {
                for (std::size_t g = 0; g < sample_size; ++g) weight[g * lanes + l] = 0;
                continue;
            }
            // One stream per resample: grain g's weight is its g-th draw, the same for every plane.
            RandomGenerator rng(seed, RandomStream::bootstrap, static_cast<std::uint64_t>(b0) + l);
            for (std::size_t g = 0; g < sample_size; ++g) weight[g * lanes + l] = poisson1(rng);
        }
        for (std::size_t p = 0; p < planes.size(); ++p) {
            const PlaneRadii& plane = planes[p];
            // The weighted masses' running sums in the radii's order, in one pass: the last is the total (the
            // same additions in the same order as summing it apart), and the first sum that reaches the target
            // is found in them (non-decreasing: the terms are >= 0) instead of summing a second time. The lanes
            // of one crossing lie side by side, so the compiler adds them as vectors (each lane's additions in
            // its own order still: the same sums).
            const std::size_t n = plane.r2.size();
            if (n == 0) continue;
            cum.resize(lanes * n);
            Pair sum01 = {0.0, 0.0}, sum23 = {0.0, 0.0};
            for (std::size_t i = 0; i < n; ++i) {
                const double* w = &weight[static_cast<std::size_t>(plane.sample_index[i]) * lanes];
                const double m = plane.mass_kg[i];
                Pair w01, w23;
                std::memcpy(&w01, w, sizeof w01);
                std::memcpy(&w23, w + 2, sizeof w23);
                sum01 += w01 * m;
                sum23 += w23 * m;
                std::memcpy(&cum[i * lanes], &sum01, sizeof sum01);
                std::memcpy(&cum[i * lanes + 2], &sum23, sizeof sum23);
            }
            const double sum[lanes] = {sum01[0], sum01[1], sum23[0], sum23[1]};
            for (std::size_t l = 0; l < used; ++l) {
                const double total = sum[l];
                if (!(total > 0.0)) continue;
                const double target = d86_fraction * total * (1.0 - d86_slack);
                // std::lower_bound over lane l: the first crossing whose running sum is not below the target.
                std::size_t lo = 0, hi = n;
                while (lo < hi) {
                    const std::size_t mid = lo + (hi - lo) / 2;
                    if (cum[mid * lanes + l] < target)
                        lo = mid + 1;
                    else
                        hi = mid;
                }
                out[static_cast<std::size_t>(b0) + l][p] = 2.0 * std::sqrt(plane.r2[std::min(lo, n - 1)]);
            }
        }
    }
    return out;
}

bool waist_errors_from(const std::vector<std::vector<double>>& d86, const std::vector<double>& z_m, std::size_t first,
                       bool first_is_domain_edge, bool last_is_domain_edge, Waist& waist) {
    std::vector<double> zs, ds;
    for (const std::vector<double>& d : d86) {
        std::vector<double> z(z_m.begin() + static_cast<std::ptrdiff_t>(first),
                              z_m.begin() + static_cast<std::ptrdiff_t>(first + d.size()));
        const Waist w = waist_of(z, d);
        if (!std::isfinite(w.z_m) && !w.outside_domain) continue;  // a resample without a spot
        if (w.outside_domain) {
            // Its smallest d86 at an edge of these planes: widen them, unless it is the domain's edge,
            // where that resample's waist is the edge plane itself.
            const bool at_first = w.plane == 0 || !std::isfinite(d[w.plane - 1]);
            if ((at_first && !first_is_domain_edge) || (!at_first && !last_is_domain_edge)) return false;
            zs.push_back(z[w.plane]);
            ds.push_back(d[w.plane]);
            continue;
        }
        zs.push_back(w.z_m);
        ds.push_back(w.d86_m);
    }
    waist.z_standard_error_m = sample_sd(zs);
    waist.d86_standard_error_m = sample_sd(ds);
    return true;
}

}  // namespace dedstream::observe
