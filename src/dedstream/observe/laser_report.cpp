#include "dedstream/observe/laser_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/parallel.hpp"
#include "dedstream/core/sphere.hpp"
#include "dedstream/observe/jackknife.hpp"

namespace dedstream::observe {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The beam's intensity on the depth's pixels, shadowed: at the pixel's
// centre (xi s(z), eta s(z): the pixels follow the rays), scaled so that the
// pixels hold the beam's power exactly (the energy budget is then one of the
// pixels' sums). A grain meets the value interpolated linearly in z between
// the layers' boundaries, tabulated once (within a layer the optical depth
// grows linearly, by much less than 1); a grid too large to tabulate is
// evaluated at each call instead.
class ShadowedBeam {
public:
    ShadowedBeam(const LaserBeam& beam, const AxialOpticalDepth& depth) : beam_(beam), depth_(depth) {
        const int n = depth.pixels(), layers = depth.layers();
        plane_ = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
        radius_.resize(plane_);
        for (int iy = 0; iy < n; ++iy)
            for (int ix = 0; ix < n; ++ix)
                radius_[index(ix, iy)] = std::hypot(depth_.pixel_centre_m(ix), depth_.pixel_centre_m(iy));
        for (int iz = 0; iz < layers; ++iz) scale_.push_back(scale_at((iz + 0.5) * depth.layer_m()));
        constexpr std::size_t max_table = std::size_t{8} << 20;  // 32 MB of floats
        if (layers <= 0 || plane_ * static_cast<std::size_t>(layers + 1) > max_table) return;
        table_.resize(plane_ * static_cast<std::size_t>(layers + 1));
        for (int j = 0; j <= layers; ++j) {
            const double z = j * depth.layer_m();
            const double scale = scale_at(z);
            float* row = table_.data() + static_cast<std::size_t>(j) * plane_;
            for (int iy = 0; iy < n; ++iy)
                for (int ix = 0; ix < n; ++ix)
                    row[index(ix, iy)] =
                        static_cast<float>(scale * unshadowed(ix, iy, z) * std::exp(-depth_.optical_depth(ix, iy, z)));
        }
    }
    // The factor that makes the pixels at z hold the power (1 but for the
    // beam beyond the grid and the pixels' quadrature; the same at every z).
    double scale_at(double z) const {
        double sum = 0.0;
        const double spread = depth_.ray_scale(z);
        for (const double r : radius_) sum += beam_.intensity_w_m2(r * spread, z);
        const double a = depth_.pixel_m() * depth_.pixel_m() * spread * spread;
        return sum > 0.0 ? beam_.power_w() / (sum * a) : 0.0;
    }
    // The beam's intensity at pixel (ix, iy)'s centre at z, without the shadow.
    double unshadowed(int ix, int iy, double z) const {
        return beam_.intensity_w_m2(radius_[index(ix, iy)] * depth_.ray_scale(z), z);
    }
    // The intensity a grain centred at p meets (0 off the pixels).
    double at(const Vec3& p) const {
        int ix = 0, iy = 0;
        if (!depth_.pixel_of(p, ix, iy) || scale_.empty()) return 0.0;
        const int layers = depth_.layers();
        if (!table_.empty()) {
            const double u = std::clamp(p.z / depth_.layer_m(), 0.0, static_cast<double>(layers));
            const int j = std::min(static_cast<int>(u), layers - 1);
            const double f = u - j;
            const float* row = table_.data() + static_cast<std::size_t>(j) * plane_ + index(ix, iy);
            return (1.0 - f) * static_cast<double>(row[0]) + f * static_cast<double>(row[plane_]);
        }
        const int iz = std::clamp(depth_.layer_index(p.z) < 0 ? (p.z < 0.0 ? 0 : layers - 1) : depth_.layer_index(p.z),
                                  0, layers - 1);
        return scale_[static_cast<std::size_t>(iz)] * unshadowed(ix, iy, p.z) *
               std::exp(-depth_.optical_depth(ix, iy, p.z));
    }

private:
    std::size_t index(int ix, int iy) const {
        return static_cast<std::size_t>(iy) * static_cast<std::size_t>(depth_.pixels()) + static_cast<std::size_t>(ix);
    }
    const LaserBeam& beam_;
    const AxialOpticalDepth& depth_;
    std::size_t plane_ = 0;
    std::vector<double> radius_;  // per pixel, its centre's distance from the axis at the waist (xi, eta)
    std::vector<double> scale_;   // per layer, at its middle
    std::vector<float> table_;    // per layer boundary, per pixel: the shadowed intensity
};

Percentiles weighted_percentiles(std::vector<std::pair<double, double>> values) {  // (value, weight)
    Percentiles out{nan, nan, nan, nan};
    double total = 0.0, sum = 0.0;
    for (const auto& [v, w] : values) {
        total += w;
        sum += v * w;
    }
    if (!(total > 0.0)) return out;
    std::sort(values.begin(), values.end());
    out.mean = sum / total;
    const auto quantile = [&](double q) {
        double below = 0.0;
        for (const auto& [v, w] : values) {
            below += w;
            if (below >= q * total) return v;
        }
        return values.back().first;
    };
    out.p10 = quantile(0.1);
    out.p50 = quantile(0.5);
    out.p90 = quantile(0.9);
    return out;
}

// A crossing grain's temperature, its mass and its jackknife group.
struct Crossing {
    double temperature_k, mass_kg;
    int group;
};

// The mass-weighted percentiles of the crossings without group `left_out`,
// from crossings sorted by (temperature, mass) as weighted_percentiles sorts
// them: the same quantile rule (the first value whose cumulative weight
// reaches q of the total).
Percentiles percentiles_without(const std::vector<Crossing>& sorted, int left_out) {
    Percentiles out{nan, nan, nan, nan};
    double total = 0.0, sum = 0.0;
    const Crossing* last = nullptr;
    for (const Crossing& x : sorted)
        if (x.group != left_out) {
            total += x.mass_kg;
            sum += x.temperature_k * x.mass_kg;
            last = &x;
        }
    if (!(total > 0.0)) return out;
    out.mean = sum / total;
    out.p10 = out.p50 = out.p90 = last->temperature_k;
    double* const quantiles[] = {&out.p10, &out.p50, &out.p90};
    const double q[] = {0.1, 0.5, 0.9};
    int next = 0;
    double below = 0.0;
    for (const Crossing& x : sorted) {
        if (x.group == left_out) continue;
        below += x.mass_kg;
        while (next < 3 && below >= q[next] * total) *quantiles[next++] = x.temperature_k;
        if (next == 3) break;
    }
    return out;
}

// sum over the groups but `left_out` of per_group.
double sum_without(const std::vector<double>& per_group, int left_out) {
    double sum = 0.0;
    for (std::size_t k = 0; k < per_group.size(); ++k)
        if (static_cast<int>(k) != left_out) sum += per_group[k];
    return sum;
}

// The share of the averaging time the grains but group k's stand for: N / (N - n_k) rescales their shadow to a
// time average over that shorter time (a run of those grains alone, at the same rate, would last it).
double time_rescale(const AxialOpticalDepth& depth, int k) {
    const auto numbers = static_cast<double>(depth.recorder().grains());
    return numbers / (numbers - static_cast<double>(depth.group_grains(k)));
}

// The power reaching stand-off s through the shadow of every group but k
// (plane p of the depth's group planes), as make_laser_report integrates
// the full shadow.
double power_without_group(const ShadowedBeam& light, const AxialOpticalDepth& depth, double s, std::size_t p, int k) {
    const int n = depth.pixels();
    const double scale = light.scale_at(s), spread = depth.ray_scale(s);
    const double area = depth.pixel_m() * depth.pixel_m() * spread * spread;
    const double rescale = time_rescale(depth, k);
    const double* own = depth.group_depth(k, p);
    double power = 0.0;
    for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) {
            const double tau =
                depth.optical_depth(ix, iy, s) -
                own[static_cast<std::size_t>(iy) * static_cast<std::size_t>(n) + static_cast<std::size_t>(ix)];
            power += scale * light.unshadowed(ix, iy, s) * std::exp(-tau * rescale) * area;
        }
    return power;
}

