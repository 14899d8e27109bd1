#include "dedstream/io/results.hpp"
#include "dedstream/io/run_directory.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "dedstream/core/constants.hpp"
#include "dedstream/inflow/grain_supply.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/io/case_error.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;
using namespace dedstream::io;
namespace fs = std::filesystem;

namespace {

// A fresh, empty directory under the system temp dir, removed on destruction.
struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& name) {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path = fs::temp_directory_path() / ("dedstream_results_test_" + std::to_string(::getpid()) + "_" +
                                            info->test_suite_name() + "_" + info->name() + "_" + name);
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    fs::path write(const std::string& file, const std::string& text) const {
        std::ofstream(path / file, std::ios::binary) << text;
        return path / file;
    }
};

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream s(text);
    for (std::string line; std::getline(s, line);) out.push_back(line);
    return out;
}

std::vector<std::string> cells_of(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream s(line);
    while (std::getline(s, cell, ',')) out.push_back(cell);
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
}

// Parses a whole cell as a double; fails the test if anything is left over.
double parse_cell(const std::string& cell) {
    char* end = nullptr;
    const double v = std::strtod(cell.c_str(), &end);
    EXPECT_FALSE(cell.empty());
    EXPECT_EQ(*end, '\0') << "cell '" << cell << "' is not one number";
    return v;
}

// The run directory of a finished run with the contacts output, and the inflow output if asked.
void write_run_directory(const fs::path& dir, const RunResult& r, bool with_inflow,
                         const std::vector<inflow::InflowGrain>* replayed = nullptr) {
    std::vector<std::unique_ptr<io::Output>> outputs;
    outputs.push_back(make_output("contacts", r.case_));
    if (with_inflow) outputs.push_back(make_output("inflow", r.case_));
    io::write_run_directory(dir, FinishedRun{r, replayed}, outputs);
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

std::vector<std::string> contacts_header() {
    return cells_of(
        "grain_i,grain_j,onset_time_s,x_m,y_m,z_m,end_time_s,duration_s,rebound_i_deg,rebound_j_deg,"
        "vx_i_before_m_s,vy_i_before_m_s,vz_i_before_m_s,vx_j_before_m_s,vy_j_before_m_s,vz_j_before_m_s,"
        "vx_i_after_m_s,vy_i_after_m_s,vz_i_after_m_s,vx_j_after_m_s,vy_j_after_m_s,vz_j_after_m_s,"
        "max_overlap_m,steps,sliding,ended_by_exit");
}

// The values write_contacts_csv should put in each column, in header order.
std::vector<double> expected_row(const observe::ContactRecord& c) {
    return {static_cast<double>(c.grain_i),
            static_cast<double>(c.grain_j),
            c.onset_time_s,
            c.point.x,
            c.point.y,
            c.point.z,
            c.end_time_s,
            c.duration_s(),
            c.rebound_i_deg(),
            c.rebound_j_deg(),
            c.velocity_before_i.x,
            c.velocity_before_i.y,
            c.velocity_before_i.z,
            c.velocity_before_j.x,
            c.velocity_before_j.y,
            c.velocity_before_j.z,
            c.velocity_after_i.x,
            c.velocity_after_i.y,
            c.velocity_after_i.z,
            c.velocity_after_j.x,
            c.velocity_after_j.y,
            c.velocity_after_j.z,
            c.max_overlap_m,
            static_cast<double>(c.steps),
            c.sliding ? 1.0 : 0.0,
            c.ended_by_exit ? 1.0 : 0.0};
}

observe::ContactRecord awkward_record() {
    observe::ContactRecord c;
    c.grain_i = 9007199254740993;  // 2^53 + 1: exact as an integer, not as a double
    c.grain_j = std::numeric_limits<std::int64_t>::max();
    c.onset_time_s = 1.0 / 3.0;
    c.point = {1e-300, -0.0, 0.1};
    c.end_time_s = 0.7;
    c.velocity_before_i = {1.0 / 3.0, -2.5e-308, 123456789012345678.0};
    c.velocity_before_j = {-0.1, 4.9e-324, 1e308};
    c.velocity_after_i = {0.30000000000000004, 2.0 / 3.0, -7.0};
    c.velocity_after_j = {5e-324, -1.7976931348623157e308, 0.2};
    c.max_overlap_m = 2.2250738585072014e-308;
    c.steps = 4503599627370497;
    c.sliding = true;
    c.ended_by_exit = false;
    return c;
}

// Any temporary file (NAME.partial.PID.N) left in a directory.
bool has_partial(const fs::path& dir) {
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(".partial") != std::string::npos) return true;
    return false;
}

const std::string inflow_header = "grain,time_s,outlet,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,radius_m\n";

// read_inflow_csv for the default case with grains of the given radius.
std::vector<inflow::InflowGrain> read_inflow_csv(const fs::path& file, double radius_m) {
    model::Case c = model::default_case();
    c.powder.radius_m = radius_m;
    return io::read_inflow_csv(file, c);
}

// Expects read_inflow_csv to refuse the file with a CaseError naming every fragment.
void expect_inflow_refused(const fs::path& file, double radius_m, std::initializer_list<std::string> fragments) {
    try {
        read_inflow_csv(file, radius_m);
        FAIL() << "accepted " << file << ":\n" << slurp(file);
    } catch (const CaseError& e) {
        const std::string msg = e.what();
        for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << msg << "\n  lacks: " << f;
    }
}

model::Case small_case(std::int64_t grains) {
    model::Case c = model::default_case();
    c.powder.grains = grains;
    return c;
}

// One real 200-grain run shared by the summary and run-directory tests.
const RunResult& small_run() {
    static const RunResult r = run_case(small_case(200));
    return r;
}

void expect_all_numbers_finite(const nlohmann::ordered_json& j, const std::string& where) {
    if (j.is_object()) {
        for (const auto& [k, v] : j.items()) expect_all_numbers_finite(v, where + "." + k);
    } else if (j.is_array()) {
        for (std::size_t i = 0; i < j.size(); ++i)
            expect_all_numbers_finite(j[i], where + "[" + std::to_string(i) + "]");
    } else if (j.is_number_float()) {
        EXPECT_TRUE(std::isfinite(j.get<double>())) << where;
    }
}

}  // namespace

