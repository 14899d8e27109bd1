#pragma once
// The gas flows a drag law can see (gas.model, docs/theory/gas.md#flows): a uniform velocity,
// the carrier (and shield) gas as round free jets, and a steady field from a
// CFD code on a regular grid, trilinearly interpolated.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dedstream/core/vec3.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/model/case.hpp"
#include "dedstream/motion/drag.hpp"

namespace dedstream::gas {

class UniformFlow final : public motion::GasFlow {
public:
    explicit UniformFlow(const Vec3& u) : u_(u) {}
    Vec3 velocity(const Vec3&) const override { return u_; }
    double max_speed_m_s() const override { return norm(u_); }
    std::optional<Vec3> uniform() const override { return u_; }

private:
    Vec3 u_;
};

// One round jet: from `origin` along the unit `axis`, exit speed v0, exit
// diameter d. Centreline U_c = v0 up to x_c = core d along the axis, v0 x_c / x
// beyond; profile exp(-ln 2 (rho / r_half)^2) with r_half = d / 2 + spreading x;
// nothing behind the exit plane (x < -1 nm: a grain entering on the exit
// plane, x = 0 to round-off, starts in its jet, not on the jump).
struct RoundJet {
    Vec3 origin, axis;
    double exit_speed_m_s = 0.0, diameter_m = 0.0, core_diameters = 3.0, spreading = 0.094;