// Whether the depth kept its groups' optical depth at exactly these stand-offs.
bool groups_at(const AxialOpticalDepth& depth, const std::vector<double>& standoffs) {
    return depth.groups() >= 2 && depth.settings().group_planes_m == standoffs;
}

// The shadow's errors at plane k: the attenuation without each group, from
// the groups' own depth at the plane. The extinction without it is what the
// others take out of the beam above the plane, P0 - P(s) but for the
// integration's residual (energy_balance): the full extinction moved by the
// change in the power that reaches the plane (its grains' own share, in the
// full shadow's light, would miss that without them the others stand in
// more light).
void shadow_errors(LaserPlane& plane, const ShadowedBeam& light, const AxialOpticalDepth& depth, std::size_t k,
                   double power_w, double absorbed_share) {
    LaserPlane::LeaveOneOut& out = plane.leave_one_out;
    for (int g = 0; g < depth.groups(); ++g) {
        const double power = power_without_group(light, depth, plane.z_m, k, g);
        out.attenuation.push_back(1.0 - power / power_w);
        out.extinct_w.push_back(plane.extinct_w + (plane.power_w - power));
    }
    plane.attenuation_se = jackknife_standard_error(out.attenuation);
    plane.power_se_w = power_w * plane.attenuation_se;
    plane.extinct_se_w = jackknife_standard_error(out.extinct_w);
    plane.absorbed_se_w = absorbed_share * plane.extinct_se_w;
    plane.scattered_se_w = plane.extinct_se_w - plane.absorbed_se_w;
}

