#pragma once
// The jets' velocity tabulated once per run (gas.jets_table_um): a tricubic
// B-spline (C2) interpolating the exact JetsFlow at the nodes of a regular grid
// over the stream's box, in place of the jets' exponentials at every
// evaluation (docs/theory/gas.md#integrators). The kinks stay exact: a
// spline through a jump rings, decaying by 2 - sqrt(3) = 0.27 a node, so a
// cell takes the exact flow where a jet's exit plane or the end of its core
// rings by more than 1e-7 m/s, near the stagnation region's top, within
// `band_nodes` of the box's faces and outside the box; and time_to_kink is
// the exact flow's, so the integrator still ends its steps just past each
// kink. Where the table hands over to the exact flow the velocity jumps by
// the interpolation error only. Not faster than the exact jets (an
// evaluation costs as much): docs/notes/2026-12-24-integrators.md.
#include <cstdint>
#include <memory>
#include <vector>

#include "dedstream/core/vec3.hpp"
#include "dedstream/gas/flows.hpp"
#include "dedstream/motion/drag.hpp"

namespace dedstream::gas {

class TabulatedFlow final : public motion::GasFlow {
public:
    // The exact flow's velocity at the nodes lo + spacing (i, j, k) covering
    // [lo, hi]; throws InputError when the grid would need more than max_bytes.
    TabulatedFlow(std::shared_ptr<const JetsFlow> exact, const Vec3& lo, const Vec3& hi, double spacing_m,
                  double max_bytes = default_max_bytes);
    Vec3 velocity(const Vec3& x) const override;
    // The exact flow's bound, or the spline's (it is a convex combination of
    // its coefficients per point, so never beyond the largest one's norm).
    double max_speed_m_s() const override { return max_speed_; }
    double time_to_kink(const Vec3& x, const Vec3& v, const Vec3& a, double within) const override {
        return exact_->time_to_kink(x, v, a, within);
    }
    // Whether x lies in a cell the spline serves (else the exact flow does).
    bool tabled(const Vec3& x) const;
    const JetsFlow& exact() const { return *exact_; }
    double spacing_m() const { return h_; }
    std::size_t nodes() const { return coefficients_.size(); }

    static constexpr int band_nodes = 14;  // the faces' ringing: 0.27^12 of ~10 m/s is 1e-6 m/s
    static constexpr double default_max_bytes = 2.0 * 1024 * 1024 * 1024;

private:
    std::shared_ptr<const JetsFlow> exact_;
    Vec3 lo_;
    double h_;
    std::int64_t n_[3];
    std::vector<Vec3> coefficients_;    // per node, x fastest
    std::vector<std::uint8_t> tabled_;  // per cell (the node at its low corner)
    double max_speed_ = 0.0;
};

// The case's jets tabulated over the stream's box (the outlets' ring and two
// exit diameters about it, from z = 0 down to the domain's bottom or the
// work piece) at gas.jets_table_um.
std::shared_ptr<const motion::GasFlow> tabulated_jets_of(const model::Case& c, std::shared_ptr<const JetsFlow> exact);

}  // namespace dedstream::gas
