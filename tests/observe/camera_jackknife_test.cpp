// The camera's width errors: the delete-a-group jackknife over groups of
// consecutive grains (observe/camera.hpp, docs/theory/camera.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <vector>

#include "dedstream/core/parallel.hpp"
#include "dedstream/inflow/resolved_stream.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/motion/flight_law.hpp"
#include "dedstream/observe/camera.hpp"
#include "dedstream/simulation.hpp"
#include "observe/fanned_flights.hpp"

using namespace dedstream;
using namespace dedstream::observe;

namespace {

// The grains of `imaged` (sorted) in the k-th of `groups` equal stretches: positions p with p * groups / N = k.
std::vector<std::int64_t> stretch(const std::vector<std::int64_t>& imaged, int groups, int k) {
    std::vector<std::int64_t> out;
    const auto n = static_cast<std::int64_t>(imaged.size());
    for (std::int64_t p = 0; p < n; ++p)
        if (p * groups / n == k) out.push_back(imaged[static_cast<std::size_t>(p)]);
    return out;
}

std::vector<std::int64_t> without(const std::vector<std::int64_t>& all, const std::vector<std::int64_t>& left_out) {
    std::vector<std::int64_t> out;
    std::set_difference(all.begin(), all.end(), left_out.begin(), left_out.end(), std::back_inserter(out));
    return out;
}

// A recorder of a run's own flights (the run's camera draws from the same), with every entered grain.
struct RecordedRun {
    FlightRecorder flights;
    std::vector<std::int64_t> grains;
    RunResult result;
    explicit RecordedRun(const model::Case& c)
        : flights(motion::FlightLaw::of(c), inflow::ResolvedStream(c).drag), result(run(c, flights)) {
        flights.finish();
        for (std::int64_t g = 0; g < flights.grains(); ++g)
            if (flights.entered(g)) grains.push_back(g);
    }
    static RunResult run(const model::Case& c, FlightRecorder& rec) {
        RunOptions o;
        o.observers.push_back(&rec);
        return run_case(c, o);
    }
};

// A case with contacts and drag (the chords of the drag law's pieces), short enough to image every grain.
model::Case drag_case(std::int64_t grains) {
    model::Case c = model::default_case();
    c.powder.grains = grains;
    c.observe.outputs = {"camera"};
    c.gas.model = model::GasModel::uniform;
    c.gas.velocity_m_s = {0.0, 0.0, 3.0};
    return c;
}

}  // namespace

// The jackknife's rows against brute force: each group left out by rendering
// the other nine groups' grains as an image of their own. full - group's row
// sums the same additions in another order (the full image's chunks, then a
// subtraction), so the rows agree to round-off (measured: within 1e-15 of the
// row's peak); a width could differ only where a pixel sits within round-off
// of 14 % of the peak, which none of these does, so the widths and the errors
// agree exactly.
TEST(CameraJackknife, LeaveOneGroupOutRowsMatchRenderingTheOtherGroupsAlone) {
    const model::Case c = drag_case(2500);
    const RecordedRun run(c);
    ASSERT_TRUE(run.result.camera.has_value());
    const CameraImage& from_run = *run.result.camera;
    ASSERT_EQ(from_run.grains, static_cast<std::int64_t>(run.grains.size()));  // no steady window: every grain
    std::vector<double> planes = caustic_planes_m(c);
    planes.push_back(planes.back());  // a plane twice: the same row, the same numbers
    planes.push_back(1.0);            // outside the image: NaN
    const CameraImage image =
        render_camera(run.flights, from_run.grid, from_run.extinction, from_run.window_s, run.grains, planes);
    ASSERT_EQ(image.optical_depth, from_run.optical_depth);  // the run's camera is this rendering
    ASSERT_EQ(image.group_rows.groups, camera_jackknife_groups);
    const std::int64_t columns = image.grid.columns;
    std::vector<CameraImage> brute;  // group k left out
    for (int k = 0; k < camera_jackknife_groups; ++k)
        brute.push_back(render_camera(run.flights, image.grid, image.extinction, image.window_s,
                                      without(run.grains, stretch(run.grains, camera_jackknife_groups, k))));
    int compared = 0;
    for (std::size_t p = 0; p < planes.size(); ++p) {
        const CameraImage::Width& w = image.width14[p];
        if (image.row_nearest(planes[p]) < 0) {
            EXPECT_TRUE(std::isnan(w.width_m) && std::isnan(w.width_se_m));
            continue;
        }
        EXPECT_EQ(w.width_m, from_run.width14[std::min(p, from_run.width14.size() - 1)].width_m);
        std::vector<double> brute_widths;
        for (int k = 0; k < camera_jackknife_groups; ++k) {
            const std::vector<double> row = image.leave_out_row(k, p);
            const std::int64_t r = image.row_nearest(planes[p]);
            double peak = 0.0;
            for (std::int64_t i = 0; i < columns; ++i)
                peak = std::max(peak, brute[static_cast<std::size_t>(k)].at(i, r));
            for (std::int64_t i = 0; i < columns; ++i)
                ASSERT_NEAR(row[static_cast<std::size_t>(i)], brute[static_cast<std::size_t>(k)].at(i, r), 1e-13 * peak)
                    << planes[p];
            brute_widths.push_back(brute[static_cast<std::size_t>(k)].width14_m(planes[p]));
            const double jackknife_row = width14_of_row(row.data(), columns, image.grid.pixel_m);
            if (std::isnan(brute_widths.back())) {
                EXPECT_TRUE(std::isnan(jackknife_row));
            } else {
                EXPECT_EQ(jackknife_row, brute_widths.back()) << planes[p] << " group " << k;
            }
        }
        const double se = jackknife_standard_error(brute_widths);
        if (std::isnan(se)) {
            EXPECT_TRUE(std::isnan(w.width_se_m)) << planes[p];
        } else {
            EXPECT_EQ(w.width_se_m, se) << planes[p];
        }
        compared += std::isfinite(se) ? 1 : 0;
    }
    EXPECT_GT(compared, 40);
    EXPECT_EQ(image.width14[planes.size() - 3].width_se_m, image.width14[planes.size() - 2].width_se_m);
}