// ---------------------------------------------------------------- contacts.csv

// The header is the documented column list, and there is one row per record.
TEST(ResultsContactsCsv, HeaderThenOneRowPerRecord) {
    std::vector<observe::ContactRecord> records(3, awkward_record());
    records[1].grain_i = 1;
    records[2].grain_i = 2;
    std::ostringstream out;
    write_contacts_csv(out, records);
    const auto lines = lines_of(out.str());
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_EQ(cells_of(lines[0]), contacts_header());
    EXPECT_EQ(cells_of(lines[2])[0], "1");
    EXPECT_EQ(cells_of(lines[3])[0], "2");
    EXPECT_EQ(out.str().back(), '\n');
}

// No records still gives a readable table: the header alone.
TEST(ResultsContactsCsv, NoRecordsGivesTheHeaderOnly) {
    std::ostringstream out;
    write_contacts_csv(out, {});
    const auto lines = lines_of(out.str());
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_EQ(cells_of(lines[0]), contacts_header());
}

// Every number reads back (strtod) to exactly the double written, -0 and subnormals included.
TEST(ResultsContactsCsv, EveryNumberRoundTripsBitForBit) {
    const observe::ContactRecord c = awkward_record();
    std::ostringstream out;
    write_contacts_csv(out, {c});
    const auto lines = lines_of(out.str());
    ASSERT_EQ(lines.size(), 2u);
    const auto cells = cells_of(lines[1]);
    const auto want = expected_row(c);
    ASSERT_EQ(cells.size(), want.size());
    for (std::size_t k = 0; k < cells.size(); ++k) {
        if (k == 0 || k == 1 || k == 23) continue;  // integer columns, checked as integers below
        const double got = parse_cell(cells[k]);
        EXPECT_TRUE(same_bits(got, want[k]))
            << contacts_header()[k] << ": wrote '" << cells[k] << "', want " << want[k];
    }
    EXPECT_EQ(cells[0], "9007199254740993");  // ids are written as integers, not rounded through double
    EXPECT_EQ(cells[1], "9223372036854775807");
    EXPECT_EQ(cells[23], "4503599627370497");
    EXPECT_EQ(cells[4], "-0");  // the sign of zero survives
    EXPECT_EQ(cells[24], "1");
    EXPECT_EQ(cells[25], "0");
}

// The table is rectangular: every line has as many cells as the header.
TEST(ResultsContactsCsv, EveryLineHasTheHeadersColumnCount) {
    std::vector<observe::ContactRecord> records = {awkward_record(), observe::ContactRecord{}, awkward_record()};
    records[2].sliding = false;
    records[2].ended_by_exit = true;
    std::ostringstream out;
    write_contacts_csv(out, records);
    const auto lines = lines_of(out.str());
    ASSERT_EQ(lines.size(), 4u);
    for (const auto& line : lines) EXPECT_EQ(cells_of(line).size(), contacts_header().size()) << line;
    EXPECT_EQ(cells_of(lines[3]).back(), "1");
}

// The contacts of a real run also round-trip exactly, column by column.
TEST(ResultsContactsCsv, RealRunRoundTrips) {
    const RunResult& r = small_run();
    ASSERT_FALSE(r.contact_log.empty()) << "the 200-grain default case should have contacts";
    std::ostringstream out;
    write_contacts_csv(out, r.contact_log);
    const auto lines = lines_of(out.str());
    ASSERT_EQ(lines.size(), r.contact_log.size() + 1);
    for (std::size_t i = 0; i < r.contact_log.size(); ++i) {
        const auto cells = cells_of(lines[i + 1]);
        const auto want = expected_row(r.contact_log[i]);
        ASSERT_EQ(cells.size(), want.size());
        for (std::size_t k = 0; k < cells.size(); ++k)
            ASSERT_TRUE(same_bits(parse_cell(cells[k]), want[k])) << "row " << i << " " << contacts_header()[k];
    }
}

// ------------------------------------------------------------------ inflow.csv

// Writing the case's inflow and reading it back gives the source's grains bit for bit.
TEST(ResultsInflowCsv, WriteThenReadRoundTripsBitForBit) {
    const model::Case c = small_case(50);
    TempDir dir("inflow");
    std::ostringstream out;
    write_inflow_csv(out, c);
    const fs::path file = dir.write("inflow.csv", out.str());
    const auto grains = read_inflow_csv(file, c.powder.radius_m);
    inflow::InflowSource source(c);
    ASSERT_EQ(grains.size(), 50u);
    for (const auto& g : grains) {
        const auto want = source.next();
        ASSERT_TRUE(want.has_value());
        EXPECT_EQ(g.id, want->id);
        EXPECT_EQ(g.outlet, want->outlet);
        EXPECT_TRUE(same_bits(g.time_s, want->time_s)) << g.id;
        EXPECT_TRUE(same_bits(g.position.x, want->position.x) && same_bits(g.position.y, want->position.y) &&
                    same_bits(g.position.z, want->position.z))
            << g.id;
        EXPECT_TRUE(same_bits(g.velocity.x, want->velocity.x) && same_bits(g.velocity.y, want->velocity.y) &&
                    same_bits(g.velocity.z, want->velocity.z))
            << g.id;
        EXPECT_TRUE(same_bits(g.radius_m, want->radius_m)) << g.id;
    }
    EXPECT_FALSE(source.next().has_value());
}

// The written table has the documented header and one row per grain of the case.
TEST(ResultsInflowCsv, WrittenTableHasHeaderAndOneRowPerGrain) {
    std::ostringstream out;
    write_inflow_csv(out, small_case(7));
    const auto lines = lines_of(out.str());
    ASSERT_EQ(lines.size(), 8u);
    EXPECT_EQ(lines[0] + "\n", inflow_header);
    for (std::size_t i = 1; i < lines.size(); ++i) {
        EXPECT_EQ(cells_of(lines[i]).size(), 10u) << lines[i];
        EXPECT_EQ(cells_of(lines[i])[0], std::to_string(i - 1));
    }
}

