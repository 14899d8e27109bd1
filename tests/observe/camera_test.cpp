#include "dedstream/observe/camera.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/parallel.hpp"
#include "dedstream/engines/domain_box.hpp"
#include "dedstream/gas/gas_model.hpp"
#include "dedstream/inflow/grain_supply.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/inflow/resolved_stream.hpp"
#include "dedstream/inflow/steady_state.hpp"
#include "dedstream/io/case_error.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/model/size_distribution.hpp"
#include "dedstream/motion/free_flight.hpp"
#include "dedstream/simulation.hpp"
#include "observe/fanned_flights.hpp"

using namespace dedstream;
using namespace dedstream::observe;

namespace {

CameraGrid small_grid() { return CameraGrid::covering(0.05e-3, 1e-3, 0.0, 2e-3); }

// Every grain's entry state, as the engine reports it (the inflow's).
struct Entries final : Observer {
    struct Entry {
        double t;
        Vec3 x, v;
        double r;
    };
    std::unordered_map<std::int64_t, Entry> by_grain;
    void on_grain_inserted(std::int64_t g, double t, const Vec3& x, const Vec3& v, double r) override {
        by_grain[g] = {t, x, v, r};
    }
};

model::Case camera_case() {
    model::Case c = model::default_case();
    c.powder.grains = 300;
    c.observe.outputs = {"camera"};
    return c;
}

// The closed-form integral Q sum pi r^2 t_g / T of the grains whose entries
// satisfy `imaged`, t_g from each grain's entry state (the parabola's exit).
template <class Imaged>
double closed_form_integral(const model::Case& c, const Entries& entries, double extinction, double window_s,
                            Imaged imaged) {
    const motion::DomainBox box = engines::domain_box_of(c);
    const Vec3 g = motion::FlightLaw::of(c).gravity();
    double sum = 0.0;
    for (const auto& [grain, e] : entries.by_grain) {
        if (!imaged(e)) continue;
        const double t = motion::time_to_exit(e.x, e.v, g, box);
        EXPECT_TRUE(std::isfinite(t)) << grain;
        sum += extinction * pi * e.r * e.r * t;
    }
    return sum / window_s;
}

}  // namespace

TEST(Camera, GridCentresPixelsOnTheAxisAndOnMultiplesOfThePixel) {
    const CameraGrid g = small_grid();
    EXPECT_EQ(g.columns, 41);  // -20 .. 20
    EXPECT_EQ(g.rows, 41);     // 0 .. 40
    EXPECT_DOUBLE_EQ(g.x_m(20), 0.0);
    EXPECT_NEAR(g.z_m(40), 2e-3, 1e-18);
}

// A grain falling straight down at a constant speed spends dz / v over every
// row it crosses in full, and the parts of the first and last rows.
TEST(Camera, AStraightFallSpendsPixelOverSpeedInEachRow) {
    const CameraGrid g = small_grid();
    std::vector<double> image(g.size(), 0.0);
    const double v = 2.0, z0 = 0.31e-3, duration = 1e-3 / v;  // to z = 1.31 mm
    render_quadratic({0.01e-3, 0, z0}, {0, 0, v}, {}, duration, 1.0, g, image);
    const auto at = [&](std::int64_t row) { return image[static_cast<std::size_t>(row * g.columns + 20)]; };
    EXPECT_NEAR(at(6), (0.325e-3 - z0) / v, 1e-15);  // row 6 covers [0.275, 0.325) mm
    for (std::int64_t row = 7; row <= 25; ++row) EXPECT_NEAR(at(row), 0.05e-3 / v, 1e-15) << row;
    EXPECT_NEAR(at(26), (1.31e-3 - 1.275e-3) / v, 1e-15);
    double sum = 0.0;
    for (double t : image) sum += t;
    EXPECT_NEAR(sum, duration, 1e-15);
}