TEST(CameraJackknife, StandardErrorIsTheDeleteAGroupFormula) {
    // Leave-one-out values 1, 2, 3: mean 2, sum of squares 2, sqrt(2/3 * 2).
    EXPECT_DOUBLE_EQ(jackknife_standard_error({1.0, 2.0, 3.0}), std::sqrt(4.0 / 3.0));
    EXPECT_EQ(jackknife_standard_error({2.5, 2.5, 2.5, 2.5}), 0.0);
    EXPECT_TRUE(std::isnan(jackknife_standard_error({1.0})));                // fewer than two groups
    EXPECT_TRUE(std::isnan(jackknife_standard_error({1.0, std::nan("")})));  // a leave-one-out row without shadow
}

// Fewer grains than groups: a group per grain; one grain: no error.
TEST(CameraJackknife, FewGrainsMakeFewerGroupsAndOneGrainNoError) {
    FlightRecorder rec(motion::FlightLaw({0, 0, 9.81}));
    for (std::int64_t g = 0; g < 4; ++g) {
        rec.on_grain_inserted(g, 0.0, {}, {}, 20e-6);
        rec.on_free_flight(g, 0.0, {0.1e-3 * static_cast<double>(g), 0, 0.1e-3}, {0.0, 0, 1.0});
        rec.on_grain_left(g, 3e-3, {}, {});
    }
    rec.finish();
    const CameraGrid grid = CameraGrid::covering(0.05e-3, 1e-3, 0.0, 2e-3);
    const CameraImage four = render_camera(rec, grid, 1.0, 1e-3, {0, 1, 2, 3}, {1e-3});
    EXPECT_EQ(four.group_rows.groups, 4);
    // Leaving out a grain at an edge takes the width in by 2 pixels, an inner one leaves it: widths 5, 7, 7, 5 pixels
    // of the full 7: a spread of 1 pixel about 6.
    EXPECT_NEAR(four.width14[0].width_se_m, std::sqrt(3.0 / 4.0 * 4.0) * 0.05e-3, 1e-15);
    const CameraImage one = render_camera(rec, grid, 1.0, 1e-3, {2}, {1e-3});
    EXPECT_EQ(one.group_rows.groups, 1);
    EXPECT_TRUE(std::isnan(one.width14[0].width_se_m));
    EXPECT_DOUBLE_EQ(one.width14[0].width_m, 0.05e-3);
}