// The model is monodisperse: a table of another radius is refused, naming file, line and radius_m.
TEST(ResultsInflowCsv, AnotherCaseRadiusIsRefused) {
    const model::Case c = small_case(5);
    TempDir dir("inflow");
    std::ostringstream out;
    write_inflow_csv(out, c);
    const fs::path file = dir.write("inflow.csv", out.str());
    expect_inflow_refused(file, 25e-6, {file.string() + ":2:", "radius_m", "radius_um = 25"});
    EXPECT_NO_THROW(read_inflow_csv(file, c.powder.radius_m * (1 + 1e-10)));  // within the 1e-9 tolerance
}

// A header that is not the documented one is refused at line 1.
TEST(ResultsInflowCsv, BadHeaderIsRefused) {
    TempDir dir("inflow");
    const auto file = dir.write("bad.csv",
                                "grain,time,outlet,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,radius_m\n"
                                "0,0,0,0,0,0,0,0,1,1.5e-05\n");
    expect_inflow_refused(file, 15e-6, {file.string() + ":1:", "header"});
}

// A directory was read as an empty file: "the header must be ...".
TEST(ResultsInflowCsv, ADirectoryIsRefusedAsOne) {
    TempDir dir("inflow");
    const fs::path sub = dir.path / "dir.csv";
    fs::create_directory(sub);
    expect_inflow_refused(sub, 15e-6, {"cannot read inflow file", "dir.csv: it is a directory"});
}

// A row with too few cells names the missing column and its line.
TEST(ResultsInflowCsv, MissingColumnIsRefused) {
    TempDir dir("inflow");
    const auto file = dir.write("short.csv", inflow_header + "0,0,0,0,0,0,0,0,1,1.5e-05\n1,0,0,0,0,0,0,0,1\n");
    expect_inflow_refused(file, 15e-6, {file.string() + ":3:", "missing column radius_m"});
}

// A cell that is not a finite number is refused with its column and text.
TEST(ResultsInflowCsv, NonNumberCellIsRefused) {
    TempDir dir("inflow");
    const auto a = dir.write("word.csv", inflow_header + "0,abc,0,0,0,0,0,0,1,1.5e-05\n");
    expect_inflow_refused(a, 15e-6, {a.string() + ":2:", "time_s", "'abc'"});
    const auto b = dir.write("nan.csv", inflow_header + "0,0,0,0,0,nan,0,0,1,1.5e-05\n");
    expect_inflow_refused(b, 15e-6, {b.string() + ":2:", "z_m"});
    const auto c = dir.write("empty_cell.csv", inflow_header + "0,0,0,,0,0,0,0,1,1.5e-05\n");
    expect_inflow_refused(c, 15e-6, {c.string() + ":2:", "x_m"});
    const auto d = dir.write("suffix.csv", inflow_header + "0,0,0,0,0,0,0,0,1m,1.5e-05\n");
    expect_inflow_refused(d, 15e-6, {d.string() + ":2:", "vz_m_s"});
}

// Grains must be numbered 0, 1, 2, ...: a gap or a wrong first number is refused.
TEST(ResultsInflowCsv, GrainsOutOfOrderAreRefused) {
    TempDir dir("inflow");
    const auto gap = dir.write("gap.csv", inflow_header + "0,0,0,0,0,0,0,0,1,1.5e-05\n2,0,0,0,0,0,0,0,1,1.5e-05\n");
    expect_inflow_refused(gap, 15e-6, {gap.string() + ":3:", "grain 2 out of order"});
    const auto first = dir.write("first.csv", inflow_header + "1,0,0,0,0,0,0,0,1,1.5e-05\n");
    expect_inflow_refused(first, 15e-6, {first.string() + ":2:", "out of order"});
}

// Entry times must not decrease (equal times are allowed).
TEST(ResultsInflowCsv, DecreasingTimesAreRefused) {
    TempDir dir("inflow");
    const auto ok =
        dir.write("equal.csv", inflow_header + "0,1e-3,0,0,0,0,0,0,1,1.5e-05\n1,1e-3,1,0,0,0,0,0,1,1.5e-05\n");
    EXPECT_EQ(read_inflow_csv(ok, 15e-6).size(), 2u);
    const auto bad =
        dir.write("back.csv", inflow_header + "0,1e-3,0,0,0,0,0,0,1,1.5e-05\n1,5e-4,1,0,0,0,0,0,1,1.5e-05\n");
    expect_inflow_refused(bad, 15e-6, {bad.string() + ":3:", "time_s"});
}

// A zero or negative radius is refused as such, before the case-radius comparison.
TEST(ResultsInflowCsv, NonPositiveRadiusIsRefused) {
    TempDir dir("inflow");
    const auto zero = dir.write("zero.csv", inflow_header + "0,0,0,0,0,0,0,0,1,0\n");
    expect_inflow_refused(zero, 15e-6, {zero.string() + ":2:", "radius_m", "> 0"});
    const auto neg = dir.write("neg.csv", inflow_header + "0,0,0,0,0,0,0,0,1,-1.5e-05\n");
    expect_inflow_refused(neg, 15e-6, {neg.string() + ":2:", "radius_m", "> 0"});
}

// An empty file fails at its (missing) header; a header alone has no grains.
TEST(ResultsInflowCsv, EmptyFileAndHeaderOnlyAreRefused) {
    TempDir dir("inflow");
    const auto empty = dir.write("empty.csv", "");
    expect_inflow_refused(empty, 15e-6, {empty.string() + ":1:", "header"});
    const auto header = dir.write("header.csv", inflow_header);
    expect_inflow_refused(header, 15e-6, {header.string(), "no grains"});
}

// A file that does not exist is a CaseError naming it, not a crash or an empty list.
TEST(ResultsInflowCsv, MissingFileIsRefused) {
    TempDir dir("inflow");
    expect_inflow_refused(dir.path / "absent.csv", 15e-6, {(dir.path / "absent.csv").string()});
}

