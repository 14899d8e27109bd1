#include "dedstream/io/outputs.hpp"

#include <functional>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "dedstream/core/sphere.hpp"
#include "dedstream/inflow/resolved_stream.hpp"
#include "dedstream/io/results.hpp"
#include "dedstream/io/vtk_output.hpp"
#include "dedstream/motion/flight_law.hpp"
#include "dedstream/observe/density_sampler.hpp"
#include "dedstream/observe/substrate_report.hpp"

namespace dedstream::io {

namespace {

class ContactsOutput final : public Output {
public:
    std::string_view name() const override { return "contacts"; }
    bool needs_contact_log() const override { return true; }
    void write(const std::filesystem::path& dir, const FinishedRun& run) const override {
        std::ostringstream csv;
        write_contacts_csv(csv, run.result.contact_log, run.result.case_.substrate.enabled());
        write_file_atomically(dir / "contacts.csv", csv.str());
    }
};

// The engine-independent schedule: the case's inflow as its source emits it
// (before any redraw an engine needed), or the replayed grains.
class InflowOutput final : public Output {
public:
    std::string_view name() const override { return "inflow"; }
    void write(const std::filesystem::path& dir, const FinishedRun& run) const override {
        std::ostringstream csv;
        if (run.replayed_inflow)
            write_inflow_csv(csv, *run.replayed_inflow);
        else
            write_inflow_csv(csv, run.result.case_);
        write_file_atomically(dir / "inflow.csv", csv.str());
    }
};

class DensityOutput final : public Output {
public:
    explicit DensityOutput(const model::Case& c)
        : sampler_(c.observe.density_interval_s, c.observe.density_half_thickness_m, motion::FlightLaw::of(c),
                   inflow::ResolvedStream(c).drag) {}
    std::string_view name() const override { return "density"; }
    observe::Observer* observer() override { return &sampler_; }
    void write(const std::filesystem::path& dir, const FinishedRun&) const override {
        std::ostringstream csv;
        csv << "x_m,z_m\n";
        for (const auto& s : sampler_.samples()) csv << fmt::format("{:.6g},{:.6g}\n", s.x_m, s.z_m);
        write_file_atomically(dir / "samples.csv", csv.str());
    }

private:
    observe::DensitySampler sampler_;
};

// Every impact on the work piece (substrate.csv; only a header without one).
class SubstrateOutput final : public Output {
public:
    explicit SubstrateOutput(const model::Case& c) : measure_(c.powder.density_kg_m3, true) {}
    std::string_view name() const override { return "substrate"; }
    observe::Observer* observer() override { return &measure_; }
    void write(const std::filesystem::path& dir, const FinishedRun&) const override {
        std::ostringstream csv;
        write_substrate_csv(csv, measure_.impacts());
        write_file_atomically(dir / "substrate.csv", csv.str());
    }

private:
    observe::SubstrateMeasure measure_;
};

class CrossingsOutput final : public Output {
public:
    std::string_view name() const override { return "crossings"; }
    bool needs_crossings() const override { return true; }
    void write(const std::filesystem::path& dir, const FinishedRun& run) const override {
        std::ostringstream csv, profiles;
        write_crossings_csv(csv, run.result);
        write_file_atomically(dir / "crossings.csv", csv.str());
        write_profiles_csv(profiles, run.result);
        write_file_atomically(dir / "profiles.csv", profiles.str());
    }
};

// The camera's view: written from the run's image (RunResult::camera), which
// run_case renders when the case has this output.
class CameraOutput final : public Output {
public:
    std::string_view name() const override { return "camera"; }
    void write(const std::filesystem::path& dir, const FinishedRun& run) const override {
        if (!run.result.camera) return;
        std::ostringstream csv;
        write_camera_csv(csv, *run.result.camera);
        write_file_atomically(dir / "camera_side.csv", csv.str());
    }
};

}  // namespace

std::string laser_plane_file(double standoff_m) {
    return fmt::format("laser_plane_{:g}mm.csv", standoff_m / units::mm);
}

namespace {

// The shadowed beam at each stand-off (with the laser on; without, no file).
class LaserOutput final : public Output {
public:
    std::string_view name() const override { return "laser"; }
    void write(const std::filesystem::path& dir, const FinishedRun& run) const override {
        if (!run.result.laser) return;
        const observe::LaserReport& l = *run.result.laser;
        for (const observe::LaserPlane& p : l.planes) {
            std::ostringstream csv;
            csv << "x_mm,y_mm,intensity_w_mm2\n";
            const auto n = static_cast<std::size_t>(l.pixels);
            for (std::size_t iy = 0; iy < n; ++iy)
                for (std::size_t ix = 0; ix < n; ++ix)
                    csv << fmt::format("{:.6g},{:.6g},{:.6g}\n",
                                       p.pixel_scale * l.pixel_centre_m(static_cast<int>(ix)) / units::mm,
                                       p.pixel_scale * l.pixel_centre_m(static_cast<int>(iy)) / units::mm,
                                       p.intensity_w_m2[iy * n + ix] * units::mm * units::mm);
            write_file_atomically(dir / laser_plane_file(p.z_m), csv.str());
        }
    }
};

struct Registered {
    std::string_view name;
    std::vector<std::string> files;
    std::function<std::unique_ptr<Output>(const model::Case&)> make;
};

const std::vector<Registered>& registry() {
    static const std::vector<Registered> table = {
        {"contacts", {"contacts.csv"}, [](const model::Case&) { return std::make_unique<ContactsOutput>(); }},
        {"inflow", {"inflow.csv"}, [](const model::Case&) { return std::make_unique<InflowOutput>(); }},
        {"density", {"samples.csv"}, [](const model::Case& c) { return std::make_unique<DensityOutput>(c); }},
        {"crossings",
         {"crossings.csv", "profiles.csv"},
         [](const model::Case&) { return std::make_unique<CrossingsOutput>(); }},
        {"vtk", {"vtk"}, [](const model::Case& c) { return make_vtk_output(c); }},
        {"substrate", {"substrate.csv"}, [](const model::Case& c) { return std::make_unique<SubstrateOutput>(c); }},
        {"camera", {"camera_side.csv"}, [](const model::Case&) { return std::make_unique<CameraOutput>(); }},
        {"laser", {}, [](const model::Case&) { return std::make_unique<LaserOutput>(); }},
    };
    return table;
}

const Registered& find(std::string_view name) {
    for (const Registered& r : registry())
        if (r.name == name) return r;
    throw std::invalid_argument(fmt::format("unknown output \"{}\"", name));
}

}  // namespace

std::vector<std::string> output_names() {
    std::vector<std::string> names;
    for (const Registered& r : registry()) names.emplace_back(r.name);
    return names;
}

std::vector<std::string> output_files(std::string_view name) { return find(name).files; }

std::unique_ptr<Output> make_output(std::string_view name, const model::Case& c) { return find(name).make(c); }

std::vector<std::unique_ptr<Output>> make_outputs(const model::Case& c) {
    std::vector<std::unique_ptr<Output>> out;
    for (const std::string& name : c.observe.outputs) out.push_back(make_output(name, c));
    return out;
}

}  // namespace dedstream::io
