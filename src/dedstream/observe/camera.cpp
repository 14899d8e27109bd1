#include "dedstream/observe/camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/input_error.hpp"
#include "dedstream/core/parallel.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/model/size_distribution.hpp"

namespace dedstream::observe {

namespace {

double component(const Vec3& v, int axis) { return axis == 0 ? v.x : v.z; }

// The s in [s0, s1] where a + b s + c s^2 / 2 = edge, on a stretch where the
// path is monotone along this axis and crosses the edge (so one root lies there).
double crossing(double a, double b, double c, double edge, double s0, double s1) {
    const double qa = 0.5 * c, qc = a - edge;
    double s;
    if (qa == 0.0) {
        s = b != 0.0 ? -qc / b : s0;
    } else {
        // The two roots without cancellation; the one in the stretch is ours.
        const double disc = std::max(0.0, b * b - 4.0 * qa * qc);
        const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
        const double r1 = q != 0.0 ? qc / q : s0, r2 = q / qa;
        const double mid = 0.5 * (s0 + s1);
        s = std::abs(r1 - mid) <= std::abs(r2 - mid) ? r1 : r2;
    }
    return std::clamp(s, s0, s1);
}

}  // namespace

CameraGrid CameraGrid::covering(double pixel_m, double half_width_m, double top_m, double bottom_m) {
    CameraGrid g;
    g.pixel_m = pixel_m;
    // Pixel i covers [(i - 1/2) dx, (i + 1/2) dx).
    const auto index = [&](double x) { return static_cast<std::int64_t>(std::floor(x / pixel_m + 0.5)); };
    g.first_column = index(-half_width_m);
    g.columns = index(half_width_m) - g.first_column + 1;
    g.first_row = index(top_m);
    g.rows = index(bottom_m) - g.first_row + 1;
    return g;
}

CameraGrid camera_grid_of(const model::Case& c) {
    // The domain box's top: a little above z = 0, where grains spawn on tilted outlet discs.
    const double top = -inflow::inlet_margin_m(c.nozzle, model::SizeDistribution::of(c.powder).max_radius_m());
    return CameraGrid::covering(c.observe.camera_pixel_m, c.domain.half_width_m, top, c.domain.depth_m);
}

void validate_camera(const model::Case& c, const KeyText& keys) {
    if (std::find(c.observe.outputs.begin(), c.observe.outputs.end(), "camera") == c.observe.outputs.end()) return;
    const double pixels =
        2.0 * c.domain.half_width_m / c.observe.camera_pixel_m * (c.domain.depth_m / c.observe.camera_pixel_m);
    if (pixels > max_camera_pixels)
        throw InputError(fmt::format(
            "invalid value for observe.camera_pixel_mm: {} (allowed: at most {:.0e} pixels over the domain's x and "
            "z; with domain.half_width_mm = {} and domain.depth_mm = {} that is a pixel of at least {:.3g} mm)",
            keys.value("observe.camera_pixel_mm"), max_camera_pixels, keys.value("domain.half_width_mm"),
            keys.value("domain.depth_mm"),
            std::sqrt(2.0 * c.domain.half_width_m * c.domain.depth_m / max_camera_pixels) / units::mm));
}

std::int64_t CameraImage::row_nearest(double z_m) const {
    const std::int64_t row = std::llround(z_m / grid.pixel_m) - grid.first_row;
    return row < 0 || row >= grid.rows ? -1 : row;
}

double CameraImage::width14_m(double z_m) const {
    const std::int64_t row = row_nearest(z_m);
    if (row < 0) return std::numeric_limits<double>::quiet_NaN();
    return width14_of_row(&optical_depth[static_cast<std::size_t>(row * grid.columns)], grid.columns, grid.pixel_m);
}

std::vector<double> CameraImage::leave_out_row(int group, std::size_t plane) const {
    const auto columns = static_cast<std::size_t>(grid.columns);
    const std::int64_t row = group_rows.row[plane];
    std::vector<double> out(columns, 0.0);
    if (row < 0) return out;
    const double* full = &optical_depth[static_cast<std::size_t>(row) * columns];
    const double* own = &group_rows.depth[(static_cast<std::size_t>(group) * group_rows.planes() + plane) * columns];
    for (std::size_t i = 0; i < columns; ++i) out[i] = full[i] - own[i];
    return out;
}

double width14_of_row(const double* row, std::int64_t columns, double pixel_m) {
    double peak = 0.0;
    for (std::int64_t i = 0; i < columns; ++i) peak = std::max(peak, row[i]);
    if (!(peak > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const double threshold = 0.14 * peak;
    std::int64_t lo = columns, hi = -1;
    for (std::int64_t i = 0; i < columns; ++i)
        if (row[i] >= threshold) {
            lo = std::min(lo, i);
            hi = i;
        }
    return static_cast<double>(hi - lo + 1) * pixel_m;
}

double CameraImage::integral_m2() const {
    double sum = 0.0;
    for (double t : optical_depth) sum += t;
    return sum * grid.pixel_m * grid.pixel_m;
}

void render_quadratic(const Vec3& a, const Vec3& b, const Vec3& c, double duration, double weight,
                      const CameraGrid& grid, std::vector<double>& image, const RowTap& tap) {
    if (!(duration > 0.0)) return;
    const double dx = grid.pixel_m;
    const auto at = [&](int axis, double s) {
        return component(a, axis) + component(b, axis) * s + 0.5 * component(c, axis) * s * s;
    };
    // The path is monotone along each axis between these instants (where its velocity along the axis is zero).
    thread_local std::vector<double> breaks, times;
    breaks.assign({0.0, duration});
    for (int axis : {0, 1}) {
        const double ca = component(c, axis);
        if (ca != 0.0) {
            const double s = -component(b, axis) / ca;
            if (s > 0.0 && s < duration) breaks.push_back(s);
        }
    }
    std::sort(breaks.begin(), breaks.end());
    times = breaks;
    for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
        const double s0 = breaks[k], s1 = breaks[k + 1];
        for (int axis : {0, 1}) {
            const double p0 = at(axis, s0), p1 = at(axis, s1);
            // The pixel edges (j + 1/2) dx strictly between p0 and p1.
            const double lo = std::min(p0, p1), hi = std::max(p0, p1);
            const auto first = static_cast<std::int64_t>(std::floor(lo / dx - 0.5)) + 1;
            const auto last = static_cast<std::int64_t>(std::ceil(hi / dx - 0.5)) - 1;
            for (std::int64_t j = first; j <= last; ++j)
                times.push_back(crossing(component(a, axis), component(b, axis), component(c, axis),
                                         (static_cast<double>(j) + 0.5) * dx, s0, s1));
        }
    }
    std::sort(times.begin(), times.end());
    // Between two successive crossings the centre is over one pixel: the one its midpoint is over.
    for (std::size_t k = 0; k + 1 < times.size(); ++k) {
        const double span = times[k + 1] - times[k];
        if (!(span > 0.0)) continue;
        const double m = 0.5 * (times[k] + times[k + 1]);
        const std::int64_t i = static_cast<std::int64_t>(std::floor(at(0, m) / dx + 0.5)) - grid.first_column;
        const std::int64_t r = static_cast<std::int64_t>(std::floor(at(1, m) / dx + 0.5)) - grid.first_row;
        if (i < 0 || i >= grid.columns || r < 0 || r >= grid.rows) continue;
        image[static_cast<std::size_t>(r * grid.columns + i)] += weight * span;
        if (tap.slots) {
            const int slot = (*tap.slot_of_row)[static_cast<std::size_t>(r)];
            if (slot >= 0) tap.slots[static_cast<std::size_t>(slot * grid.columns + i)] += weight * span;
        }
    }
}

namespace {

// Adds weight * (time over each pixel) of one flight to `image`.
void render_flight(const FlightRecorder& rec, const FlightRecorder::Flight& f, double weight, const CameraGrid& grid,
                   std::vector<double>& image, const RowTap& tap) {
    const motion::DragFlightLaw* drag = rec.drag();
    if (!drag) {
        render_quadratic(f.x0, f.v0, rec.law().gravity(), f.t1 - f.t0, weight, grid, image, tap);
        return;
    }
    // Chords of the drag law's pieces: a chord of length h departs from the
    // path by at most |x''| h^2 / 8 (in the image's plane), kept below the tolerance.
    drag->walk(f.t0, f.x0, f.v0, rec.radius_m(f.grain), [&](const motion::DragPiece& p) {
        const double ua = std::max(f.t0, p.t0), ub = std::min(f.t1, p.t1());
        if (ub > ua) {
            const motion::AccelerationBox box = drag->acceleration_box(p);
            const double ax = std::max(std::abs(box.lo.x), std::abs(box.hi.x));
            const double az = std::max(std::abs(box.lo.z), std::abs(box.hi.z));
            const double bound = std::hypot(ax, az);
            const double n =
                std::ceil((ub - ua) * std::sqrt(bound / (8.0 * camera_chord_tolerance_pixels * grid.pixel_m)));
            const auto chords = std::max<std::int64_t>(1, static_cast<std::int64_t>(n));
            const double h = (ub - ua) / static_cast<double>(chords);
            Vec3 from = drag->position(p, ua);
            for (std::int64_t k = 1; k <= chords; ++k) {
                const double t = k == chords ? ub : ua + static_cast<double>(k) * h;
                const Vec3 to = drag->position(p, t);
                const double span = t - (ua + static_cast<double>(k - 1) * h);
                render_quadratic(from, (to - from) * (1.0 / span), Vec3{}, span, weight, grid, image, tap);
                from = to;
            }
        }
        return p.t1() < f.t1;
    });
}

// The image rows the planes read, each once: a slot per distinct row.
struct WatchedRows {
    std::vector<int> slot_of_row;    // per image row
    std::vector<int> slot_of_plane;  // -1: the plane is outside the image
    int slots = 0;
};

WatchedRows watched_rows(const CameraImage& image, const std::vector<double>& planes_m) {
    WatchedRows w;
    w.slot_of_row.assign(static_cast<std::size_t>(image.grid.rows), -1);
    for (double z : planes_m) {
        const std::int64_t row = image.row_nearest(z);
        if (row >= 0 && w.slot_of_row[static_cast<std::size_t>(row)] < 0)
            w.slot_of_row[static_cast<std::size_t>(row)] = w.slots++;
        w.slot_of_plane.push_back(row >= 0 ? w.slot_of_row[static_cast<std::size_t>(row)] : -1);
    }
    return w;
}

// One chunk of flights' group rows: the groups first_group .. of its flights, `slots` rows of `columns` each.
struct ChunkRows {
    int first_group = 0;
    std::vector<double> depth;  // [((group - first_group) * slots + slot) * columns + column]
};

// The chunks' group rows summed in chunk order (the same sums whatever the threads), one row per plane.
void add_group_rows(CameraImage& image, const std::vector<ChunkRows>& chunks, const WatchedRows& watched) {
    CameraImage::GroupRows& g = image.group_rows;
    const auto columns = static_cast<std::size_t>(image.grid.columns);
    const std::size_t planes = g.planes();
    g.depth.assign(static_cast<std::size_t>(g.groups) * planes * columns, 0.0);
    const std::size_t row_values = static_cast<std::size_t>(watched.slots) * columns;
    for (const ChunkRows& chunk : chunks) {
        const std::size_t held = row_values > 0 ? chunk.depth.size() / row_values : 0;
        for (std::size_t k = 0; k < held; ++k)
            for (std::size_t p = 0; p < planes; ++p) {
                const int slot = watched.slot_of_plane[p];
                if (slot < 0) continue;
                const double* from = &chunk.depth[k * row_values + static_cast<std::size_t>(slot) * columns];
                double* to = &g.depth[((static_cast<std::size_t>(chunk.first_group) + k) * planes + p) * columns];
                for (std::size_t i = 0; i < columns; ++i) to[i] += from[i];
            }
    }
}

// width14 and its jackknife standard error at each plane, from the full image and the groups' rows.
void measure_widths(CameraImage& image, const std::vector<double>& planes_m) {
    const CameraImage::GroupRows& g = image.group_rows;
    for (std::size_t p = 0; p < planes_m.size(); ++p) {
        CameraImage::Width w{planes_m[p], image.width14_m(planes_m[p]), std::numeric_limits<double>::quiet_NaN()};
        if (g.row[p] >= 0 && g.groups >= 2) {
            std::vector<double> leave_one_out;
            for (int k = 0; k < g.groups; ++k) {
                const std::vector<double> row = image.leave_out_row(k, p);
                leave_one_out.push_back(width14_of_row(row.data(), image.grid.columns, image.grid.pixel_m));
            }
            w.width_se_m = jackknife_standard_error(leave_one_out);
        }
        image.width14.push_back(w);
    }
}

}  // namespace

CameraImage render_camera(const FlightRecorder& rec, const CameraGrid& grid, double extinction, double window_s,
                          const std::vector<std::int64_t>& imaged, const std::vector<double>& planes_m, int groups) {
    CameraImage out;
    out.grid = grid;
    out.extinction = extinction;
    out.window_s = window_s;
    out.grains = static_cast<std::int64_t>(imaged.size());
    out.optical_depth.assign(grid.size(), 0.0);
    const WatchedRows watched = watched_rows(out, planes_m);
    CameraImage::GroupRows& group_rows = out.group_rows;
    for (double z : planes_m) group_rows.row.push_back(out.row_nearest(z));
    if (imaged.empty() || !(window_s > 0.0)) {
        measure_widths(out, planes_m);
        return out;
    }
    std::vector<std::int64_t> chosen = imaged;
    std::sort(chosen.begin(), chosen.end());
    // Group k holds the k-th of G equal stretches of the sorted grain numbers (G at most the grains).
    const auto grains = static_cast<std::int64_t>(chosen.size());
    group_rows.groups = static_cast<int>(std::min<std::int64_t>(std::max(groups, 1), grains));
    const auto group_of = [&](std::int64_t grain) {
        const auto position = std::lower_bound(chosen.begin(), chosen.end(), grain) - chosen.begin();
        return jackknife_group(position, group_rows.groups, grains);
    };
    // The imaged grains' flights in the order of grains and time (the finished recorder's), whatever order the
    // engine reported them in; so each group's flights are consecutive.
    std::vector<FlightRecorder::Flight> flights;
    std::vector<int> group_of_flight;
    for (const FlightRecorder::Flight& f : rec.flights())
        if (std::binary_search(chosen.begin(), chosen.end(), f.grain)) {
            flights.push_back(f);
            group_of_flight.push_back(group_of(f.grain));
        }
    // Fixed chunks, each into its own image, summed in order: the same sums
    // whatever the threads (at most 256 MB of partial images).
    const double image_bytes = static_cast<double>(grid.size()) * sizeof(double);
    const auto most = static_cast<std::int64_t>(std::clamp(256e6 / image_bytes, 1.0, 16.0));
    const std::int64_t n = static_cast<std::int64_t>(flights.size());
    const std::int64_t chunks = std::clamp<std::int64_t>(n / 1024, 1, most);
    std::vector<std::vector<double>> partial(static_cast<std::size_t>(chunks));
    std::vector<ChunkRows> partial_rows(static_cast<std::size_t>(chunks));
    const auto row_values = static_cast<std::size_t>(watched.slots * grid.columns);
    const double per_area = extinction * pi / (window_s * grid.pixel_m * grid.pixel_m);
    parallel_for(chunks, [&](std::int64_t k) {
        std::vector<double>& image = partial[static_cast<std::size_t>(k)];
        image.assign(grid.size(), 0.0);
        const std::int64_t begin = n * k / chunks, end = n * (k + 1) / chunks;
        if (begin == end) return;
        ChunkRows& rows = partial_rows[static_cast<std::size_t>(k)];
        rows.first_group = group_of_flight[static_cast<std::size_t>(begin)];
        const int last_group = group_of_flight[static_cast<std::size_t>(end - 1)];
        rows.depth.assign(static_cast<std::size_t>(last_group - rows.first_group + 1) * row_values, 0.0);
        for (std::int64_t i = begin; i < end; ++i) {
            const FlightRecorder::Flight& f = flights[static_cast<std::size_t>(i)];
            const double r = rec.radius_m(f.grain);
            const auto own = static_cast<std::size_t>(group_of_flight[static_cast<std::size_t>(i)] - rows.first_group);
            const RowTap tap{&watched.slot_of_row, rows.depth.data() + own * row_values};
            render_flight(rec, f, per_area * r * r, grid, image, tap);
        }
    });
    for (const auto& image : partial)
        for (std::size_t p = 0; p < image.size(); ++p) out.optical_depth[p] += image[p];
    add_group_rows(out, partial_rows, watched);
    measure_widths(out, planes_m);
    return out;
}

}  // namespace dedstream::observe