// Blank lines are skipped but still counted, so later errors name the right line.
TEST(ResultsInflowCsv, LineNumbersCountBlankLines) {
    TempDir dir("inflow");
    const auto file =
        dir.write("blank.csv", inflow_header + "0,0,0,0,0,0,0,0,1,1.5e-05\n\n\n1,x,0,0,0,0,0,0,1,1.5e-05\n");
    expect_inflow_refused(file, 15e-6, {file.string() + ":5:", "time_s", "'x'"});
}

// Windows line endings (a table written by another code) are accepted.
TEST(ResultsInflowCsv, CrLfLineEndingsAreAccepted) {
    TempDir dir("inflow");
    std::string header = inflow_header;
    header.insert(header.size() - 1, "\r");
    const auto file =
        dir.write("crlf.csv", header + "0,0,2,1e-3,2e-3,3e-3,4,5,6,1.5e-05\r\n1,1e-6,3,0,0,0,0,0,1,1.5e-05\r\n");
    const auto grains = read_inflow_csv(file, 15e-6);
    ASSERT_EQ(grains.size(), 2u);
    EXPECT_EQ(grains[0].outlet, 2);
    EXPECT_EQ(grains[0].position.z, 3e-3);
    EXPECT_EQ(grains[0].velocity.z, 6.0);
    EXPECT_EQ(grains[1].time_s, 1e-6);
}

// ---------------------------------------------------------------- summary.json

// The summary's fractions, grains and contacts are the run's, keyed by stand-off in mm.
TEST(ResultsSummaryJson, HoldsTheRunsMeasurements) {
    const RunResult& r = small_run();
    const auto j = summary_json(r);
    ASSERT_EQ(r.standoffs.size(), 2u);
    const char* keys[] = {"13", "20"};  // README: keyed by stand-off in mm
    for (std::size_t s = 0; s < 2; ++s) {
        ASSERT_TRUE(j["collided_fraction"].contains(keys[s])) << j["collided_fraction"].dump();
        EXPECT_EQ(j["collided_fraction"][keys[s]].get<double>(), r.standoffs[s].fraction);
        EXPECT_EQ(j["collided_grains"][keys[s]].get<std::int64_t>(), r.standoffs[s].collided_grains);
        EXPECT_EQ(j["standard_error"][keys[s]].get<double>(), r.standoffs[s].standard_error);
    }
    EXPECT_EQ(j["collided_fraction"].size(), 2u);
    EXPECT_EQ(j["grains"].get<std::int64_t>(), 200);
    EXPECT_EQ(j["contacts"].get<std::int64_t>(), r.contacts);
    EXPECT_GT(r.contacts, 0);
    EXPECT_EQ(j["engine"].get<std::string>(), r.engine);
    EXPECT_EQ(j["seed"].get<std::uint64_t>(), 1u);
    EXPECT_EQ(j["results_revision"].get<int>(), results_revision);
    EXPECT_EQ(j["steps"].get<std::int64_t>(), r.stats.steps);
    EXPECT_EQ(j["mean_rebound_deg"].get<double>(), r.mean_rebound_deg);
}

// The camera's widths and their standard errors, keyed by the same planes;
// below a work piece (no shadow) both are null.
TEST(ResultsSummaryJson, CameraWidthsCarryTheirStandardErrors) {
    model::Case c = model::default_case();
    c.powder.grains = 300;
    c.observe.outputs = {"camera"};
    c.substrate.standoff_m = 13e-3;
    const RunResult r = run_case(c);
    ASSERT_TRUE(r.camera.has_value());
    const nlohmann::ordered_json j = summary_json(r)["camera"];
    const auto& widths = j["width14_mm"];
    const auto& errors = j["width14_standard_error_mm"];
    ASSERT_EQ(errors.size(), widths.size());
    ASSERT_EQ(errors.size(), r.camera->width14.size());
    std::size_t k = 0;
    for (const auto& [z, w] : widths.items()) {
        const observe::CameraImage::Width& expected = r.camera->width14[k++];
        ASSERT_TRUE(errors.contains(z)) << z;
        if (std::isfinite(expected.width_se_m)) {
            EXPECT_DOUBLE_EQ(errors[z].get<double>(), expected.width_se_m / units::mm) << z;
        } else {
            EXPECT_TRUE(errors[z].is_null()) << z;
        }
        if (w.is_null()) {
            EXPECT_TRUE(errors[z].is_null()) << z;
        }
    }
    EXPECT_TRUE(errors["13"].is_number());  // the stream reaches the work piece's plane
    EXPECT_TRUE(errors["20"].is_null());    // below it: no shadow
}

// The laser's measures and their standard errors, keyed by the same planes.
TEST(ResultsSummaryJson, LaserMeasuresCarryTheirStandardErrors) {
    model::Case c = model::default_case();
    c.powder.grains = 300;
    c.laser.power_w = 1000.0;
    const RunResult r = run_case(c);
    ASSERT_TRUE(r.laser.has_value());
    const nlohmann::ordered_json j = summary_json(r)["laser"];
    EXPECT_EQ(j["jackknife_groups"].get<int>(), observe::laser_jackknife_groups);
    ASSERT_EQ(r.laser->planes.size(), 2u);
    for (std::size_t k = 0; k < r.laser->planes.size(); ++k) {
        const observe::LaserPlane& p = r.laser->planes[k];
        const std::string z = k == 0 ? "13" : "20";  // the default stand-offs
        EXPECT_EQ(j["attenuation_standard_error"][z].get<double>(), p.attenuation_se) << z;
        EXPECT_EQ(j["power_at_plane_standard_error_w"][z].get<double>(), p.power_se_w) << z;
        EXPECT_EQ(j["absorbed_standard_error_w"][z].get<double>(), p.absorbed_se_w) << z;
        EXPECT_EQ(j["scattered_standard_error_w"][z].get<double>(), p.scattered_se_w) << z;
        EXPECT_EQ(j["melted_mass_fraction_standard_error"][z].get<double>(), p.melted_mass_fraction_se) << z;
        EXPECT_EQ(j["grain_temperature_standard_error_k"][z]["mean"].get<double>(), p.temperature_se_k.mean) << z;
        EXPECT_EQ(j["grain_temperature_standard_error_k"][z]["p50"].get<double>(), p.temperature_se_k.p50) << z;
        EXPECT_GT(p.attenuation_se, 0.0) << z;
        EXPECT_LT(p.attenuation_se, 0.1 * p.attenuation) << z;
    }
}