// The grains' errors: their temperatures' and melt fraction without each
// group of crossing grains (the light they heated in is the full shadow's).
void crossing_errors(LaserPlane& plane, std::vector<Crossing> crossings, const std::vector<double>& mass_by_group,
                     const std::vector<double>& melted_by_group) {
    LaserPlane::LeaveOneOut& out = plane.leave_one_out;
    std::sort(crossings.begin(), crossings.end(), [](const Crossing& a, const Crossing& b) {
        return a.temperature_k != b.temperature_k ? a.temperature_k < b.temperature_k : a.mass_kg < b.mass_kg;
    });
    const auto groups = static_cast<int>(mass_by_group.size());
    for (int g = 0; g < groups; ++g) {
        out.temperature_k.push_back(percentiles_without(crossings, g));
        const double mass = sum_without(mass_by_group, g);
        out.melted_mass_fraction.push_back(mass > 0.0 ? sum_without(melted_by_group, g) / mass : nan);
    }
    const auto error_of = [&](double Percentiles::*member) {
        std::vector<double> values;
        for (const Percentiles& p : out.temperature_k) values.push_back(p.*member);
        return jackknife_standard_error(values);
    };
    plane.temperature_se_k = {error_of(&Percentiles::mean), error_of(&Percentiles::p10), error_of(&Percentiles::p50),
                              error_of(&Percentiles::p90)};
    plane.melted_mass_fraction_se = jackknife_standard_error(out.melted_mass_fraction);
}

}  // namespace

AxialOpticalDepth::Settings laser_depth_settings(const model::Case& c, double grain_speed_m_s) {
    const LaserBeam beam(c.laser);
    const double depth = c.domain.depth_m;
    const double focus = std::clamp(c.laser.focus_z_m, 0.0, depth);
    const double w0 = 0.5 * c.laser.waist_diameter_m;
    // The pixels follow the rays: a pixel at the waist of xi is xi w(z) / w0 at z.
    const double narrowest = beam.radius_m(focus), spread = narrowest / w0;
    AxialOpticalDepth::Settings s;
    s.focus_z_m = c.laser.focus_z_m;
    s.rayleigh_m = beam.rayleigh_length_m();
    s.pixel_m = std::clamp(narrowest / 10.0, 5e-6, 50e-6) / spread;
    s.pixel_m = std::max(s.pixel_m, 2.0 * w0 / 200.0);  // at most 400 pixels a side
    s.half_width_m = 2.0 * w0 + s.pixel_m;              // the beam's extent (2 w) on the rays
    s.depth_m = depth;
    s.layer_m = 0.1 * units::mm;
    s.sample_interval_s = 0.5 * std::min(s.pixel_m * spread, s.layer_m) / std::max(grain_speed_m_s, 0.1);
    s.extinction_efficiency = c.laser.extinction_efficiency;
    s.group_planes_m = c.domain.standoffs_m;
    s.groups = laser_jackknife_groups;
    return s;
}

