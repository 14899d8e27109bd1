#include "dedstream/sweep/sweep_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dedstream/core/input_error.hpp"
#include "dedstream/sweep/point_store.hpp"

using namespace dedstream;
using namespace dedstream::sweep;

namespace {
const char* spec_text = R"(
[grid]
"process.carrier_gas_l_min" = [2, 8]
"powder.radius_um" = [15, 45]
"process.deposition_rate_g_min" = [20, 50]
[set]
"powder.grains" = 60
)";

std::vector<SweepPoint> points() { return expand(parse_sweep_text(spec_text, "sweep.toml", ".", {})); }

std::filesystem::path fresh_dir(const std::string& name) {
    const auto d = std::filesystem::temp_directory_path() / ("dedstream_sweep_" + name);
    std::filesystem::remove_all(d);
    return d;
}

std::string read(const std::filesystem::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}
}  // namespace

TEST(SweepRunner, WritesOneRowPerPointWithTheDocumentedColumns) {
    const auto dir = fresh_dir("schema");
    const auto ps = points();
    const SweepOutcome r = run_sweep(ps, dir, {});
    EXPECT_EQ(r.computed, 8);
    EXPECT_FALSE(r.interrupted);
    std::istringstream csv(read(dir / "results.csv"));
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header.substr(0, header.find(",mass_fraction@13")),
              "process.carrier_gas_l_min,powder.radius_um,process.deposition_rate_g_min,grains,seed,seed_hex,"
              "contacts,mean_rebound_deg,fraction_13mm,fraction_20mm,stderr_13mm,stderr_20mm");
    // The spot's columns, per stand-off, from the library's measures (units in the names), then the waist.
    std::vector<std::string> columns;
    std::stringstream names(header);
    for (std::string name; std::getline(names, name, ',');) columns.push_back(name);
    for (const char* c :
         {"d86_mm@13", "d86_mm_se@13", "d4sigma_mm@20", "centroid_x_mm@13", "centroid_y_mm_se@20", "eta_1mm@13",
          "eta_0.5mm_se@20", "mass_fraction@20", "camera_width14_mm@13", "camera_width14_mm_se@13",
          "laser_attenuation@20", "laser_attenuation_se@20", "laser_power_at_plane_w_se@13",
          "laser_melted_mass_fraction_se@13", "laser_temperature_p90_k@13", "laser_temperature_p50_k_se@20",
          "laser_energy_balance", "waist_z_mm", "waist_d86_mm"})
        EXPECT_NE(std::find(columns.begin(), columns.end(), c), columns.end()) << c;
    const auto d86_13 =
        static_cast<std::size_t>(std::find(columns.begin(), columns.end(), "d86_mm@13") - columns.begin());
    std::string row;
    int rows = 0;
    while (std::getline(csv, row)) {
        ++rows;
        if (rows == 1) {
            // A spot cell holds the point's summary value.
            std::vector<std::string> all;
            std::stringstream cells_of(row);
            for (std::string cell; std::getline(cells_of, cell, ',');) all.push_back(cell);
            ASSERT_EQ(all.size(), columns.size());
            const auto stored = PointStore(dir).load(ps[0]);
            ASSERT_TRUE(stored);
            EXPECT_DOUBLE_EQ(std::stod(all[d86_13]),
                             stored->at("summary").at("work_plane").at("13").at("d86_mm").get<double>());
            EXPECT_EQ(row.substr(0, 9), "2,15,20,6");  // grid values, then grains = 60
            // The seed twice: as a number, and as hex text a spreadsheet keeps whole.
            std::vector<std::string> cells;
            std::stringstream cut(row);
            for (std::string cell; std::getline(cut, cell, ',');) cells.push_back(cell);
            ASSERT_GE(cells.size(), 6u);
            EXPECT_EQ(std::stoull(cells[5], nullptr, 16), std::stoull(cells[4]));
            EXPECT_EQ(cells[5].substr(0, 2), "0x");
        }
    }
    EXPECT_EQ(rows, 8);
    std::filesystem::remove_all(dir);
}

TEST(SweepRunner, ResumesAfterAnInterruptionToTheSameTable) {
    const auto ps = points();
    const auto whole = fresh_dir("whole");
    run_sweep(ps, whole, {});

    const auto cut = fresh_dir("cut");
    std::atomic<bool> stop{false};
    std::atomic<int> done{0};
    SweepOptions o;
    o.threads = 1;
    o.stop = &stop;
    o.after_point = [&](const SweepPoint&) {
        if (++done == 3) stop = true;  // "Ctrl-C" after three points
    };
    const SweepOutcome first = run_sweep(ps, cut, o);
    EXPECT_TRUE(first.interrupted);
    EXPECT_EQ(first.computed, 3);
    EXPECT_FALSE(std::filesystem::exists(cut / "results.csv")) << "an unfinished sweep must not look finished";

    // A stray partial file (a crash mid-write) must not count as a result.
    std::ofstream(cut / "points" / "garbage.json.partial") << "{";
    const SweepOutcome second = run_sweep(ps, cut, {});
    EXPECT_EQ(second.reused, 3);
    EXPECT_EQ(second.computed, 5);
    EXPECT_EQ(read(cut / "results.csv"), read(whole / "results.csv"));
    std::filesystem::remove_all(whole);
    std::filesystem::remove_all(cut);
}