// The fractions are fractions of the grains: collided_grains / grains.
TEST(ResultsSummaryJson, FractionsAreCollidedOverGrains) {
    const auto j = summary_json(small_run());
    for (const auto& [k, f] : j["collided_fraction"].items()) {
        EXPECT_GE(f.get<double>(), 0.0);
        EXPECT_LE(f.get<double>(), 1.0);
        EXPECT_DOUBLE_EQ(f.get<double>(), j["collided_grains"][k].get<double>() / 200.0) << k;
    }
}

// The resolved case is embedded, with every key, as the case file's sections.
TEST(ResultsSummaryJson, EmbedsTheResolvedCase) {
    const RunResult& r = small_run();
    const auto j = summary_json(r);
    EXPECT_EQ(j["case"], case_to_json(r.case_));
    EXPECT_EQ(j["case"]["powder"]["grains"].get<std::int64_t>(), 200);
    EXPECT_EQ(j["case"]["powder"]["radius_um"].get<double>(), 15.0);
    EXPECT_EQ(j["case"]["nozzle"]["outlets"].get<int>(), 4);
    EXPECT_EQ(j["case"]["run"]["engine"].get<std::string>(), "fast");
    EXPECT_EQ(j["case"]["run"]["seed"].get<std::int64_t>(), 1);
    EXPECT_EQ(j["case"]["domain"]["standoffs_mm"], nlohmann::ordered_json::parse("[13, 20]"));
    EXPECT_EQ(j["case"]["process"]["dispersion"].get<std::string>(), "medium");
    std::size_t keys = 0;
    for (const auto& [section, table] : j["case"].items()) keys += table.size();
    std::size_t written = 0;
    for (const auto& d : documented_keys()) written += d.in_case_toml;
    EXPECT_EQ(keys, written);
}

// Every number in the summary is finite, so the JSON is valid (no NaN/Infinity tokens).
TEST(ResultsSummaryJson, AllNumbersAreFinite) { expect_all_numbers_finite(summary_json(small_run()), "summary"); }

// Without contacts the mean rebound angle (NaN) is written as null, not as invalid JSON.
TEST(ResultsSummaryJson, NoContactsGivesNullMeanRebound) {
    RunResult r = small_run();
    r.contacts = 0;
    r.mean_rebound_deg = std::numeric_limits<double>::quiet_NaN();
    const auto j = summary_json(r);
    EXPECT_TRUE(j["mean_rebound_deg"].is_null());
    EXPECT_FALSE(nlohmann::json::parse(j.dump()).is_discarded());  // parses (it throws on invalid JSON)
}

// A batch too short for a steady state (200 grains all inside 2 T_f) writes no window (null), never reversed bounds;
// a run with a window writes [begin, end] in that order.
TEST(ResultsSummaryJson, SteadyStateWindowIsNullWithoutSteadyState) {
    const RunResult& r = small_run();
    ASSERT_EQ(r.stream.steady_state.grains, 0);
    EXPECT_TRUE(summary_json(r)["steady_state"]["window_s"].is_null());
    RunResult with_window = r;
    with_window.stream.steady_state.window_begin_s = 1e-3;
    with_window.stream.steady_state.window_end_s = 2e-3;
    const auto w = summary_json(with_window)["steady_state"]["window_s"];
    ASSERT_TRUE(w.is_array());
    EXPECT_EQ(w[0].get<double>(), 1e-3);
    EXPECT_EQ(w[1].get<double>(), 2e-3);
}

// dump then parse gives the same document, doubles bit for bit.
TEST(ResultsSummaryJson, RoundTripsThroughDumpAndParse) {
    const RunResult& r = small_run();
    const auto j = summary_json(r);
    const auto back = nlohmann::ordered_json::parse(j.dump(2));
    EXPECT_EQ(back, j);
    EXPECT_TRUE(same_bits(back["collided_fraction"]["13"].get<double>(), r.standoffs[0].fraction));
    EXPECT_TRUE(same_bits(back["wall_seconds"].get<double>(), r.wall_seconds));
    EXPECT_TRUE(same_bits(back["simulated_seconds"].get<double>(), r.stats.simulated_s));
}

// ------------------------------------------------------------- write_file_atomically

// The new text replaces the old entirely (a shorter text leaves no tail) and no .partial stays.
TEST(ResultsWriteFileAtomically, ReplacesContentAndLeavesNoPartial) {
    TempDir dir("atomic");
    const fs::path p = dir.path / "f.txt";
    write_file_atomically(p, "a much longer first text\n");
    write_file_atomically(p, "short");
    EXPECT_EQ(slurp(p), "short");
    EXPECT_FALSE(has_partial(dir.path));
    write_file_atomically(p, "");
    EXPECT_EQ(slurp(p), "");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator{}), 1);
}

// Binary content (NUL bytes, CR LF) is written verbatim.
TEST(ResultsWriteFileAtomically, WritesBytesVerbatim) {
    TempDir dir("atomic");
    const std::string text("a\0b\r\nc", 6);
    write_file_atomically(dir.path / "bin", text);
    EXPECT_EQ(slurp(dir.path / "bin"), text);
}

// A path in a missing directory is a std::runtime_error naming that path, and nothing is created.
TEST(ResultsWriteFileAtomically, UnwritablePathThrowsRuntimeError) {
    TempDir dir("atomic");
    const fs::path p = dir.path / "no_such_dir" / "f.txt";
    try {
        write_file_atomically(p, "x");
        FAIL() << "wrote into a missing directory";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find((dir.path / "no_such_dir").string()), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir.path / "no_such_dir"));
}

