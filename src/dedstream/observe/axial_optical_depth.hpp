#pragma once
// The time-averaged optical depth of the grains along z, what a beam down the
// head axis meets (the side camera's integral, along z instead of y):
//
//   tau(x, y, z) = sum_g Q pi r_g^2 t_g(x, y, < z) / (T dx dy)
//
// t_g(x, y, < z) the time grain g's centre spends over pixel (x, y) above z,
// T the stream's averaging time (the insertion time of its grains). The
// pixels follow the beam's rays: a Gaussian beam's (and a top hat's of the
// same w(z)) energy flows along the hyperbolae x w0 / w(z) = const, so the
// pixel (xi, eta) covers x = xi s(z), y = eta s(z), s(z) = w(z) / w0 =
// sqrt(1 + ((z - z_f) / z_R)^2), and its area at z is s(z)^2 dxi deta (a
// collimated beam, z_R = 0: columns along z). The grains' free flights come
// from the run's FlightRecorder (the flight law's paths, or the drag law's
// pieces), which the laser's heating then walks again. A flight's
// time is sampled at t = k * interval (samples of weight interval: the time
// average without bias); the nanoseconds of a contact are not.
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "dedstream/core/vec3.hpp"
#include "dedstream/observe/flight_recorder.hpp"

namespace dedstream::observe {

class AxialOpticalDepth {
public:
    struct Settings {
        double half_width_m = 0;  // pixels cover |x|, |y| <= about this
        double pixel_m = 0;
        double depth_m = 0;  // layers cover 0 <= z < depth
        double layer_m = 0;
        double sample_interval_s = 0;
        double extinction_efficiency = 1;      // Q
        double focus_z_m = 0, rayleigh_m = 0;  // the rays' s(z); z_R = 0: s = 1
        // The jackknife's: the planes at which each group of grains' own
        // optical depth is kept (the laser's stand-offs), and the groups.
        std::vector<double> group_planes_m;
        int groups = 0;
    };
    // Reads `flights` (which must outlive it) after the run.
    AxialOpticalDepth(const Settings& s, const FlightRecorder& flights);

    // After the run (and flights.finish()): bins every flight's samples into
    // the pixels' layers and sums them down each column; T the averaging time.
    void finish(double averaging_time_s);
    const FlightRecorder& recorder() const { return rec_; }

    int pixels() const { return pixels_; }  // per side
    double pixel_m() const { return s_.pixel_m; }
    double pixel_centre_m(int i) const { return (static_cast<double>(i) + 0.5 - 0.5 * pixels_) * s_.pixel_m; }
    int pixel_index(double xi) const {  // -1 outside the grid
        const double u = xi / s_.pixel_m + 0.5 * pixels_;
        if (!(u >= 0.0 && u < pixels_)) return -1;
        return static_cast<int>(u);
    }
    // s(z): the rays' spread from the waist, x = xi s(z).
    double ray_scale(double z) const {
        if (!(s_.rayleigh_m > 0.0)) return 1.0;
        const double u = (z - s_.focus_z_m) / s_.rayleigh_m;
        return std::sqrt(1.0 + u * u);
    }
    // The pixel over a point (false: off the grid).
    bool pixel_of(const Vec3& p, int& ix, int& iy) const {
        const double inv = 1.0 / ray_scale(p.z);
        ix = pixel_index(p.x * inv);
        iy = pixel_index(p.y * inv);
        return ix >= 0 && iy >= 0;
    }
    int layers() const { return layers_; }
    double layer_m() const { return s_.layer_m; }
    int layer_index(double z) const {  // -1 outside
        const double u = z / s_.layer_m;
        if (!(u >= 0.0 && u < layers_)) return -1;
        return static_cast<int>(u);
    }
    // The optical depth above z over pixel (ix, iy): the layers above in
    // full, the one holding z in proportion.
    double optical_depth(int ix, int iy, double z) const;
    const Settings& settings() const { return s_; }
    double averaging_time_s() const { return averaging_time_; }

    // The jackknife's groups (at most the grain numbers; 0 without planes):
    // grain g of the recorder's N numbers is in group jackknife_group(g, groups, N).
    int groups() const { return groups_; }
    // The grain numbers in group k (its share of the averaging time: numbers / N).
    std::int64_t group_grains(int k) const { return group_grains_[static_cast<std::size_t>(k)]; }
    // Group k's own optical depth above group plane p, per pixel (row-major,
    // y then x): its grains' share of optical_depth(ix, iy, z_p), the same
    // layers in full and in proportion, to round-off.
    const double* group_depth(int k, std::size_t p) const {
        const std::size_t plane = static_cast<std::size_t>(pixels_) * static_cast<std::size_t>(pixels_);
        return group_depth_.data() + (static_cast<std::size_t>(k) * s_.group_planes_m.size() + p) * plane;
    }

    using Flight = FlightRecorder::Flight;
    // The part [ta, tb] of a flight that can be over the pixels (most of a
    // stream's paths are not: they pass the beam only near the focus): over
    // the grid at its widest in the domain. Exact for columns without drag (x
    // and y are linear in t when gravity is along z); under drag the whole
    // flight. False if none.
    bool over_pixels(const Flight& flight, double& ta, double& tb) const;
    // Calls f(t, position) at the samples of a flight over the pixels: t = k * interval in [t0, t1).
    template <typename F>
    void for_each_sample(const Flight& flight, F&& f) const;

private:
    Settings s_;
    const FlightRecorder& rec_;
    int pixels_ = 0, layers_ = 0;
    double averaging_time_ = 0;
    // Per layer, per pixel (row-major, y then x): the optical depth at the
    // layer's top and the layer's own.
    std::vector<double> top_, own_;
    int groups_ = 0;
    std::vector<std::int64_t> group_grains_;
    std::vector<double> group_depth_;  // [(group * group planes + plane) * pixels^2 + pixel]
};

template <typename F>
void AxialOpticalDepth::for_each_sample(const Flight& flight, F&& f) const {
    const double dt = s_.sample_interval_s;
    double ta = 0, tb = 0;
    if (!over_pixels(flight, ta, tb)) return;
    FlightRecorder::Walker walk(rec_, flight);
    for (auto k = static_cast<std::int64_t>(std::ceil(ta / dt));; ++k) {
        const double t = static_cast<double>(k) * dt;
        if (t >= flight.t1 || t > tb) break;
        f(t, walk.at(t).position);
    }
}

}  // namespace dedstream::observe
