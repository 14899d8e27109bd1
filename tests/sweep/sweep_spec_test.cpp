#include "dedstream/sweep/sweep_spec.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "dedstream/core/constants.hpp"
#include "dedstream/io/case_error.hpp"

using namespace dedstream;
using namespace dedstream::sweep;

namespace {
SweepSpec parse(const std::string& text, const std::vector<std::string>& sets = {}) {
    return parse_sweep_text(text, "test.toml", std::filesystem::temp_directory_path(), sets);
}
void expect_error(const std::string& text, const std::string& fragment) {
    try {
        expand(parse(text));
        FAIL() << "accepted:\n" << text;
    } catch (const io::CaseError& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
}
}  // namespace

TEST(SweepSpec, ExpandsTheCartesianProductLastAxisFastest) {
    const auto points = expand(parse(R"(
[grid]
"process.carrier_gas_l_min" = [2, 4]
"powder.radius_um" = [15, 25, 35]
[set]
"process.dispersion" = "strong"
)"));
    ASSERT_EQ(points.size(), 6u);
    EXPECT_EQ(points[0].values[0], (std::pair<std::string, std::string>{"process.carrier_gas_l_min", "2"}));
    EXPECT_EQ(points[1].values[1].second, "25");
    EXPECT_EQ(points[3].values[0].second, "4");
    EXPECT_DOUBLE_EQ(points[5].case_.powder.radius_m, 35e-6);
    EXPECT_DOUBLE_EQ(points[5].case_.process.carrier_gas_m3_s, 4 * units::litre_per_min);
    for (const auto& p : points) EXPECT_DOUBLE_EQ(p.case_.process.dispersion_rad, 10 * units::deg);
    std::set<std::string> ids;
    for (const auto& p : points) ids.insert(p.id);
    EXPECT_EQ(ids.size(), 6u);
}

TEST(SweepSpec, AcceptsNestedTablesAndKeepsFileOrder) {
    const auto points = expand(parse(R"(
[grid.powder]
radius_um = [15, 75]
[grid.process]
dispersion = ["none", 7.5]
[set.process]
insertion = "poisson"
)"));
    ASSERT_EQ(points.size(), 4u);
    EXPECT_EQ(points[0].values[0].first, "powder.radius_um");
    EXPECT_EQ(points[0].values[1].first, "process.dispersion");
    EXPECT_EQ(points[1].values[1].second, "7.5");
    EXPECT_EQ(points[0].case_.process.insertion, model::InsertionTiming::poisson);
}

TEST(SweepSpec, CommandLineSetsOverrideTheFilesSet) {
    const auto points =
        expand(parse("[grid]\n\"powder.radius_um\" = [15]\n[set]\n\"powder.grains\" = 50\n", {"powder.grains=70"}));
    EXPECT_EQ(points[0].case_.powder.grains, 70);
}

TEST(SweepSpec, ReadsABaseCaseRelativeToTheSweepFile) {
    const auto dir = std::filesystem::temp_directory_path() / "dedstream_sweep_base_test";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "base.toml") << "[powder]\ngrains = 123\n";
    std::ofstream(dir / "s.toml") << "base = \"base.toml\"\n[grid]\n\"run.timestep_factor\" = [0.5, 1]\n";
    const auto points = expand(read_sweep_file(dir / "s.toml", {}));
    ASSERT_EQ(points.size(), 2u);
    EXPECT_EQ(points[1].case_.powder.grains, 123);
    std::filesystem::remove_all(dir);
}

TEST(SweepSpec, RejectsMalformedSweepsNamingTheProblem) {
    expect_error("[grid]\n", "needs a [grid]");
    expect_error("[grid]\n\"powder.radius_um\" = 15\n", "powder.radius_um");
    expect_error("[grid]\n\"powder.radius_um\" = []\n", "non-empty list");
    expect_error("title = 3\n[grid]\n\"powder.radius_um\" = [15]\n", "unknown sweep key 'title'");
    expect_error("[grid]\n\"powder.radius_um\" = [15, -3]\n", "powder.radius_um = -3");
    expect_error("[grid]\n\"powder.radius\" = [15]\n", "unknown key powder.radius");
    expect_error("[grid\n", "test.toml:1");
}

TEST(SweepSeeds, DependOnTheValuesNotOnOrderOrPosition) {
    const auto a = expand(parse("[grid]\n\"powder.radius_um\" = [15, 25]\n\"process.carrier_gas_l_min\" = [2, 4]\n"));
    const auto b = expand(parse("[grid]\n\"process.carrier_gas_l_min\" = [4, 2]\n\"powder.radius_um\" = [25, 15]\n"));
    auto seed_of = [](const std::vector<SweepPoint>& ps, const std::string& r, const std::string& g) {
        for (const auto& p : ps) {
            std::string rr, gg;
            for (const auto& [k, v] : p.values) (k == "powder.radius_um" ? rr : gg) = v;
            if (rr == r && gg == g) return p.case_.run.seed;
        }
        return std::uint64_t{0};
    };
    std::set<std::uint64_t> seeds;
    for (const char* r : {"15", "25"})
        for (const char* g : {"2", "4"}) {
            EXPECT_EQ(seed_of(a, r, g), seed_of(b, r, g));
            seeds.insert(seed_of(a, r, g));
        }
    EXPECT_EQ(seeds.size(), 4u);
    // A different base seed gives different point seeds.
    const auto c = expand(parse("[grid]\n\"powder.radius_um\" = [15]\n", {"run.seed=2"}));
    const auto d = expand(parse("[grid]\n\"powder.radius_um\" = [15]\n", {"run.seed=3"}));
    EXPECT_NE(c[0].case_.run.seed, d[0].case_.run.seed);
}

TEST(SweepSeeds, AnExplicitSeedGridIsUsedAsGiven) {
    const auto points = expand(parse("[grid]\n\"run.seed\" = [5, 6]\n"));
    EXPECT_EQ(points[0].case_.run.seed, 5u);
    EXPECT_EQ(points[1].case_.run.seed, 6u);
}

// Each of these was accepted: duplicates ran one point twice (two threads on one
// file), a grid over the stand-offs ran every point and then failed.
TEST(SweepSpec, RepeatedValuesAndKeysAreRefusedBeforeAnythingRuns) {
    expect_error("[grid]\n\"powder.radius_um\" = [15, 15]\n", "powder.radius_um: 15 is listed twice");
    expect_error("[grid]\n\"powder.radius_um\" = [15, 15.0]\n", "15 is listed twice");
    expect_error("[grid]\n\"powder.radius_um\" = [15, 25]\n[grid.powder]\nradius_um = [35]\n",
                 "grid key powder.radius_um is given twice, at lines");
    expect_error("[grid]\n\"powder.radius_um\" = [15, 25]\n[set]\n\"powder.radius_um\" = 35\n",
                 "powder.radius_um is both a grid key and in [set]");
    expect_error("base = \"\"\n[grid]\n\"powder.radius_um\" = [15]\n",
                 "invalid value for base: \"\" (allowed: the path");
    // The size's other spelling is the same key: a point labelled r = 15 um had run r = 20 um.
    expect_error("[grid]\n\"powder.radius_um\" = [15, 25]\n\"powder.diameter_um\" = [40]\n",
                 "powder.diameter_um (the same quantity as powder.radius_um)");
    expect_error("[grid]\n\"powder.radius_um\" = [15, 25]\n[set]\n\"powder.diameter_um\" = 50\n",
                 "powder.diameter_um (the same quantity as powder.radius_um) is both a grid key and in [set]");
    expect_error("[grid]\n\"domain.standoffs_mm\" = [[13], [20]]\n", "invalid grid key domain.standoffs_mm");
    try {
        expand(parse("[grid]\n\"powder.radius_um\" = [15, 25]\n", {"powder.radius_um=35"}));
        FAIL();
    } catch (const io::CaseError& e) {
        EXPECT_NE(std::string(e.what()).find("invalid --set powder.radius_um=35: powder.radius_um is a grid key"),
                  std::string::npos)
            << e.what();
    }
    try {
        expand(parse("[grid]\n\"powder.radius_um\" = [15, 25]\n", {"powder.diameter_um=50"}));
        FAIL();
    } catch (const io::CaseError& e) {
        EXPECT_NE(std::string(e.what()).find(
                      "powder.diameter_um (the same quantity as powder.radius_um) is a grid key"),
                  std::string::npos)
            << e.what();
    }
}

// 10^9 points died of std::bad_alloc, 10^7 printed nothing for a minute.
TEST(SweepSpec, HugeGridsAreRefusedBeforeExpanding) {
    std::string list = "[";
    for (int i = 0; i < 1000; ++i) list += (i ? ", " : "") + std::to_string(i);
    list += "]";
    const std::string text =
        "[grid]\n\"run.seed\" = " + list + "\n\"powder.grains\" = " + list + "\n\"process.dispersion\" = [1, 2, 3]\n";
    expect_error(text, "the grid has 1000 x 1000 x 3 = more than 100000 points");
}