TEST(SweepRunner, AChangedCaseIsRunAgainNotReused) {
    const auto dir = fresh_dir("changed");
    run_sweep(points(), dir, {});
    auto other = expand(parse_sweep_text(spec_text, "sweep.toml", ".", {"powder.friction_coefficient=0.5"}));
    const SweepOutcome r = run_sweep(other, dir, {});
    EXPECT_EQ(r.reused, 0);
    EXPECT_EQ(r.computed, 8);
    std::filesystem::remove_all(dir);
}

TEST(SweepRunner, ACorruptPointFileIsRunAgain) {
    const auto dir = fresh_dir("corrupt");
    const auto ps = points();
    run_sweep(ps, dir, {});
    std::ofstream(dir / "points" / (ps[2].id + ".json")) << "{\"case_toml\": 3";
    const SweepOutcome r = run_sweep(ps, dir, {});
    EXPECT_EQ(r.reused, 7);
    EXPECT_EQ(r.computed, 1);
    std::filesystem::remove_all(dir);
}

TEST(SweepRunner, ResultsDoNotDependOnTheThreadCount) {
    const auto ps = points();
    const auto one = fresh_dir("one"), two = fresh_dir("two");
    SweepOptions a, b;
    a.threads = 1;
    b.threads = 2;
    run_sweep(ps, one, a);
    run_sweep(ps, two, b);
    EXPECT_EQ(read(one / "results.csv"), read(two / "results.csv"));
    std::filesystem::remove_all(one);
    std::filesystem::remove_all(two);
}

// A sweep into a directory holding another sweep's results.csv, interrupted,
// left that table: complete-looking and of something else.
TEST(SweepRunner, AnotherSweepsTableIsRemovedAtTheStart) {
    const auto dir = fresh_dir("foreign_table");
    run_sweep(points(), dir, {});
    ASSERT_TRUE(std::filesystem::exists(dir / "results.csv"));
    auto other = expand(parse_sweep_text(spec_text, "sweep.toml", ".", {"powder.friction_coefficient=0.5"}));
    std::atomic<bool> stop{true};  // interrupted before its first point
    SweepOptions o;
    o.stop = &stop;
    EXPECT_TRUE(run_sweep(other, dir, o).interrupted);
    EXPECT_FALSE(std::filesystem::exists(dir / "results.csv"));
    // The same sweep again keeps its own table.
    run_sweep(points(), dir, {});
    const std::string table = read(dir / "results.csv");
    EXPECT_FALSE(run_sweep(points(), dir, o).interrupted);  // every point is stored: nothing to stop
    EXPECT_EQ(read(dir / "results.csv"), table);
    std::filesystem::remove_all(dir);
}

// A point that fails while it runs (here a grain leaving a gas field with
// gas.outside = "error") said only what failed, not at which point.
TEST(SweepRunner, APointThatFailsWhileRunningIsNamed) {
    const auto dir = fresh_dir("runtime_failure");
    std::filesystem::create_directories(dir);
    const auto field = dir / "field.csv";
    {
        std::ofstream out(field);  // still gas on x, y in [-10, 10] mm and z in [-1, 23] mm: the domain goes to 25 mm
        out << "x,y,z,ux,uy,uz\n";
        for (int k = 0; k < 9; ++k)
            for (int j = 0; j < 11; ++j)
                for (int i = 0; i < 11; ++i)
                    out << (-10 + 2 * i) * 1e-3 << ',' << (-10 + 2 * j) * 1e-3 << ',' << (-1 + 3 * k) * 1e-3
                        << ",0,0,0\n";
    }
    const std::string text =
        "[grid]\n\"gas.outside\" = [\"still\", \"error\"]\n[set]\n\"powder.grains\" = 30\n"
        "\"gas.model\" = \"field\"\n\"gas.field_file\" = \"" +
        field.string() + "\"\n\"domain.depth_mm\" = 25\n";
    SweepOptions options;
    options.threads = 1;
    try {
        run_sweep(expand(parse_sweep_text(text, "sweep.toml", ".", {})), dir / "out", options);
        FAIL() << "a grain left the field with gas.outside = \"error\"";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("sweep point (gas.outside = error): a grain at"), std::string::npos) << what;
        EXPECT_NE(what.find("is outside the gas field"), std::string::npos) << what;
    }
    std::filesystem::remove_all(dir);
}
