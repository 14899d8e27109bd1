#pragma once
// The caustic's waist and its errors: where the stream is narrowest.
//
// The waist lies between caustic planes, so it is the vertex of the parabola
// through the smallest d86 and its two neighbouring planes, not the grid
// plane itself (which moved it by 0.4 mm when the planes were refined). When
// the smallest d86 is at the first or last plane the stream narrows beyond
// the domain: the waist is then undefined and says so.
//
// Its standard errors come from a bootstrap over grains: each resample
// weighs every grain of the sample by a Poisson(1) count (the Poisson
// bootstrap; one random stream per resample, so the same weights hold for
// every plane and the result does not depend on the thread count), finds d86
// at the planes near the waist with those weights (about each plane's
// full-sample centroid: the centroid's own uncertainty is second order for
// d86, as in work_plane.hpp), and the resample's waist by the same parabola.
// The planes looked at start at three either side of the waist and widen
// until no resample's smallest d86 lies at their edge.
#include <cstdint>
#include <limits>
#include <vector>

namespace dedstream::observe {

struct Waist {
    double z_m = std::numeric_limits<double>::quiet_NaN();
    double d86_m = std::numeric_limits<double>::quiet_NaN();
    bool outside_domain = false;  // the smallest d86 is at the first or last plane
    std::size_t plane = 0;        // the index of the plane of the smallest d86
    double z_standard_error_m = std::numeric_limits<double>::quiet_NaN();
    double d86_standard_error_m = std::numeric_limits<double>::quiet_NaN();
};

// The vertex (z, d) of the parabola through three points with z0 < z1 < z2 and
// d1 the smallest; the middle point itself when they are collinear or the
// parabola opens downwards.
struct Vertex {
    double z, d;
};
Vertex parabola_vertex(double z0, double d0, double z1, double d1, double z2, double d2);

// The waist of d86 against z (planes ascending; NaN where no grain crossed:
// those planes are skipped), without errors.
Waist waist_of(const std::vector<double>& z_m, const std::vector<double>& d86_m);

// One plane's crossings as the bootstrap needs them: each crossing's squared
// distance from the plane's centroid, ascending, with its grain's place in
// the sample.
struct PlaneRadii {
    std::vector<double> r2;
    std::vector<std::uint32_t> sample_index;
};

// The bootstrap's resamples of one sample: every grain's Poisson(1) count in
// each resample (resample b's counts are the draws of its own random stream,
// grain after grain), as the grain's weighted mass (count x mass). Drawn once
// and kept when they fit `keep_bytes` (a wider window asks more planes of the
// same resamples: the draws were half of the bootstrap's cost), else drawn
// again at each call; the same numbers either way.
class Resamples {
public:
    static constexpr std::size_t default_keep_bytes = std::size_t{32} << 20;
    // Drawn now, or (Drawing::by_blocks) block by block by the caller through
    // draw_block, e.g. on two threads while the caustic's planes are walked.
    enum class Drawing { now, by_blocks };
    Resamples(std::vector<double> sample_mass_kg, std::uint64_t seed, int resamples,
              std::size_t keep_bytes = default_keep_bytes, Drawing drawing = Drawing::now);
    int count() const { return resamples_; }
    // The blocks of `lanes` resamples kept (0 when they do not fit: d86 draws them at each call).
    std::size_t kept_blocks() const { return kept_.empty() ? 0 : blocks(); }
    // Draws kept block b (b < kept_blocks(); each block exactly once before d86, on any thread).
    void draw_kept_block(std::size_t b) { draw_block(b, kept_.data() + b * mass_.size()); }
    // The d86 of every plane for every resample, [resample][plane]; its blocks
    // of resamples on this thread and the helper (core/helper_thread.hpp).
    std::vector<std::vector<double>> d86(const std::vector<PlaneRadii>& planes) const;
    // Sixteen resamples' weighted masses of one grain side by side (two cache
    // lines), two to a vector (GCC and Clang's vector extension; SSE2 on
    // x86-64: IEEE additions lane by lane, the same roundings as scalar
    // code): a crossing's sixteen running sums are eight vector additions
    // (eight resamples at a time took 1.4 instructions a resample and
    // crossing, sixteen 0.7: the index and the loop shared by more lanes).
    static constexpr std::size_t lanes = 16;
    using Pair = double __attribute__((vector_size(16)));
    struct alignas(128) Lanes {
        Pair pair[lanes / 2];
        double lane(std::size_t l) const { return pair[l / 2][l % 2]; }
    };