// A parabola through a turning point (rising, then falling) across columns
// and rows: the times per pixel add up to its duration, and each pixel's
// time equals a brute-force count of the path's instants over it.
TEST(Camera, AParabolaMatchesABruteForceCountPixelByPixel) {
    const CameraGrid g = small_grid();
    std::vector<double> image(g.size(), 0.0), brute(g.size(), 0.0);
    const Vec3 a{-0.8e-3, 0, 1.0e-3}, b{0.5, 0, -0.4}, c{0, 0, 1000.0};
    const double duration = 3e-3;
    render_quadratic(a, b, c, duration, 1.0, g, image);
    const int n = 3000000;
    const double dt = duration / n;
    for (int k = 0; k < n; ++k) {
        const double s = (k + 0.5) * dt;
        const double x = a.x + b.x * s, z = a.z + b.z * s + 0.5 * c.z * s * s;
        const auto i = static_cast<std::int64_t>(std::floor(x / g.pixel_m + 0.5)) - g.first_column;
        const auto r = static_cast<std::int64_t>(std::floor(z / g.pixel_m + 0.5)) - g.first_row;
        if (i >= 0 && i < g.columns && r >= 0 && r < g.rows) brute[static_cast<std::size_t>(r * g.columns + i)] += dt;
    }
    double sum = 0.0, brute_sum = 0.0;
    for (std::size_t p = 0; p < image.size(); ++p) {
        EXPECT_NEAR(image[p], brute[p], 2.0 * dt) << p;  // the count is off by at most a step at each end
        sum += image[p];
        brute_sum += brute[p];
    }
    EXPECT_GT(sum, 0.5 * duration);  // most of the path is in the image
    EXPECT_NEAR(sum, brute_sum, 1e-3 * sum);
}

// The image integral of a contact-free stream: sum tau dx dz = Q sum pi r^2
// t_g / T, t_g each grain's residence time in the domain box (the image
// covers it), in closed form from its entry state: the parabola's exit.
TEST(Camera, ImageIntegralIsTheShadowAreaTimesResidenceOverTheWindow) {
    model::Case c = camera_case();
    c.contact.enabled = false;
    c.observe.camera_extinction = 2.0;
    Entries entries;
    RunOptions o;
    o.observers.push_back(&entries);
    const RunResult r = run_case(c, o);
    ASSERT_TRUE(r.camera.has_value());
    const CameraImage& image = *r.camera;
    ASSERT_EQ(image.grains, 300);  // a batch this short has no steady window: every grain
    const double rate = inflow::insertion_rate_per_s(c.powder, c.process);
    EXPECT_DOUBLE_EQ(image.window_s, 300.0 / rate);
    const double expected =
        closed_form_integral(c, entries, 2.0, image.window_s, [](const Entries::Entry&) { return true; });
    // The engine removes a grain a nanosecond or two after its exact exit (its
    // exit events' slack; measured: up to 2.4 ns of a 2.3 ms flight), which
    // the camera sees: 6.5e-7 of the integral.
    EXPECT_NEAR(image.integral_m2(), expected, 1e-5 * expected);
    // The summary's widths: one per caustic plane.
    EXPECT_EQ(image.width14.size(), caustic_planes_m(c).size());
}

// A stream long enough for a steady window: only the window's grains are
// imaged, standing for their count / N_dot.
TEST(Camera, ASteadyWindowImagesOnlyItsGrainsOverTheirCountOverTheRate) {
    model::Case c = camera_case();
    c.contact.enabled = false;
    c.process.deposition_rate_kg_s = 1e-3 / 60.0;  // 1 g/min: few grains per flight time: a short batch has a window
    c.powder.grains = inflow::grains_for_steady_state(c, 200);
    Entries entries;
    RunOptions o;
    o.observers.push_back(&entries);
    const RunResult r = run_case(c, o);
    ASSERT_TRUE(r.camera.has_value());
    const observe::SteadyStateReport& w = r.stream.steady_state;
    ASSERT_EQ(w.grains, 200);
    ASSERT_GT(c.powder.grains, 400);  // most grains lie outside the window
    EXPECT_EQ(r.camera->grains, 200);
    const double rate = inflow::insertion_rate_per_s(c.powder, c.process);
    EXPECT_DOUBLE_EQ(r.camera->window_s, 200.0 / rate);
    const double expected = closed_form_integral(c, entries, 1.0, 200.0 / rate, [&](const Entries::Entry& e) {
        return e.t >= w.window_begin_s && e.t <= w.window_end_s;
    });
    EXPECT_NEAR(r.camera->integral_m2(), expected, 1e-5 * expected);
}

