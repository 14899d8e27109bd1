#pragma once
// Writers for run results: the JSON summary, the contacts table and the
// inflow table (io/run_directory writes the directory that holds them).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/io/toml.hpp"
#include "dedstream/model/case.hpp"
#include "dedstream/observe/events.hpp"
#include "dedstream/simulation.hpp"

namespace dedstream::io {

// A TOML value as JSON (tables in order, numbers keep integer or float type).
nlohmann::ordered_json toml_to_json(const toml::node& n);
nlohmann::ordered_json case_to_json(const model::Case& c);
// A seed as text that spreadsheets keep: "0x" and 16 hex digits.
std::string seed_hex(std::uint64_t seed);
nlohmann::ordered_json summary_json(const RunResult& r);

// The work-plane measures of summary.json's work_plane."s" (observe::plane_measures): name, unit, meaning,
// as Markdown (docs/reference/measures.md, `dedstream measures --markdown`) and JSON.
std::string measures_markdown();
nlohmann::ordered_json measures_json();

// With a work piece, one more column: wall_rebounded_count, how many of the
// pair's grains had rebounded from it before the onset.
void write_contacts_csv(std::ostream& out, const std::vector<observe::ContactRecord>& records,
                        bool with_substrate = false);
// The camera's image, row by row from the top (x_mm,z_mm,optical_depth; pixel centres).
void write_camera_csv(std::ostream& out, const observe::CameraImage& image);
// One row per impact on the work piece (substrate.csv).
void write_substrate_csv(std::ostream& out, const std::vector<observe::WallImpact>& impacts);
// Every grain's first downward crossing of each stand-off plane (crossings.csv;
// the run must have kept them, RunOptions::keep_crossings), and the radial flux
// profiles there (profiles.csv).
void write_crossings_csv(std::ostream& out, const RunResult& r);
void write_profiles_csv(std::ostream& out, const RunResult& r);
// Every grain the case's inflow emits, as `grain,time_s,outlet,x_m,...` (the
// engine-independent schedule, before any redraw an engine might need).
void write_inflow_csv(std::ostream& out, const model::Case& c);
// A given list of grains (a replayed inflow), in the same format.
void write_inflow_csv(std::ostream& out, const std::vector<inflow::InflowGrain>& grains);

// Reads an inflow table written by write_inflow_csv (or by hand / another
// code): one grain per row, numbered 0..n-1 in order of entry time. Errors
// name the file, the line and the column. Rows have exactly the header's
// columns; grain and outlet are whole numbers, the outlet one of the case's;
// the model is monodisperse: every radius must be the case's (within 1e-9
// relative). Each grain enters at t >= 0, inside the domain, at most 1000 m/s.
// `origins`, if given, receives "path:line" of every grain (for ListedSupply).
std::vector<inflow::InflowGrain> read_inflow_csv(const std::filesystem::path& path, const model::Case& c,
                                                 std::vector<std::string>* origins = nullptr);

// Makes sure results can be written into `dir` before any work is done (an
// unwritable --out was found only after the simulation): creates it and a
// probe file. CaseError naming `option` if `dir` is empty or unwritable.
void prepare_output_directory(const std::filesystem::path& dir, std::string_view option);

// Writes `text` to `path` atomically (a temporary file unique to this writer,
// PATH.partial.PID.N, then a rename): readers see the old or the new file,
// and concurrent writers of one path never fail.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace dedstream::io