// A write that fails says why (a full disk: "No space left on device"; here a file size limit, the same
// path through write(2)), and leaves no partial file.
TEST(ResultsWriteFileAtomically, AFailedWriteSaysWhy) {
    TempDir dir("atomic");
    struct rlimit before {};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &before), 0);
    void (*previous)(int) = std::signal(SIGXFSZ, SIG_IGN);  // write(2) then fails with EFBIG
    struct rlimit small = before;
    small.rlim_cur = 4096;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    std::string message;
    try {
        write_file_atomically(dir.path / "big.csv", std::string(1 << 20, 'x'));
    } catch (const std::runtime_error& e) {
        message = e.what();
    }
    setrlimit(RLIMIT_FSIZE, &before);
    std::signal(SIGXFSZ, previous);
    EXPECT_NE(message.find("failed writing " + (dir.path / "big.csv").string() + ".partial."), std::string::npos)
        << message;
    EXPECT_NE(message.find(std::string(": ") + std::strerror(EFBIG)), std::string::npos) << message;
    EXPECT_FALSE(has_partial(dir.path));
    EXPECT_FALSE(fs::exists(dir.path / "big.csv"));
}

// ------------------------------------------------------------- write_run_directory

// The directory holds case.toml, contacts.csv and summary.json, each the writer's text; no inflow unless asked.
TEST(ResultsRunDirectory, WritesTheThreeFilesWithTheirContent) {
    const RunResult& r = small_run();
    TempDir dir("run");
    const fs::path out = dir.path / "nested" / "run";  // created as needed
    write_run_directory(out, r, false);
    EXPECT_EQ(slurp(out / "case.toml"), case_to_toml(r.case_));
    std::ostringstream contacts;
    write_contacts_csv(contacts, r.contact_log);
    EXPECT_EQ(slurp(out / "contacts.csv"), contacts.str());
    EXPECT_EQ(nlohmann::ordered_json::parse(slurp(out / "summary.json")), summary_json(r));
    EXPECT_FALSE(fs::exists(out / "inflow.csv"));
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(out)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"case.toml", "contacts.csv", "summary.json"}));
}

// Asked for it, the directory also holds inflow.csv, which reads back to the case's grains.
TEST(ResultsRunDirectory, WritesInflowWhenAsked) {
    const RunResult& r = small_run();
    TempDir dir("run");
    write_run_directory(dir.path, r, true);
    std::ostringstream inflow;
    write_inflow_csv(inflow, r.case_);
    EXPECT_EQ(slurp(dir.path / "inflow.csv"), inflow.str());
    EXPECT_EQ(read_inflow_csv(dir.path / "inflow.csv", r.case_.powder.radius_m).size(), 200u);
    EXPECT_FALSE(has_partial(dir.path));
}

// case.toml read back gives the same case text, and the same values bit for bit.
TEST(ResultsRunDirectory, CaseTomlReadsBackToTheSameCase) {
    const RunResult& r = small_run();
    TempDir dir("run");
    write_run_directory(dir.path, r, false);
    const model::Case back = build_case(read_case_file(dir.path / "case.toml"));
    EXPECT_EQ(case_to_toml(back), case_to_toml(r.case_));
    EXPECT_EQ(back.powder.grains, 200);
    EXPECT_EQ(back.run.seed, r.case_.run.seed);
    EXPECT_EQ(back.run.engine, r.case_.run.engine);
    EXPECT_TRUE(same_bits(back.powder.radius_m, r.case_.powder.radius_m));
    EXPECT_TRUE(same_bits(back.nozzle.inclination_rad, r.case_.nozzle.inclination_rad));
    EXPECT_TRUE(same_bits(back.process.carrier_gas_m3_s, r.case_.process.carrier_gas_m3_s));
    EXPECT_TRUE(same_bits(back.process.deposition_rate_kg_s, r.case_.process.deposition_rate_kg_s));
    EXPECT_TRUE(same_bits(back.process.dispersion_rad, r.case_.process.dispersion_rad));
    ASSERT_EQ(back.domain.standoffs_m.size(), 2u);
    EXPECT_TRUE(same_bits(back.domain.standoffs_m[0], r.case_.domain.standoffs_m[0]));
    EXPECT_TRUE(same_bits(back.domain.standoffs_m[1], r.case_.domain.standoffs_m[1]));
}

// A case that itself came from a case file comes back from case.toml identical in every field.
TEST(ResultsRunDirectory, CaseFromACaseFileReadsBackBitForBit) {
    RunResult r = small_run();
    r.case_ = build_case(parse_case_text(case_to_toml(r.case_), "first.toml"));
    TempDir dir("run");
    write_run_directory(dir.path, r, false);
    const model::Case back = build_case(read_case_file(dir.path / "case.toml"));
    EXPECT_EQ(case_to_toml(back), case_to_toml(r.case_));
    ASSERT_EQ(back.domain.standoffs_m.size(), r.case_.domain.standoffs_m.size());
    for (std::size_t s = 0; s < back.domain.standoffs_m.size(); ++s)
        EXPECT_TRUE(same_bits(back.domain.standoffs_m[s], r.case_.domain.standoffs_m[s])) << s;
    EXPECT_TRUE(same_bits(back.nozzle.radial_offset_m, r.case_.nozzle.radial_offset_m));
    EXPECT_TRUE(same_bits(back.domain.half_width_m, r.case_.domain.half_width_m));
    EXPECT_TRUE(same_bits(back.run.timestep_factor, r.case_.run.timestep_factor));
}

// Rewriting a directory replaces every file, the stale summary.json included.
TEST(ResultsRunDirectory, RewritingReplacesStaleFiles) {
    const RunResult& r = small_run();
    TempDir dir("run");
    dir.write("summary.json", "{\"stale\": true}\n");
    dir.write("contacts.csv", "stale\n");
    dir.write("case.toml", "stale = true\n");
    write_run_directory(dir.path, r, false);
    EXPECT_EQ(nlohmann::ordered_json::parse(slurp(dir.path / "summary.json")), summary_json(r));
    EXPECT_EQ(slurp(dir.path / "case.toml"), case_to_toml(r.case_));
    EXPECT_NE(slurp(dir.path / "contacts.csv"), "stale\n");
}