    double centreline_speed(double x) const;
    double half_width(double x) const { return 0.5 * diameter_m + spreading * x; }
    Vec3 velocity(const Vec3& p) const;
    static constexpr double max_exponent = 40.0;   // the profile is 0 beyond exp(-40)
    static constexpr double exit_plane_m = -1e-9;  // the jet fills x >= this
};

// The stagnation flow above a work piece at z = s: within H of it the jets
// cannot blow on, and the flow turns. An axisymmetric stagnation-point flow
// about the head axis, matched at z = s - H to the free jets' axial speed
// U(r) = U0 exp(-ln 2 r^2 / b^2) there (U0 on the axis, b its half-width):
//   u_z = U(r) (s - z) / H,  u_r = U0 (1 - exp(-ln 2 r^2 / b^2)) / (2 a r H), a = ln 2 / b^2,
// which is exactly continuous (div u = 0) and near the axis the textbook
// u_z = U0 (s - z) / H, u_r = U0 r / (2 H). Left out: the wall jet beyond
// the stagnation region (the radial outflow along the wall decays here as
// 1/r instead of forming a thin wall jet) and the wall's boundary layer.
struct Impingement {
    double wall_z_m = 0.0;        // s
    double height_m = 0.0;        // H
    double axis_speed_m_s = 0.0;  // U0
    double half_width_m = 0.0;    // b
    Vec3 velocity(const Vec3& x) const;
};

// The outlets' carrier-gas jets and the optional shield-gas jet, combined by
// their momentum flux (Reichardt's hypothesis for free turbulent jets: the
// squares of the velocities superpose), M = sum_i u_i |u_i|, u = M / sqrt(|M|):
// four jets meeting on the axis do not add their speeds (two equal jets on one
// line give sqrt(2) times one jet's speed, not twice). With a work piece, the
// stagnation flow above it (Impingement).
class JetsFlow final : public motion::GasFlow {
public:
    explicit JetsFlow(std::vector<RoundJet> jets, std::optional<Impingement> wall = std::nullopt);
    Vec3 velocity(const Vec3& x) const override;
    // The jets alone, as if no work piece were there.
    Vec3 free_velocity(const Vec3& x) const;
    double max_speed_m_s() const override;
    // Each jet's exit plane (the velocity jumps), the end of its core (the
    // centreline's slope does), and the stagnation region's top.
    double time_to_kink(const Vec3& x, const Vec3& v, const Vec3& a, double within) const override;
    const std::vector<RoundJet>& jets() const { return jets_; }
    const std::optional<Impingement>& impingement() const { return wall_; }

private:
    // What an evaluation needs of the jets, two jets to a record, each
    // member a pair (GCC and Clang's vector extension; SSE2 on x86-64: IEEE
    // operations lane by lane, the roundings of scalar code): the products
    // RoundJet's formulas form from its members (0.5 d, the core's length,
    // the exit speed times it) taken once, as the same operations on the
    // same numbers, so the velocity is RoundJet's to the bit. An odd count
    // leaves the last record's second lane without a jet (one always left out).
    using Pair = double __attribute__((vector_size(16)));
    struct JetTerms {
        Pair ox, oy, oz, ax, ay, az;
        Pair half_exit_m, spreading, core_m, exit_speed_m_s, speed_times_core;
    };
    Vec3 sum_of_jets(const Vec3& x) const;
    std::vector<RoundJet> jets_;
    std::vector<JetTerms> terms_;
    std::optional<Impingement> wall_;
    double stagnation_top_m_ = 0.0;  // z from which the stagnation flow holds (with a work piece)
};
// One jet per outlet at the carrier gas's speed there (a run's
// inflow::ResolvedStream holds both), and the shield gas's.
std::vector<RoundJet> jets_of(const model::Case& c, double carrier_gas_m_s,
                              const std::vector<inflow::OutletFrame>& outlets);
// The case's jets flow: its jets, and with a work piece its stagnation flow
// (gas.impingement_height_mm, or the combined free jet's half-width at z = s).
std::shared_ptr<JetsFlow> jets_flow_of(const model::Case& c, double carrier_gas_m_s,
                                       const std::vector<inflow::OutletFrame>& outlets);
// The radius at z about the head axis where the free flow's axial speed falls
// to half its value on the axis (searched outwards along +x).
double combined_half_width_m(const JetsFlow& flow, double z_m);

// A steady field from a CFD code, whatever its file: what the outlets check
// (flow_of) and gas.outside ask of it.
class FieldFlow : public motion::GasFlow {
public:
    virtual bool covers(const Vec3& x) const = 0;
    // Where it lies in dedstream's frame, for messages: "x a to b, y c to d, z e to f mm".
    virtual std::string extent_mm() const = 0;
};

// A regular grid's nodes, x fastest, then y, then z, in dedstream's frame
// already (the transform is applied to the grid, which must stay axis-aligned).
struct GridData {
    std::array<double, 3> origin{}, spacing{};
    std::array<std::size_t, 3> count{};
    std::vector<Vec3> u;  // per node
};

// Trilinear interpolation on a GridData (CSV files, VTK image data). With a
// margin the grid covers up to margin_cells cells beyond its outer nodes,
// where a point takes the velocity of the nodes nearest to it (flow_of gives
// a cell-centred export half a cell, when its outlets need it).
class GridFlow final : public FieldFlow {
public:
    GridFlow(GridData grid, bool outside_error, double margin_cells = 0.0);
    Vec3 velocity(const Vec3& x) const override;
    double max_speed_m_s() const override { return max_speed_; }
    // The planes of the grid's nodes (trilinear interpolation's gradient jumps across each).
    double time_to_kink(const Vec3& x, const Vec3& v, const Vec3& a, double within) const override;
    bool covers(const Vec3& x) const override;
    std::string extent_mm() const override;
    const GridData& grid() const { return grid_; }
    double margin_cells() const { return margin_cells_; }

private:
    GridData grid_;
    bool outside_error_;
    double margin_cells_;
    double max_speed_ = 0.0;
};

// A grain outside a field with gas.outside = "error": the InputError every
// field format throws (the message names the key and the grain's position).
[[noreturn]] void throw_outside_field(const Vec3& x);

// Reads gas.field_file (CSV x,y,z,ux,uy,uz, '#' comment lines, gzip allowed)
// and applies gas.field_length_unit_m, gas.field_axes and gas.field_origin_mm.
// Errors (InputError) name the file, the line and what is expected. The rows
// are counted first: more than `limit_bytes` can hold are refused before any
// is read (gas/field_limits.hpp).
GridData read_field_csv(const std::string& path, const model::Gas& gas, double limit_bytes);
GridData read_field_csv(const std::string& path, const model::Gas& gas);

// A regular grid as a VTK image stores it, in the field's own frame: nodes x
// fastest; origin and spacing in the field's length unit.
struct FieldGrid {
    std::array<double, 3> origin{}, spacing{};
    std::array<std::size_t, 3> count{};
    std::vector<Vec3> u;
};
// Into dedstream's frame by the transform keys, as read_field_csv does: a
// flipped axis reverses its nodes; origin and spacing are taken, not refitted.
GridData grid_in_frame(const FieldGrid& field, const model::Gas& gas);

// Which field axis (0..2) and sign give each of dedstream's axes (gas.field_axes).
struct FieldAxes {
    int perm[3];
    double sign[3];
};
FieldAxes field_axes_of(const model::Gas& gas);

// gas.field_file names a VTK file or an OpenFOAM case (by extension, or a
// directory), read by vtk_field.hpp's read_vtk_field; anything else is a CSV.
bool is_vtk_field_path(const std::string& path);

// Fields faster than this anywhere are refused (as grains of an inflow.csv
// faster than 1000 m/s are): no gas of a powder nozzle comes near it, a field
// written in mm/s does.
constexpr double max_field_speed_m_s = 1000.0;
// A field's nodes lie within this distance of dedstream's origin (after the transform keys): a nozzle's gas
// spans millimetres, a file a unit off (um read as m) or with coordinates near the doubles' range does not.
constexpr double max_field_coordinate_m = 1000.0;
// The case's gas flow; null for gas.model = "none". The jets start at the
// outlets and a field must cover them: a run passes its resolved stream's
// carrier gas speed and outlet frames; the one-argument form, for tools and
// tests, derives them from the case.
std::shared_ptr<const motion::GasFlow> flow_of(const model::Case& c, double carrier_gas_m_s,
                                               const std::vector<inflow::OutletFrame>& outlets);
std::shared_ptr<const motion::GasFlow> flow_of(const model::Case& c);

}  // namespace dedstream::gas