// A replayed inflow's rate is its own, (G - 1) / the span of its entry times.
TEST(Camera, ASuppliedInflowStandsForItsOwnRate) {
    model::Case c = camera_case();
    c.contact.enabled = false;
    c.powder.grains = 40;
    inflow::InflowSource source(c);
    std::vector<inflow::InflowGrain> grains;
    for (int k = 0; k < 40; ++k) {
        inflow::InflowGrain g = *source.next();
        g.time_s = 1e-4 + 2.5e-5 * k;  // 40 grains over 0.975 ms: 40 per ms, not the case's rate
        grains.push_back(g);
    }
    inflow::ListedSupply supply(grains);
    Entries entries;
    RunOptions o;
    o.supply = &supply;
    o.observers.push_back(&entries);
    const RunResult r = run_case(c, o);
    ASSERT_TRUE(r.camera.has_value());
    const double window = 40.0 / (39.0 / 0.975e-3);
    EXPECT_NEAR(r.camera->window_s, window, 1e-12 * window);
    const double expected = closed_form_integral(c, entries, 1.0, window, [](const Entries::Entry&) { return true; });
    EXPECT_NEAR(r.camera->integral_m2(), expected, 1e-5 * expected);
}

// An independent rendering of the same grains: every free flight the engine
// reports (the camera's own paths, as the density sampler follows them),
// sampled at the midpoints of steps of dt and each sample binned with
// weight dt into the pixel it lies over: a count, no edge crossings.
class BruteCamera final : public Observer {
public:
    BruteCamera(const model::Case& c, double dt)
        : law_(motion::FlightLaw::of(c)), drag_(inflow::ResolvedStream(c).drag), dt_(dt) {}
    void on_grain_inserted(std::int64_t g, double, const Vec3&, const Vec3&, double r) override { radius_[g] = r; }
    void on_free_flight(std::int64_t g, double t, const Vec3& x, const Vec3& v) override {
        close(g, t);
        open_[g] = {t, x, v};
    }
    void on_contact_began(const ContactRecord& c) override {
        close(c.grain_i, c.onset_time_s);
        close(c.grain_j, c.onset_time_s);
    }
    void on_grain_left(std::int64_t g, double t, const Vec3&, const Vec3&) override { close(g, t); }
    CameraImage image(const CameraImage& like) const {
        CameraImage out = like;
        std::fill(out.optical_depth.begin(), out.optical_depth.end(), 0.0);
        const CameraGrid& grid = like.grid;
        const double per_area = like.extinction * pi / (like.window_s * grid.pixel_m * grid.pixel_m);
        for (const Flight& f : flights_) {
            // Named copies, not structured bindings: clang 14 cannot capture those in the lambdas below.
            const double t0 = f.t0, t1 = f.t1;
            const Vec3 x0 = f.x0, v0 = f.v0;
            const std::int64_t g = f.grain;
            const double w = per_area * radius_.at(g) * radius_.at(g);
            const auto add = [&](const Vec3& p, double span) {
                const auto i = static_cast<std::int64_t>(std::floor(p.x / grid.pixel_m + 0.5)) - grid.first_column;
                const auto k = static_cast<std::int64_t>(std::floor(p.z / grid.pixel_m + 0.5)) - grid.first_row;
                if (i >= 0 && i < grid.columns && k >= 0 && k < grid.rows)
                    out.optical_depth[static_cast<std::size_t>(k * grid.columns + i)] += w * span;
            };
            const auto steps = static_cast<std::int64_t>(std::ceil((t1 - t0) / dt_));
            const double h = (t1 - t0) / static_cast<double>(steps);
            if (!drag_) {
                for (std::int64_t k = 0; k < steps; ++k)
                    add(law_.advance_position(x0, v0, (static_cast<double>(k) + 0.5) * h), h);
                continue;
            }
            std::int64_t k = 0;
            drag_->walk(t0, x0, v0, radius_.at(g), [&](const motion::DragPiece& p) {
                for (; k < steps; ++k) {
                    const double t = t0 + (static_cast<double>(k) + 0.5) * h;
                    if (t > p.t1()) return true;
                    add(drag_->position(p, t), h);
                }
                return false;
            });
        }
        return out;
    }

private:
    struct Flight {
        std::int64_t grain;
        double t0, t1;
        Vec3 x0, v0;
    };
    struct Open {
        double t0;
        Vec3 x0, v0;
    };
    void close(std::int64_t g, double t) {
        const auto it = open_.find(g);
        if (it == open_.end()) return;
        if (t > it->second.t0) flights_.push_back({g, it->second.t0, t, it->second.x0, it->second.v0});
        open_.erase(it);
    }
    motion::FlightLaw law_;
    std::shared_ptr<const motion::DragFlightLaw> drag_;
    double dt_;
    std::unordered_map<std::int64_t, double> radius_;
    std::unordered_map<std::int64_t, Open> open_;
    std::vector<Flight> flights_;
};