    // Sixteen resamples' Poisson counts of one grain (at most 13): kept as bytes, a sixteenth of the weights'
    // memory (a small run's 1.7 MB of kept weights cost 400 first-touch page faults, 3 ms on a virtual machine).
    struct Counts {
        std::uint8_t lane[lanes];
    };

private:
    std::size_t blocks() const { return (static_cast<std::size_t>(resamples_) + lanes - 1) / lanes; }
    void draw_block(std::size_t block, Counts* out) const;
    void weigh(const Counts* counts, Lanes* out) const;
    std::vector<double> mass_;
    std::uint64_t seed_;
    int resamples_;
    std::vector<Counts> kept_;  // [block * grains + grain], when kept
};

// Fills the bootstrap's errors into `waist` (a waist inside the domain).
// `radii(first, last, out)` appends planes [first, last] of the caustic to
// `out` as PlaneRadii; `sample_mass_kg` the masses of the grains resampled, in
// the order PlaneRadii::sample_index counts them.
template <class Radii>
void bootstrap_waist_errors(Waist& waist, const std::vector<double>& z_m, const std::vector<double>& sample_mass_kg,
                            std::uint64_t seed, int resamples, Radii&& radii);
// The same with the resamples already at hand (drawn, if kept).
template <class Radii>
void bootstrap_waist_errors(Waist& waist, const std::vector<double>& z_m, const Resamples& weights, Radii&& radii);

// The d86 of every plane of `planes` for every resample, [resample][plane]
// (the work of bootstrap_waist_errors, separated for its test).
std::vector<std::vector<double>> resampled_d86(const std::vector<PlaneRadii>& planes,
                                               const std::vector<double>& sample_mass_kg, std::uint64_t seed,
                                               int resamples);
// The resamples' waists from their d86 at planes z_m[first..]: the errors,
// or false when some resample's smallest d86 lies at an edge of the planes
// that is not the domain's (the window must widen).
bool waist_errors_from(const std::vector<std::vector<double>>& d86, const std::vector<double>& z_m, std::size_t first,
                       bool first_is_domain_edge, bool last_is_domain_edge, Waist& waist);

// Whether a waist has errors to bootstrap (with that many resamples on that many planes).
inline bool waist_bootstrapped(const Waist& waist, std::size_t planes, int resamples) {
    return !waist.outside_domain && waist.z_m == waist.z_m && planes >= 3 && resamples >= 2;
}

template <class Radii>
void bootstrap_waist_errors(Waist& waist, const std::vector<double>& z_m, const std::vector<double>& sample_mass_kg,
                            std::uint64_t seed, int resamples, Radii&& radii) {
    if (!waist_bootstrapped(waist, z_m.size(), resamples)) return;
    bootstrap_waist_errors(waist, z_m, Resamples(sample_mass_kg, seed, resamples), radii);
}

template <class Radii>
void bootstrap_waist_errors(Waist& waist, const std::vector<double>& z_m, const Resamples& weights, Radii&& radii) {
    const int resamples = weights.count();
    if (!waist_bootstrapped(waist, z_m.size(), resamples)) return;
    // d86[resample][plane - lo] of the planes [lo, hi] resampled so far. A plane's d86 depends on that plane and
    // the resample's weights alone, so a wider window resamples only the planes it adds, in one pass over the
    // resamples (the same numbers as resampling the whole window again).
    std::vector<std::vector<double>> d86(static_cast<std::size_t>(resamples));
    std::size_t lo = 0, hi = 0;
    bool any = false;
    for (std::size_t half = 3;; half *= 2) {
        const std::size_t first = waist.plane > half ? waist.plane - half : 0;
        const std::size_t last = std::min(z_m.size() - 1, waist.plane + half);
        std::vector<PlaneRadii> planes;  // the planes [first, lo) then (hi, last]: those not resampled yet
        if (!any) {
            radii(first, last, planes);
        } else {
            if (first < lo) radii(first, lo - 1, planes);
            if (last > hi) radii(hi + 1, last, planes);
        }
        const std::size_t in_front = any ? lo - first : 0;
        const auto added = weights.d86(planes);
        for (std::size_t b = 0; b < d86.size(); ++b) {
            d86[b].insert(d86[b].begin(), added[b].begin(), added[b].begin() + static_cast<std::ptrdiff_t>(in_front));
            d86[b].insert(d86[b].end(), added[b].begin() + static_cast<std::ptrdiff_t>(in_front), added[b].end());
        }
        any = true;
        lo = first;
        hi = last;
        if (waist_errors_from(d86, z_m, first, first == 0, last == z_m.size() - 1, waist)) return;
    }
}

}  // namespace dedstream::observe