// summary.json marks completeness: if writing contacts.csv fails, the stale summary is gone and none is written.
TEST(ResultsRunDirectory, FailureBeforeTheEndLeavesNoSummary) {
    const RunResult& r = small_run();
    TempDir dir("run");
    dir.write("summary.json", "{\"stale\": true}\n");
    fs::create_directories(dir.path / "contacts.csv" / "blocker");  // a directory: the rename onto it fails
    EXPECT_ANY_THROW(write_run_directory(dir.path, r, false));
    EXPECT_FALSE(fs::exists(dir.path / "summary.json"));
    EXPECT_EQ(slurp(dir.path / "case.toml"), case_to_toml(r.case_));  // written before the failure
}

// The same holds when the last file before the summary (inflow.csv) cannot be written.
TEST(ResultsRunDirectory, FailureWritingInflowLeavesNoSummary) {
    const RunResult& r = small_run();
    TempDir dir("run");
    dir.write("summary.json", "{\"stale\": true}\n");
    fs::create_directories(dir.path / "inflow.csv" / "blocker");
    EXPECT_ANY_THROW(write_run_directory(dir.path, r, true));
    EXPECT_FALSE(fs::exists(dir.path / "summary.json"));
    std::ostringstream contacts;
    write_contacts_csv(contacts, r.contact_log);
    EXPECT_EQ(slurp(dir.path / "contacts.csv"), contacts.str());
}

// ------------------------------------------------- exactness and stale files
// (These were found as defects by this file's first version and fixed.)

TEST(ResultsCaseToml, DefaultCaseStandoffReadsBackBitForBit) {
    const model::Case a = model::default_case();
    const model::Case b = build_case(parse_case_text(case_to_toml(a), "case.toml"));
    EXPECT_TRUE(same_bits(a.domain.standoffs_m[0], b.domain.standoffs_m[0]))
        << a.domain.standoffs_m[0] << " vs " << b.domain.standoffs_m[0];
}

// case.toml keeps every digit a value needs, so a rerun of it is the same case.
TEST(ResultsCaseToml, KeepsEveryDigit) {
    toml::table t;
    apply_override(t, "powder.radius_um=15.1234567890123");
    apply_override(t, "run.timestep_factor=0.123456789012345");
    const model::Case a = build_case(t);
    const model::Case b = build_case(parse_case_text(case_to_toml(a), "case.toml"));
    EXPECT_EQ(b.powder.radius_m, a.powder.radius_m);
    EXPECT_EQ(b.run.timestep_factor, a.run.timestep_factor);
}

// Two distinct stand-offs equal to 12 digits keep distinct summary keys, and their case.toml reads back.
TEST(ResultsSummaryJson, CloseStandoffsKeepTheirOwnEntries) {
    toml::table t;
    apply_override(t, "domain.standoffs_mm=[13, 13.0000000000001]");
    RunResult r;
    r.case_ = build_case(t);
    r.standoffs = {{r.case_.domain.standoffs_m[0], 1, 0.1, 0.0}, {r.case_.domain.standoffs_m[1], 2, 0.2, 0.0}};
    EXPECT_EQ(summary_json(r)["collided_fraction"].size(), 2u);
    EXPECT_NO_THROW(build_case(parse_case_text(case_to_toml(r.case_), "case.toml")));
}

// With a replayed inflow, inflow.csv should hold the grains that ran, not the case's own inflow.
TEST(ResultsRunDirectory, ReplayedInflowIsWrittenAsReplayed) {
    std::vector<inflow::InflowGrain> grains(2);
    for (int i = 0; i < 2; ++i) {
        grains[i].id = i;
        grains[i].time_s = i * 1e-4;
        grains[i].position = {1e-3 * i, 0.0, 1e-3};
        grains[i].velocity = {0.0, 0.0, 5.0};
        grains[i].radius_m = 15e-6;
    }
    inflow::ListedSupply supply(grains);
    RunOptions o;
    o.supply = &supply;
    const RunResult r = run_case(small_case(2), o);
    TempDir dir("run");
    write_run_directory(dir.path, r, true, &grains);
    const auto back = read_inflow_csv(dir.path / "inflow.csv", 15e-6);
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[1].position.x, 1e-3);
    EXPECT_EQ(back[1].velocity.z, 5.0);
}

// Rewriting a directory without inflow removes an earlier run's inflow.csv (it would not be this run's).
TEST(ResultsRunDirectory, RewriteWithoutInflowRemovesStaleInflow) {
    TempDir dir("run");
    write_run_directory(dir.path, small_run(), true);
    RunResult other = small_run();
    other.case_.run.seed = 99;
    write_run_directory(dir.path, other, false);
    EXPECT_FALSE(fs::exists(dir.path / "inflow.csv"));
}

// Trailing cells, fractional grain or outlet numbers and outlets the nozzle lacks are refused.
TEST(ResultsInflowCsv, TrailingCellsFractionalNumbersAndBadOutletsAreRefused) {
    TempDir dir("inflow");
    const auto extra = dir.write("extra.csv", inflow_header + "0,0,0,0,0,0,0,0,1,1.5e-05,junk\n");
    expect_inflow_refused(extra, 15e-6, {extra.string() + ":2:"});
    const auto comma = dir.write("comma.csv", inflow_header + "0,0,0,0,0,0,0,0,1,1.5e-05,\n");
    expect_inflow_refused(comma, 15e-6, {comma.string() + ":2:", "columns"});
    const auto frac = dir.write("frac.csv", inflow_header + "0.7,0,0,0,0,0,0,0,1,1.5e-05\n");
    expect_inflow_refused(frac, 15e-6, {frac.string() + ":2:", "grain"});
    const auto outlet = dir.write("outlet.csv", inflow_header + "0,0,2.9,0,0,0,0,0,1,1.5e-05\n");
    expect_inflow_refused(outlet, 15e-6, {outlet.string() + ":2:", "outlet 2.9"});
    const auto missing = dir.write("missing.csv", inflow_header + "0,0,4,0,0,0,0,0,1,1.5e-05\n");
    expect_inflow_refused(missing, 15e-6, {missing.string() + ":2:", "from 0 to 3"});
    const auto huge = dir.write("huge.csv", inflow_header + "1e300,0,0,0,0,0,0,0,1,1.5e-05\n");
    expect_inflow_refused(huge, 15e-6, {huge.string() + ":2:", "invalid grain"});
}