// The widths at 14 % of each row's peak against that rendering, with
// contacts, in still gas (parabolas, exact edge crossings) and under drag
// (the drag law's pieces on chords). A sample stands for 0.05 us, a two
// hundredth of a pixel's crossing: the count's error per crossing is below
// 1 %, so a width may differ where a pixel's tau sits within 1 % of the
// threshold: a pixel at either edge.
TEST(Camera, WidthsMatchABruteForceRenderingOfTheSamePaths) {
    for (bool gas : {false, true}) {
        model::Case c = camera_case();
        c.powder.grains = 2000;
        if (gas) {  // drag flight: the chords of the drag law's pieces
            c.gas.model = model::GasModel::uniform;
            c.gas.velocity_m_s = {0.0, 0.0, 3.0};  // slower than the grains: they slow down
        }
        BruteCamera brute_camera(c, 0.05e-6);
        RunOptions o;
        o.observers.push_back(&brute_camera);
        const RunResult r = run_case(c, o);
        ASSERT_TRUE(r.camera.has_value());
        const CameraImage& image = *r.camera;
        const CameraImage brute = brute_camera.image(image);
        EXPECT_NEAR(brute.integral_m2(), image.integral_m2(), 1e-6 * image.integral_m2()) << gas;
        int compared = 0, equal = 0;
        // The brute image's width read independently: the pixel centres at >= 14 % of the row's peak, from
        // the leftmost's left edge to the rightmost's right edge.
        const auto brute_width = [&](double z) {
            const CameraGrid& grid = brute.grid;
            std::int64_t row = 0;
            for (std::int64_t k = 0; k < grid.rows; ++k)
                if (std::abs(grid.z_m(k) - z) < std::abs(grid.z_m(row) - z)) row = k;
            double peak = 0.0, left = 1.0, right = -1.0;
            for (std::int64_t i = 0; i < grid.columns; ++i) peak = std::max(peak, brute.at(i, row));
            for (std::int64_t i = 0; i < grid.columns; ++i)
                if (peak > 0.0 && brute.at(i, row) >= 0.14 * peak) {
                    left = std::min(left, grid.x_m(i));
                    right = std::max(right, grid.x_m(i));
                }
            return right >= left ? right - left + grid.pixel_m : std::numeric_limits<double>::quiet_NaN();
        };
        for (const auto& w : image.width14) {
            const double b = brute_width(w.z_m);
            if (!std::isfinite(w.width_m)) {
                EXPECT_FALSE(std::isfinite(b)) << w.z_m;
                continue;
            }
            ++compared;
            EXPECT_NEAR(b, w.width_m, 2.0 * image.grid.pixel_m + 1e-12) << gas << " z " << w.z_m;
            equal += std::abs(b - w.width_m) < 1e-12 ? 1 : 0;
        }
        EXPECT_GT(compared, 40) << gas;
        EXPECT_GE(equal, compared * 9 / 10) << gas << " " << equal << " of " << compared;
        const double at13 = image.width14_m(13e-3);
        EXPECT_GT(at13, 0.5e-3) << gas;  // the stream at 13 mm is a millimetre or two wide
        EXPECT_LT(at13, 5e-3) << gas;
    }
}