LaserReport make_laser_report(const model::Case& c, const AxialOpticalDepth& depth,
                              const std::shared_ptr<const motion::DragFlightLaw>& drag,
                              const std::vector<int>* grain_class, std::size_t classes) {
    const LaserBeam beam(c.laser);
    const ShadowedBeam light(beam, depth);
    const std::vector<double>& standoffs = c.domain.standoffs_m;
    const std::size_t planes = standoffs.size();
    LaserReport r;
    r.power_w = c.laser.power_w;
    const bool with_errors = groups_at(depth, standoffs);
    r.groups = with_errors ? depth.groups() : 0;
    r.pixels = depth.pixels();
    r.pixel_m = depth.pixel_m();

    // The maps and the power reaching each plane.
    for (double s : standoffs) {
        LaserPlane p;
        p.z_m = s;
        const double scale = light.scale_at(s);
        const int n = r.pixels;
        p.pixel_scale = depth.ray_scale(s);
        const double area = r.pixel_m * r.pixel_m * p.pixel_scale * p.pixel_scale;
        p.intensity_w_m2.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
        double power = 0.0;
        for (int iy = 0; iy < n; ++iy)
            for (int ix = 0; ix < n; ++ix) {
                const double i = scale * light.unshadowed(ix, iy, s) * std::exp(-depth.optical_depth(ix, iy, s));
                p.intensity_w_m2[static_cast<std::size_t>(iy) * static_cast<std::size_t>(n) +
                                 static_cast<std::size_t>(ix)] = i;
                power += i * area;
            }
        p.power_w = power;
        p.attenuation = 1.0 - power / r.power_w;
        r.planes.push_back(std::move(p));
    }

    // What the grains above each plane took out of the beam: each sample of
    // a flight shadows Q pi r^2 I for the sample's interval, of the stream's
    // averaging time (the same samples as the optical depth).
    const FlightRecorder& rec = depth.recorder();
    const std::int64_t grains = rec.grains();
    const auto& flights = rec.flights();
    const double q = c.laser.extinction_efficiency;
    const double per_time = depth.settings().sample_interval_s / depth.averaging_time_s();
    std::vector<double> extinct_by_grain(static_cast<std::size_t>(grains) * planes, 0.0);
    r.crossing_temperature_k.assign(planes, std::vector<double>(static_cast<std::size_t>(grains), nan));
    r.crossing_melt_fraction.assign(planes, std::vector<double>(static_cast<std::size_t>(grains), nan));
    const GrainHeating heating(ThermalProperties::of(c));
    const double heating_step = 8.0 * depth.settings().sample_interval_s;  // four pixels at the grains' speed
    parallel_for(grains, [&](std::int64_t g) {
        const double radius = rec.radius_m(g);
        const double shadow = q * pi * radius * radius * per_time;
        double* extinct = extinct_by_grain.data() + static_cast<std::size_t>(g) * planes;
        const std::size_t first = rec.first_flight(g), last = rec.first_flight(g + 1);
        // Heating along the grain's flights, in time order.
        double h = 0.0;
        double last_z = -std::numeric_limits<double>::infinity();
        std::vector<char> crossed(planes, 0);
        const auto record = [&](std::size_t k, double enthalpy) {
            crossed[k] = 1;
            r.crossing_temperature_k[k][static_cast<std::size_t>(g)] = heating.temperature_k(enthalpy);
            r.crossing_melt_fraction[k][static_cast<std::size_t>(g)] = heating.melt_fraction(enthalpy);
        };
        for (std::size_t f = first; f < last; ++f) {
            const AxialOpticalDepth::Flight& flight = flights[f];
            depth.for_each_sample(flight, [&](double, const Vec3& p) {
                const double i = light.at(p);
                if (i == 0.0) return;
                for (std::size_t k = 0; k < planes; ++k)
                    if (p.z < standoffs[k]) extinct[k] += shadow * i;
            });
            // A plane crossed between two flights (in a contact): the enthalpy then.
            for (std::size_t k = 0; k < planes; ++k)
                if (!crossed[k] && last_z < standoffs[k] && flight.x0.z >= standoffs[k]) record(k, h);
            FlightRecorder::Walker walk(rec, flight);
            const auto sample = [&](double t, double& intensity, double& slip) {
                const motion::FlightState s = walk.at(t);
                const Vec3 gas = drag ? drag->drag().flow->velocity(s.position) : Vec3{0.0, 0.0, 0.0};
                intensity = light.at(s.position);
                slip = norm(gas - s.velocity);
                return s.position.z;
            };
            // Over the pixels, steps of the heating step; before and after,
            // out of the beam, only cooling (a time constant of milliseconds:
            // steps of 50 us), and nothing at all for a grain still at T0.
            double ta = 0, tb = 0;
            if (!depth.over_pixels(flight, ta, tb)) ta = tb = flight.t1;
            double intensity[3], slip[3];
            double z0 = sample(flight.t0, intensity[0], slip[0]);
            const auto integrate = [&](double from, double to, double step) {
                if (!(to > from)) return;
                const auto steps = static_cast<std::int64_t>(std::ceil((to - from) / step));
                const double dt = (to - from) / static_cast<double>(std::max<std::int64_t>(steps, 1));
                for (std::int64_t k = 0; k < steps; ++k) {
                    const double t = from + static_cast<double>(k) * dt;
                    sample(t + 0.5 * dt, intensity[1], slip[1]);
                    const double z1 = sample(k + 1 == steps ? to : t + dt, intensity[2], slip[2]);
                    const double h1 = h == 0.0 && intensity[0] == 0.0 && intensity[1] == 0.0 && intensity[2] == 0.0
                                          ? 0.0
                                          : heating.step(h, radius, dt, intensity, slip);
                    for (std::size_t p = 0; p < planes; ++p)
                        if (!crossed[p] && z0 < standoffs[p] && z1 >= standoffs[p])
                            record(p, h + (h1 - h) * (standoffs[p] - z0) / (z1 - z0));
                    h = h1;
                    z0 = z1;
                    intensity[0] = intensity[2];
                    slip[0] = slip[2];
                }
            };
            constexpr double cooling_step = 50e-6;
            integrate(flight.t0, ta, cooling_step);
            integrate(ta, tb, heating_step);
            integrate(tb, flight.t1, cooling_step);
            last_z = z0;
        }
    });

    // The jackknife's per-group sums beside the full ones (which keep their order: grain by grain).
    const auto groups = static_cast<std::size_t>(r.groups);
    const auto group_of = [&](std::int64_t g) { return jackknife_group(g, r.groups, grains); };
    for (std::size_t k = 0; k < planes; ++k) {
        LaserPlane& p = r.planes[k];
        for (std::int64_t g = 0; g < grains; ++g)
            p.extinct_w += extinct_by_grain[static_cast<std::size_t>(g) * planes + k];
        const double absorbed_share = std::min(c.powder.absorptivity / q, 1.0);
        p.absorbed_w = absorbed_share * p.extinct_w;
        p.scattered_w = p.extinct_w - p.absorbed_w;
        if (with_errors) shadow_errors(p, light, depth, k, r.power_w, absorbed_share);
        std::vector<std::pair<double, double>> temperatures;
        std::vector<Crossing> crossings;
        double mass = 0.0, melted = 0.0;
        std::vector<double> mass_by_group(groups, 0.0), melted_by_group(groups, 0.0);
        std::vector<double> class_mass(classes, 0.0), class_melted(classes, 0.0);
        for (std::int64_t g = 0; g < grains; ++g) {
            const double t = r.crossing_temperature_k[k][static_cast<std::size_t>(g)];
            if (std::isnan(t)) continue;
            const double m = sphere_mass_kg(c.powder.density_kg_m3, rec.radius_m(g));
            const double f = r.crossing_melt_fraction[k][static_cast<std::size_t>(g)];
            temperatures.emplace_back(t, m);
            mass += m;
            melted += m * f;
            if (with_errors) {
                const int group = group_of(g);
                crossings.push_back({t, m, group});
                mass_by_group[static_cast<std::size_t>(group)] += m;
                melted_by_group[static_cast<std::size_t>(group)] += m * f;
            }
            if (grain_class && classes > 0) {
                const int cl = (*grain_class)[static_cast<std::size_t>(g)];
                if (cl >= 0 && static_cast<std::size_t>(cl) < classes) {
                    class_mass[static_cast<std::size_t>(cl)] += m;
                    class_melted[static_cast<std::size_t>(cl)] += m * f;
                }
            }
        }
        p.grains = static_cast<std::int64_t>(temperatures.size());
        p.temperature_k = weighted_percentiles(std::move(temperatures));
        p.melted_mass_fraction = mass > 0.0 ? melted / mass : nan;
        if (with_errors) crossing_errors(p, std::move(crossings), mass_by_group, melted_by_group);
        for (std::size_t cl = 0; cl < classes; ++cl)
            p.class_melted_mass_fraction.push_back(class_mass[cl] > 0.0 ? class_melted[cl] / class_mass[cl] : nan);
    }
    if (!r.planes.empty()) {
        std::size_t deepest = 0;
        for (std::size_t k = 1; k < planes; ++k)
            if (standoffs[k] > standoffs[deepest]) deepest = k;
        const LaserPlane& p = r.planes[deepest];
        r.energy_balance = (r.power_w - p.power_w - p.extinct_w) / r.power_w;
    }
    return r;
}

}  // namespace dedstream::observe