// A write that fails leaves no half-written .partial file behind.
TEST(ResultsWriteFileAtomically, AFailedRenameLeavesNoPartialFile) {
    TempDir dir("atomic");
    fs::create_directories(dir.path / "target" / "blocker");  // a non-empty directory: rename onto it fails
    EXPECT_ANY_THROW(write_file_atomically(dir.path / "target", "text"));
    EXPECT_FALSE(has_partial(dir.path));
}

// ------------------------------------------------- inflow rows the engines cannot take
// (Each of these was accepted and ended in an internal error or undefined behaviour.)

// "9\09999" was read as 9: strtod stops at the NUL, which looked like the end.
TEST(ResultsInflowCsv, NulBytesInsideACellAreRefused) {
    TempDir dir("inflow");
    static const char row[] =
        "0,0,0,0,0,0,0,0,9\0"
        "999,1.5e-05\n";
    const auto nul = dir.write("nul.csv", inflow_header + std::string(row, sizeof row - 1));
    expect_inflow_refused(nul, 15e-6, {nul.string() + ":2:", "invalid vz_m_s '9\\x00999'"});
}

// A negative entry time gave "left its cell unnoticed" / "stepper out of step with the grid".
TEST(ResultsInflowCsv, NegativeEntryTimesAreRefused) {
    TempDir dir("inflow");
    const auto early = dir.write("early.csv", inflow_header + "0,-1e-3,0,0,0,0,0,0,9,1.5e-05\n");
    expect_inflow_refused(early, 15e-6, {early.string() + ":2:", "invalid time_s -0.001", ">= 0"});
}

// y = -1e23 m reached NeighbourGrid::cell as an integer overflow; 1e300 m/s hung the engines.
TEST(ResultsInflowCsv, PositionsOutsideTheDomainAndAbsurdSpeedsAreRefused) {
    TempDir dir("inflow");
    const auto far = dir.write("far.csv", inflow_header + "0,0,0,0,-1e23,0,0,0,9,1.5e-05\n");
    expect_inflow_refused(far, 15e-6, {far.string() + ":2:", "outside the domain", "|x|, |y| <= 0.01 m"});
    const auto fast = dir.write("fast.csv", inflow_header + "0,0,0,0,0,0.001,0,0,1e300,1.5e-05\n");
    expect_inflow_refused(fast, 15e-6, {fast.string() + ":2:", "speed 1e+300 m/s", "at most 1000 m/s"});
}

// Two grains entering at one place gave exit 1 "cannot enter" without the file or line.
TEST(ResultsInflowCsv, OverlappingGrainsNameTheLineOfTheGrainThatCannotEnter) {
    TempDir dir("inflow");
    const auto twice = dir.write("twice.csv", inflow_header + "0,0,0,0.004,0,0.001,0,0,9,1.5e-05\n\n" +
                                                  "1,0,1,0.004,0,0.001,0,0,9,1.5e-05\n");
    std::vector<std::string> origins;
    model::Case c = small_case(2);
    auto grains = io::read_inflow_csv(twice, c, &origins);
    ASSERT_EQ(origins, (std::vector<std::string>{twice.string() + ":2", twice.string() + ":4"}));
    for (model::EngineKind engine : {model::EngineKind::fast, model::EngineKind::reference}) {
        c.run.engine = engine;
        inflow::ListedSupply supply(grains, origins);
        RunOptions o;
        o.supply = &supply;
        try {
            run_case(c, o);
            ADD_FAILURE() << "ran";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(twice.string() + ":4: grain 1 overlaps"), std::string::npos)
                << e.what();
        }
    }
}

// Two threads writing one file used one temporary name: one rename failed
// ("cannot rename ....partial"), 1 in 7 sweeps with a duplicate grid value.
TEST(ResultsWriteFileAtomically, ConcurrentWritersOfOneFileNeverFail) {
    TempDir dir("atomic");
    const fs::path p = dir.path / "point.json";
    std::atomic<int> failures{0};
    std::vector<std::thread> writers;
    for (int w = 0; w < 4; ++w)
        writers.emplace_back([&, w] {
            for (int k = 0; k < 200; ++k) {
                try {
                    write_file_atomically(p, std::string(1000 + w, 'a' + w));
                } catch (const std::exception&) {
                    ++failures;
                }
            }
        });
    for (auto& t : writers) t.join();
    EXPECT_EQ(failures.load(), 0);
    EXPECT_FALSE(has_partial(dir.path));
    const std::string text = slurp(p);
    EXPECT_TRUE(text.size() >= 1000 && text.size() <= 1003 && text == std::string(text.size(), text[0]));
}

// contacts.csv's velocities had no unit while inflow.csv's had: every column
// that carries a dimension names its unit, in one convention (_m, _s, _m_s, _deg).
TEST(ResultsContactsCsv, EveryDimensionedColumnNamesItsUnit) {
    const std::vector<std::string> dimensionless = {"grain_i", "grain_j", "steps", "sliding", "ended_by_exit"};
    for (const std::string& column : contacts_header()) {
        if (std::find(dimensionless.begin(), dimensionless.end(), column) != dimensionless.end()) continue;
        const bool has_unit =
            column.ends_with("_m") || column.ends_with("_s") || column.ends_with("_m_s") || column.ends_with("_deg");
        EXPECT_TRUE(has_unit) << column;
    }
    std::ostringstream written;
    write_contacts_csv(written, {});
    EXPECT_EQ(cells_of(written.str().substr(0, written.str().find('\n'))), contacts_header());
}

// A 19-digit seed loses its last digits in a spreadsheet (15) or JavaScript (2^53).
TEST(ResultsSummaryJson, SeedIsAlsoWrittenAsHexText) {
    RunResult r = small_run();
    r.case_.run.seed = 9223372036854775807ULL;
    const auto j = summary_json(r);
    EXPECT_EQ(j["seed_hex"], "0x7fffffffffffffff");
    EXPECT_EQ(std::stoull(j["seed_hex"].get<std::string>(), nullptr, 16), r.case_.run.seed);
    EXPECT_EQ(seed_hex(1), "0x0000000000000001");
}