// The error is calibrated: over independent seeds of a small stream (3000
// grains of the default case without contacts, 0.05 mm pixels, seeds 1000 to
// 1015), the spread of a plane's width from seed to seed against the root
// mean square of the runs' own jackknife errors. Measured:
//
//   z mm   width mm   sd over seeds mm   rms jackknife se mm   ratio
//   10     3.747      0.151              0.235                 1.55
//   13     2.581      0.098              0.155                 1.58
//   16     4.184      0.215              0.396                 1.84
//   20     7.844      0.275              0.586                 2.13
//
// So the error is conservative: the width is the span of the OUTERMOST pixels
// over the threshold, an extreme-like statistic of the noisy tail pixels, for
// which the jackknife is known to overstate the variance (48 seeds, 1000 or
// 10 000 grains, Poisson timing or a sub-pixel edge gave 1.1 to 2.7, mostly
// 1.6 to 2.3: docs/notes/2026-12-25-camera-jackknife.md). Within a factor of 2 at the planes about the
// stand-off (10 and 13 mm), never below the spread and within 2.5 of it anywhere.
TEST(CameraJackknife, StandardErrorMatchesTheSpreadOverSeeds) {
    model::Case c = model::default_case();
    c.powder.grains = 3000;
    c.contact.enabled = false;
    c.observe.outputs = {"camera"};
    const std::vector<double> planes = {10e-3, 13e-3, 16e-3, 20e-3};
    const int seeds = 16;
    std::vector<double> sum(planes.size()), squares(planes.size()), se_squares(planes.size());
    for (int s = 0; s < seeds; ++s) {
        c.run.seed = 1000 + static_cast<std::uint64_t>(s);
        const RunResult r = run_case(c);
        ASSERT_TRUE(r.camera.has_value());
        for (std::size_t p = 0; p < planes.size(); ++p) {
            const auto w =
                std::find_if(r.camera->width14.begin(), r.camera->width14.end(),
                             [&](const CameraImage::Width& x) { return std::abs(x.z_m - planes[p]) < 1e-9; });
            ASSERT_NE(w, r.camera->width14.end());
            ASSERT_TRUE(std::isfinite(w->width_m) && std::isfinite(w->width_se_m));
            sum[p] += w->width_m;
            squares[p] += w->width_m * w->width_m;
            se_squares[p] += w->width_se_m * w->width_se_m;
        }
    }
    for (std::size_t p = 0; p < planes.size(); ++p) {
        const double mean = sum[p] / seeds;
        const double spread = std::sqrt((squares[p] - seeds * mean * mean) / (seeds - 1));
        const double rms_se = std::sqrt(se_squares[p] / seeds);
        std::printf("z %.0f mm: width mean %.4f mm, sd over seeds %.4f mm, rms jackknife se %.4f mm\n", planes[p] * 1e3,
                    mean * 1e3, spread * 1e3, rms_se * 1e3);
        const bool about_the_standoff = planes[p] <= 13e-3;
        EXPECT_LT(rms_se, (about_the_standoff ? 2.0 : 2.5) * spread) << planes[p];
        EXPECT_GT(rms_se, (about_the_standoff ? 0.5 : 1.0) * spread) << planes[p];
    }
}

// The same group rows and errors whatever the threads: fixed chunks, each
// with its own groups' rows, summed in chunk order.
TEST(CameraJackknife, ErrorsAreTheSameWhateverTheThreadCount) {
    FlightRecorder rec(motion::FlightLaw({0, 0, 9.81}));
    test_support::record_fanned_flights(rec, 20000);
    std::vector<std::int64_t> grains;  // two in three: groups of unequal grain-number spans
    for (std::int64_t g = 0; g < 20000; ++g)
        if (g % 3 != 0) grains.push_back(g);
    const CameraGrid grid = CameraGrid::covering(0.05e-3, 1e-3, 0.0, 2e-3);
    const std::vector<double> planes = {0.5e-3, 1e-3, 1.5e-3, 2e-3};
    const int threads = parallel_threads();
    set_parallel_threads(1);
    const CameraImage one = render_camera(rec, grid, 1.0, 1e-3, grains, planes);
    set_parallel_threads(2);
    const CameraImage two = render_camera(rec, grid, 1.0, 1e-3, grains, planes);
    set_parallel_threads(threads);
    ASSERT_EQ(one.optical_depth, two.optical_depth);
    ASSERT_EQ(one.group_rows.depth, two.group_rows.depth);
    ASSERT_EQ(one.width14.size(), planes.size());
    for (std::size_t p = 0; p < planes.size(); ++p) {
        EXPECT_TRUE(std::isfinite(one.width14[p].width_se_m)) << planes[p];
        EXPECT_EQ(one.width14[p].width_se_m, two.width14[p].width_se_m) << planes[p];
    }
}
