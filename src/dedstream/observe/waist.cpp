#include "dedstream/observe/waist.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "dedstream/core/helper_thread.hpp"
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

// The count of a draw n (its 53-bit integer) by the plain comparisons: how many of the rising thresholds it reaches.
std::uint8_t poisson1_by_thresholds(std::uint64_t n) {
    std::uint8_t k = 0;
    while (k < poisson1_thresholds.size() && n >= poisson1_thresholds[k]) ++k;
    return k;
}

// The count by the draw's top 10 bits: a bucket of 2^43 integers that no threshold splits has one count, looked up
// as a double (all but the few buckets a threshold lies in: 99.4 % of draws; no conversion per draw); a split
// bucket (ambiguous, -1) compares.
constexpr int bucket_shift = 43;
constexpr double ambiguous = -1.0;
constexpr std::array<double, (std::size_t{1} << (53 - bucket_shift))> poisson1_buckets = [] {
    std::array<double, (std::size_t{1} << (53 - bucket_shift))> table{};
    for (std::uint64_t b = 0; b < table.size(); ++b) {
        const std::uint64_t first = b << bucket_shift, last = first + (std::uint64_t{1} << bucket_shift) - 1;
        int at_first = 0, at_last = 0;
        for (const std::uint64_t t : poisson1_thresholds) {
            at_first += first >= t;
            at_last += last >= t;
        }
        table[b] = at_first == at_last ? at_first : ambiguous;
    }
    return table;
}();

double poisson1(RandomGenerator& rng) {
    const std::uint64_t n = rng.next_u64() >> 11;  // uniform() is n 2^-53
    const double k = poisson1_buckets[n >> bucket_shift];
    return k != ambiguous ? k : poisson1_by_thresholds(n);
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

Resamples::Resamples(std::vector<double> sample_mass_kg, std::uint64_t seed, int resamples, std::size_t keep_bytes,
                     Drawing drawing)
    : mass_(std::move(sample_mass_kg)), seed_(seed), resamples_(std::max(resamples, 0)) {
    if (blocks() * mass_.size() * sizeof(Counts) > keep_bytes) return;
    kept_.resize(blocks() * mass_.size());
    if (drawing == Drawing::now)
        for (std::size_t b = 0; b < blocks(); ++b) draw_kept_block(b);
}

// Resamples [lanes block, lanes (block + 1)): each grain's count, 0 in the lanes past the last resample. One
// stream per resample: grain g's count is its g-th draw, the same for every plane.
void Resamples::draw_block(std::size_t block, Counts* out) const {
    const std::size_t grains = mass_.size(), resamples = static_cast<std::size_t>(resamples_);
    for (std::size_t l = 0; l < lanes; ++l) {
        const std::size_t r = block * lanes + l;
        if (r < resamples) {
            RandomGenerator rng(seed_, RandomStream::bootstrap, r);
            for (std::size_t g = 0; g < grains; ++g) out[g].lane[l] = static_cast<std::uint8_t>(poisson1(rng));
        } else {
            for (std::size_t g = 0; g < grains; ++g) out[g].lane[l] = 0;
        }
    }
}

// The weights the sums add: each count times its grain's mass (the products are exact conversions then one
// rounding, as when they were drawn as doubles).
void Resamples::weigh(const Counts* counts, Lanes* out) const {
    for (std::size_t g = 0; g < mass_.size(); ++g)
        for (std::size_t p = 0; p < lanes / 2; ++p)
            out[g].pair[p] =
                Pair{static_cast<double>(counts[g].lane[2 * p]), static_cast<double>(counts[g].lane[2 * p + 1])} *
                mass_[g];
}

namespace {

using Pair = Resamples::Pair;
constexpr std::size_t pairs = Resamples::lanes / 2;
// The running sums are kept every `stride` crossings only (a store per crossing was a third of the sums' cost);
// the search finds the stretch between two kept sums, then adds its crossings one by one again from the first:
// the same additions in the same order, so the same sums.
constexpr std::size_t stride = 16;
using Sums = Resamples::Lanes;

// Resample `l`'s d86 at `plane`: the first crossing whose running sum reaches 86.5 % of the total (as
// std::lower_bound over every running sum), from the sums kept at every stride-th crossing.
double d86_of_lane(const PlaneRadii& plane, const Resamples::Lanes* weights, const std::vector<Sums>& kept,
                   double total, std::size_t l) {
    const std::size_t n = plane.r2.size();
    const double target = d86_fraction * total * (1.0 - d86_slack);
    // The first kept sum (that after crossing (k + 1) stride - 1) not below the target, or none: the crossing
    // lies in the last, partial stretch.
    std::size_t lo = 0, hi = kept.size();
    while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (kept[mid].lane(l) < target)
            lo = mid + 1;
        else
            hi = mid;
    }
    double sum = lo > 0 ? kept[lo - 1].lane(l) : 0.0;
    std::size_t i = lo * stride;
    for (; i < n; ++i) {
        sum += weights[plane.sample_index[i]].lane(l);
        if (!(sum < target)) break;
    }
    return 2.0 * std::sqrt(plane.r2[std::min(i, n - 1)]);
}

// One plane's d86 for the resamples of `weights` (lanes past `used` left out).
void d86_of_block(const PlaneRadii& plane, const Resamples::Lanes* weights, std::size_t used, std::vector<Sums>& kept,
                  double* d86) {
    const std::size_t n = plane.r2.size();
    const std::uint32_t* index = plane.sample_index.data();
    kept.resize(n / stride);
    Sums sum = {};
    std::size_t i = 0;
    auto add = [&](std::size_t i) {
        const Resamples::Lanes& w = weights[index[i]];
#pragma GCC unroll 8
        for (std::size_t p = 0; p < pairs; ++p) sum.pair[p] += w.pair[p];
    };
    for (Sums& k : kept) {
#pragma GCC unroll 2
        for (const std::size_t end = i + stride; i < end; ++i) add(i);
        k = sum;
    }
    for (; i < n; ++i) add(i);
    for (std::size_t l = 0; l < used; ++l)
        d86[l] = sum.lane(l) > 0.0 ? d86_of_lane(plane, weights, kept, sum.lane(l), l) : nan;
}

}  // namespace