// The same image whatever the threads: fixed chunks summed in order.
TEST(Camera, TheImageIsTheSameWhateverTheThreadCount) {
    FlightRecorder rec(motion::FlightLaw({0, 0, 9.81}));
    test_support::record_fanned_flights(rec, 5000);
    std::vector<std::int64_t> grains(5000);
    std::iota(grains.begin(), grains.end(), std::int64_t{0});
    const CameraGrid grid = small_grid();
    set_parallel_threads(1);
    const CameraImage one = render_camera(rec, grid, 1.0, 1e-3, grains);
    set_parallel_threads(2);
    const CameraImage two = render_camera(rec, grid, 1.0, 1e-3, grains);
    set_parallel_threads(parallel_threads());
    ASSERT_EQ(one.optical_depth.size(), two.optical_depth.size());
    for (std::size_t p = 0; p < one.optical_depth.size(); ++p) ASSERT_EQ(one.optical_depth[p], two.optical_depth[p]);
    EXPECT_GT(one.integral_m2(), 0.0);
}

TEST(Camera, WidthIsTheSpanOfThePixelsAtFourteenPercentOfTheRowPeak) {
    CameraImage image;
    image.grid = small_grid();
    image.optical_depth.assign(image.grid.size(), 0.0);
    const std::int64_t row = 20;  // z = 1 mm
    const auto set = [&](std::int64_t col, double v) {
        image.optical_depth[static_cast<std::size_t>(row * image.grid.columns + col)] = v;
    };
    set(10, 0.139);  // below 14 % of 1
    set(12, 0.14);
    set(20, 1.0);
    set(25, 0.5);
    set(27, 0.14);
    set(30, 0.1);
    EXPECT_NEAR(image.width14_m(1e-3), 16 * 0.05e-3, 1e-15);  // columns 12 .. 27
    EXPECT_TRUE(std::isnan(image.width14_m(0.5e-3)));         // a row without shadow
    EXPECT_TRUE(std::isnan(image.width14_m(5e-3)));           // outside the image
}

namespace {
// Expects the case text to be refused with a message naming every fragment.
void expect_refused(const std::string& text, const std::vector<std::string>& fragments) {
    try {
        io::build_case(io::parse_case_text(text, "case.toml"));
        ADD_FAILURE() << "accepted: " << text;
    } catch (const io::CaseError& e) {
        for (const auto& f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
}
}  // namespace

TEST(Camera, BadKeysAreRefusedWithTheKeyValueAndRange) {
    expect_refused("[observe]\noutputs = [\"camera\"]\ncamera_pixel_mm = 0\n",
                   {"observe.camera_pixel_mm", "0", "0.001 <= value <= 5"});
    expect_refused("[observe]\noutputs = [\"camera\"]\ncamera_extinction = -1\n",
                   {"observe.camera_extinction", "-1", "0.01 <= value <= 10"});
    // Too many pixels for the domain.
    expect_refused("[observe]\noutputs = [\"camera\"]\ncamera_pixel_mm = 0.002\n",
                   {"observe.camera_pixel_mm", "0.002", "4e+07 pixels", "domain.half_width_mm", "0.00316"});
    // The same pixel is fine without the camera (the key does nothing then).
    EXPECT_NO_THROW(io::build_case(io::parse_case_text("[observe]\ncamera_pixel_mm = 0.002\n", "case.toml")));
}
