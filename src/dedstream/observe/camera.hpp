#pragma once
// The camera's view (output "camera"): what a camera beside the stream,
// looking along +y against a back light, sees on average over time. Each
// grain shadows Q pi r^2 of the image while its centre is over a pixel, so
// the time-averaged optical depth of pixel (x, z) is
//
//   tau(x, z) = sum_g Q pi r_g^2 t_g(x, z) / (T dx dz),
//
// t_g(x, z) the time grain g's centre spends over the pixel, T the time the
// imaged grains stand for (their count / the insertion rate). The image is
// what the back light shows through the stream, e^(-tau) (docs/theory/camera.md).
//
// The run's FlightRecorder keeps every free flight (its anchor state and
// end); render_camera() integrates each flight across the pixel grid after
// the run, when the steady-state window is known. Free flight
// under gravity alone is a parabola: the instants it crosses pixel edges are
// roots of quadratics, exact. Under gas drag the path is the drag law's
// pieces, followed on chords within `chord_tolerance_pixels` of the path (from the
// piece's bound on the acceleration). The few nanoseconds of each contact
// are left out (a pixel takes a grain microseconds to cross).
#include <cstdint>
#include <vector>

#include "dedstream/core/key_text.hpp"
#include "dedstream/core/vec3.hpp"
#include "dedstream/model/case.hpp"
#include "dedstream/observe/flight_recorder.hpp"
#include "dedstream/observe/jackknife.hpp"  // jackknife_standard_error

namespace dedstream::observe {

// Pixel (i, k) is centred on x = i dx, z = k dx: a column on the axis and a
// row on every multiple of the pixel (so the caustic's planes, multiples of
// its step, fall on row centres when the step is a multiple of the pixel).
struct CameraGrid {
    double pixel_m = 0.0;
    std::int64_t first_column = 0, columns = 0;  // i in [first_column, first_column + columns)
    std::int64_t first_row = 0, rows = 0;        // k in [first_row, first_row + rows)

    // The pixels that cover |x| <= half_width, top <= z <= bottom.
    static CameraGrid covering(double pixel_m, double half_width_m, double top_m, double bottom_m);
    double x_m(std::int64_t column) const { return static_cast<double>(first_column + column) * pixel_m; }
    double z_m(std::int64_t row) const { return static_cast<double>(first_row + row) * pixel_m; }
    std::size_t size() const { return static_cast<std::size_t>(columns * rows); }
};

struct CameraImage {
    CameraGrid grid;
    std::vector<double> optical_depth;  // [row * columns + column]
    double extinction = 1.0;            // Q
    double window_s = 0.0;              // T
    std::int64_t grains = 0;            // the grains imaged
    // The stream's width per row as camera studies read it: from the outer
    // edge of the outermost pixel at >= 14 % of the row's largest tau to that
    // of the outermost on the other side (NaN for a row without shadow).
    // width_se_m: the delete-a-group jackknife's standard error of width_m
    // (NaN with fewer than 2 groups of grains, or a leave-one-out row without shadow).
    struct Width {
        double z_m = 0.0, width_m = 0.0, width_se_m = 0.0;
    };
    std::vector<Width> width14;  // at the planes asked for (the caustic's)

    // What the jackknife reads: the imaged grains split into groups of
    // consecutive grain numbers (stretches of the stream in time), and each
    // group's own optical depth in the rows width14 reads, one row per plane.
    struct GroupRows {
        int groups = 0;                 // the groups that have grains
        std::vector<std::int64_t> row;  // per plane: the image row read (-1: outside the image)
        std::vector<double> depth;      // [(group * planes + plane) * columns + column]
        std::size_t planes() const { return row.size(); }
    };
    GroupRows group_rows;

    double at(std::int64_t column, std::int64_t row) const {
        return optical_depth[static_cast<std::size_t>(row * grid.columns + column)];
    }
    // The width at 14 % of the largest tau of the row whose centre is nearest z (NaN outside the image).
    double width14_m(double z_m) const;
    // The row whose centre is nearest z (-1 outside the image).
    std::int64_t row_nearest(double z_m) const;
    // The plane's row of the full image without the grains of group g.
    std::vector<double> leave_out_row(int group, std::size_t plane) const;
    // sum tau dx dz: the time-averaged shadow area Q sum pi r^2 t_g / T.
    double integral_m2() const;
};

// The most pixels an image may have (8 bytes each, and a partial image per
// chunk of flights while rendering).
inline constexpr double max_camera_pixels = 4e7;
// The camera's grid of a case: over the domain box's x and z.
CameraGrid camera_grid_of(const model::Case& c);
// Refuses (InputError) a camera with more than max_camera_pixels pixels.
void validate_camera(const model::Case& c, const KeyText& keys);

// A chord of a drag path departs from it by at most this share of a pixel (50 nm of a 0.05 mm pixel).
inline constexpr double camera_chord_tolerance_pixels = 1e-3;

// The groups of consecutive grains the camera's jackknife leaves out in turn.
inline constexpr int camera_jackknife_groups = 10;

// The image of the grains `imaged` (grain numbers; every flight of each) standing for window_s seconds, from
// the flights of a finished recorder, with width14 and its jackknife standard error at each of planes_m (the
// groups: `groups` stretches of consecutive imaged grains). The same image whatever the thread count.
CameraImage render_camera(const FlightRecorder& flights, const CameraGrid& grid, double extinction, double window_s,
                          const std::vector<std::int64_t>& imaged, const std::vector<double>& planes_m = {},
                          int groups = camera_jackknife_groups);

// The width at 14 % of the row's largest tau: from the outer edge of the outermost
// pixel at or above it to the other's (NaN for a row without shadow).
double width14_of_row(const double* row, std::int64_t columns, double pixel_m);

// Adds weight * (time over each pixel) of the path p(s) = a + b s + c s^2 / 2,
// s in [0, duration] (x and z only), to `image`: exact, from the instants the
// path crosses the pixels' edges. Exposed for the tests.
// `tap`, when given, receives the same additions to the rows it watches as well.
struct RowTap {
    const std::vector<int>* slot_of_row = nullptr;  // per image row: its slot, or -1 (unwatched)
    double* slots = nullptr;                        // [slot * columns + column]
};
void render_quadratic(const Vec3& a, const Vec3& b, const Vec3& c, double duration, double weight,
                      const CameraGrid& grid, std::vector<double>& image, const RowTap& tap = {});

}  // namespace dedstream::observe