std::vector<std::vector<double>> Resamples::d86(const std::vector<PlaneRadii>& planes) const {
    std::vector<std::vector<double>> out(static_cast<std::size_t>(resamples_), std::vector<double>(planes.size(), nan));
    const std::size_t grains = mass_.size();
    // Each worker's scratch: a block's counts (when not kept), weights and running sums.
    struct Scratch {
        std::vector<Counts> drawn;
        std::vector<Lanes> weights;
        std::vector<Sums> kept;
    } scratch[2];
    // Blocks on two workers when the second's weights are small (they are 128 bytes a grain: 10^6 grains would
    // take 128 MB more), else on this thread alone. Scratch allocated here: on the helper thread, fresh memory is
    // its own heap's (4 KiB pages at ~8 us a first touch).
    constexpr std::size_t second_worker_bytes = std::size_t{8} << 20;
    const int workers = grains * sizeof(Lanes) <= second_worker_bytes ? detail::shared_workers() : 1;
    std::size_t most = 0;
    for (const PlaneRadii& p : planes) most = std::max(most, p.r2.size());
    for (int w = 0; w < workers; ++w) {
        Scratch& s = scratch[w];
        s.drawn.resize(kept_.empty() ? grains : 0);
        s.weights.resize(grains);
        s.kept.reserve(most / stride);
    }
    // A block's resamples write only their own rows of `out`.
    auto resample_block = [&](std::int64_t block, int worker) {
        const auto b = static_cast<std::size_t>(block);
        Scratch& s = scratch[worker];
        const Counts* counts = nullptr;
        if (kept_.empty()) {
            draw_block(b, s.drawn.data());
            counts = s.drawn.data();
        } else {
            counts = kept_.data() + b * grains;
        }
        weigh(counts, s.weights.data());
        const std::size_t used = std::min(lanes, static_cast<std::size_t>(resamples_) - b * lanes);
        for (std::size_t p = 0; p < planes.size(); ++p) {
            if (planes[p].r2.empty()) continue;
            double d86[lanes];
            d86_of_block(planes[p], s.weights.data(), used, s.kept, d86);
            for (std::size_t l = 0; l < used; ++l) out[b * lanes + l][p] = d86[l];
        }
    };
    const auto n = static_cast<std::int64_t>(blocks());
    if (workers == 2)
        for_each_shared(n, resample_block);
    else
        for (std::int64_t b = 0; b < n; ++b) resample_block(b, 0);
    return out;
}

std::vector<std::vector<double>> resampled_d86(const std::vector<PlaneRadii>& planes,
                                               const std::vector<double>& sample_mass_kg, std::uint64_t seed,
                                               int resamples) {
    return Resamples(sample_mass_kg, seed, resamples).d86(planes);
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
