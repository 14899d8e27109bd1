#include "dedstream/observe/axial_optical_depth.hpp"

#include <algorithm>
#include <cmath>

#include "dedstream/core/constants.hpp"
#include "dedstream/observe/jackknife.hpp"

namespace dedstream::observe {

AxialOpticalDepth::AxialOpticalDepth(const Settings& s, const FlightRecorder& flights) : s_(s), rec_(flights) {
    pixels_ = 2 * static_cast<int>(std::ceil(s.half_width_m / s.pixel_m));
    layers_ = static_cast<int>(std::ceil(s.depth_m / s.layer_m));
}

bool AxialOpticalDepth::over_pixels(const Flight& f, double& ta, double& tb) const {
    ta = f.t0;
    tb = f.t1;
    if (rec_.drag() || rec_.law().gravity().x != 0.0 || rec_.law().gravity().y != 0.0) return true;
    const double half =
        0.5 * pixels_ * s_.pixel_m * std::max({1.0, ray_scale(0.0), ray_scale(s_.depth_m)}) * (1.0 + 1e-12);
    const auto clip = [&](double x0, double v) {
        if (v == 0.0) {
            if (!(std::abs(x0) <= half)) tb = ta - 1.0;  // never over the pixels
            return;
        }
        double lo = f.t0 + (-half - x0) / v, hi = f.t0 + (half - x0) / v;
        if (lo > hi) std::swap(lo, hi);
        ta = std::max(ta, lo);
        tb = std::min(tb, hi);
    };
    clip(f.x0.x, f.v0.x);
    clip(f.x0.y, f.v0.y);
    return ta <= tb;
}

namespace {

// What a sample in layer l adds to the optical depth above a plane at z, as
// optical_depth(ix, iy, z) reads the layers: in full above the plane's layer,
// in proportion in it.
struct PlaneReach {
    int full_below = 0;  // layers l < this count in full
    int partial = -1;    // and this one (-1: none) times share
    double share = 0.0;
    double of(int layer) const { return layer < full_below ? 1.0 : layer == partial ? share : 0.0; }
};

PlaneReach reach_of(double z, double layer_m, int layers) {
    PlaneReach r;
    if (!(z > 0.0)) return r;
    const double u = z / layer_m;
    if (!(u < layers)) {
        r.full_below = layers;
        return r;
    }
    r.full_below = r.partial = static_cast<int>(u);
    r.share = u - static_cast<double>(r.partial);
    return r;
}

}  // namespace

void AxialOpticalDepth::finish(double averaging_time_s) {
    averaging_time_ = averaging_time_s;

    const auto n = static_cast<std::size_t>(pixels_);
    const std::size_t plane = n * n;
    own_.assign(plane * static_cast<std::size_t>(layers_), 0.0);
    top_.assign(plane * static_cast<std::size_t>(layers_ + 1), 0.0);
    // The jackknife's groups of consecutive grain numbers, and each one's own
    // optical depth at the group planes only (G x planes x pixels, not G grids).
    const std::int64_t numbers = rec_.grains();
    const std::size_t watched = s_.group_planes_m.size();
    groups_ =
        watched > 0 && numbers > 0 ? static_cast<int>(std::min<std::int64_t>(std::max(s_.groups, 0), numbers)) : 0;
    group_grains_.assign(static_cast<std::size_t>(groups_), 0);
    for (std::int64_t g = 0; groups_ > 0 && g < numbers; ++g) ++group_grains_[jackknife_group(g, groups_, numbers)];
    group_depth_.assign(static_cast<std::size_t>(groups_) * watched * plane, 0.0);
    std::vector<PlaneReach> reach;
    for (double z : s_.group_planes_m) reach.push_back(reach_of(z, s_.layer_m, layers_));
    const double per_sample = s_.sample_interval_s / (averaging_time_s * s_.pixel_m * s_.pixel_m);
    for (const Flight& f : rec_.flights()) {  // by grain, then time
        const double r = rec_.radius_m(f.grain);
        const double weight = s_.extinction_efficiency * pi * r * r * per_sample;
        double* own_group =
            groups_ > 0
                ? &group_depth_[static_cast<std::size_t>(jackknife_group(f.grain, groups_, numbers)) * watched * plane]
                : nullptr;
        for_each_sample(f, [&](double, const Vec3& p) {
            int ix = 0, iy = 0;
            const int iz = layer_index(p.z);
            if (!pixel_of(p, ix, iy) || iz < 0) return;
            const double spread = ray_scale(p.z);  // the pixel's area at z: s^2 dxi deta
            const double tau = weight / (spread * spread);
            const std::size_t pixel = static_cast<std::size_t>(iy) * n + static_cast<std::size_t>(ix);
            own_[static_cast<std::size_t>(iz) * plane + pixel] += tau;
            if (!own_group) return;
            for (std::size_t k = 0; k < watched; ++k) {
                const double share = reach[k].of(iz);
                if (share > 0.0) own_group[k * plane + pixel] += tau * share;
            }
        });
    }
    for (std::size_t iz = 0; iz < static_cast<std::size_t>(layers_); ++iz)
        for (std::size_t k = 0; k < plane; ++k)
            top_[(iz + 1) * plane + k] = top_[iz * plane + k] + own_[iz * plane + k];
}

double AxialOpticalDepth::optical_depth(int ix, int iy, double z) const {
    const auto n = static_cast<std::size_t>(pixels_);
    const std::size_t k = static_cast<std::size_t>(iy) * n + static_cast<std::size_t>(ix);
    if (!(z > 0.0)) return 0.0;
    const double u = z / s_.layer_m;
    if (!(u < layers_)) return top_[static_cast<std::size_t>(layers_) * n * n + k];
    const auto iz = static_cast<std::size_t>(u);
    return top_[iz * n * n + k] + own_[iz * n * n + k] * (u - static_cast<double>(iz));
}

}  // namespace dedstream::observe
