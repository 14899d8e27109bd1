#include "dedstream/gas/tabulated_flow.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <string>

#include <fmt/format.h>

#include "dedstream/core/input_error.hpp"
#include "dedstream/core/parallel.hpp"

namespace dedstream::gas {

namespace {

double get(const Vec3& v, int k) { return k == 0 ? v.x : (k == 1 ? v.y : v.z); }

// The cubic B-spline's weights of the nodes i - 1 .. i + 2 at i + t, t in [0, 1).
void weights(double t, double w[4]) {
    const double u = 1.0 - t, t2 = t * t, t3 = t2 * t;
    w[0] = u * u * u / 6.0;
    w[1] = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
    w[2] = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
    w[3] = t3 / 6.0;
}

// In place along one line of n values at stride `stride`: the coefficients c
// with (c[i-1] + 4 c[i] + c[i+1]) / 6 = f[i], c[-1] = c[n] = 0 (Thomas'
// algorithm). The ends' error decays by 2 - sqrt(3) a node inwards: the
// faces' band takes the exact flow there.
void prefilter_line(Vec3* f, std::int64_t n, std::int64_t stride, std::vector<double>& scratch) {
    scratch.resize(static_cast<std::size_t>(n));
    // Forward sweep of the tridiagonal system (1/6, 2/3, 1/6).
    double beta = 2.0 / 3.0;
    f[0] *= 1.0 / beta;
    for (std::int64_t i = 1; i < n; ++i) {
        scratch[static_cast<std::size_t>(i)] = (1.0 / 6.0) / beta;
        beta = 2.0 / 3.0 - (1.0 / 6.0) * scratch[static_cast<std::size_t>(i)];
        f[i * stride] = (f[i * stride] - f[(i - 1) * stride] * (1.0 / 6.0)) * (1.0 / beta);
    }
    for (std::int64_t i = n - 2; i >= 0; --i)
        f[i * stride] -= f[(i + 1) * stride] * scratch[static_cast<std::size_t>(i + 1)];
}

// What a jet's jump at one of its planes leaves at p, a distance d from it,
// in the spline through the nodes: the jump times 2 - sqrt(3) for each node
// between them beyond the stencil's two. The jump is at most the jet's speed
// times its profile on the nearest point of the ball of radius `reach` about
// p: at the exit plane the velocity's, at the core's end its slope's (the
// centreline's slope falls from 0 to -v0 / x_c there), over a node h.
double ringing(const RoundJet& j, const Vec3& p, double d, bool exit_plane, double reach, double h) {
    const Vec3 r = p - j.origin;
    const double along = dot(r, j.axis), rho = norm(r - j.axis * along);
    const double off = std::max(0.0, rho - reach), half = j.half_width(std::max(0.0, along + reach));
    const double speed = j.exit_speed_m_s * std::exp(-std::log(2.0) * off * off / (half * half));
    const double jump = exit_plane ? speed : speed * h / (j.core_diameters * j.diameter_m);
    return jump * std::pow(2.0 - std::sqrt(3.0), std::max(0.0, d / h - 2.0));
}

// Whether p lies within reach of a kink of the flow that rings there by more
// than 1e-7 m/s (a thirtieth of the 3e-6 m/s the interpolation is held to).
bool near_a_kink(const JetsFlow& f, const Vec3& p, double reach, double h) {
    constexpr double felt_m_s = 1e-7;
    for (const RoundJet& j : f.jets()) {
        const double along = dot(p - j.origin, j.axis);
        const double exit_d = std::abs(along - RoundJet::exit_plane_m);
        const double core_d = std::abs(along - j.core_diameters * j.diameter_m);
        if (exit_d <= reach && ringing(j, p, exit_d, true, reach, h) > felt_m_s) return true;
        if (core_d <= reach && ringing(j, p, core_d, false, reach, h) > felt_m_s) return true;
    }
    const auto& w = f.impingement();
    return w && std::abs(p.z - (w->wall_z_m - w->height_m)) <= reach;
}

}  // namespace

TabulatedFlow::TabulatedFlow(std::shared_ptr<const JetsFlow> exact, const Vec3& lo, const Vec3& hi, double spacing_m,
                             double max_bytes)
    : exact_(std::move(exact)), lo_(lo), h_(spacing_m) {
    double count = 1.0;
    for (int k = 0; k < 3; ++k) {
        n_[k] = static_cast<std::int64_t>(std::ceil((get(hi, k) - get(lo, k)) / h_)) + 1;
        count *= static_cast<double>(n_[k]);
    }
    const double bytes = count * (sizeof(Vec3) + 1.0);
    if (!(bytes <= max_bytes) || n_[0] < 4 || n_[1] < 4 || n_[2] < 4)
        throw InputError(fmt::format(
            "gas.jets_table_um = {:.6g}: a table of {} x {} x {} nodes over the stream's box ({:.3g} GiB; at most "
            "{:.3g} GiB, and at least 4 nodes an axis): choose a coarser spacing or 0 (the jets evaluated exactly)",
            h_ / 1e-6, n_[0], n_[1], n_[2], bytes / (1024.0 * 1024 * 1024), max_bytes / (1024.0 * 1024 * 1024)));
    const std::int64_t nx = n_[0], ny = n_[1], nz = n_[2];
    coefficients_.resize(static_cast<std::size_t>(nx * ny * nz));
    // The exact flow at every node, a z-layer per item (each writes its own slots: any thread count, same table).
    parallel_for(nz, [&](std::int64_t k) {
        for (std::int64_t j = 0; j < ny; ++j)
            for (std::int64_t i = 0; i < nx; ++i)
                coefficients_[static_cast<std::size_t>(i + nx * (j + ny * k))] = exact_->velocity(
                    lo_ + Vec3{h_ * static_cast<double>(i), h_ * static_cast<double>(j), h_ * static_cast<double>(k)});
    });
    // Interpolating B-spline coefficients: the 1-D prefilter along x, then y, then z.
    std::vector<double> scratch;
    for (std::int64_t k = 0; k < nz; ++k)
        for (std::int64_t j = 0; j < ny; ++j)
            prefilter_line(&coefficients_[static_cast<std::size_t>(nx * (j + ny * k))], nx, 1, scratch);
    for (std::int64_t k = 0; k < nz; ++k)
        for (std::int64_t i = 0; i < nx; ++i)
            prefilter_line(&coefficients_[static_cast<std::size_t>(i + nx * ny * k)], ny, nx, scratch);
    for (std::int64_t j = 0; j < ny; ++j)
        for (std::int64_t i = 0; i < nx; ++i)
            prefilter_line(&coefficients_[static_cast<std::size_t>(i + nx * j)], nz, nx * ny, scratch);
    max_speed_ = exact_->max_speed_m_s();
    for (const Vec3& c : coefficients_) max_speed_ = std::max(max_speed_, norm(c));
    // A cell is tabled when it lies band_nodes cells inside the faces and no
    // kink within band_nodes + 1 cell diagonals (its stencil's reach) rings there.
    const double reach = (band_nodes + 1.0) * h_ * std::sqrt(3.0);
    tabled_.assign(coefficients_.size(), 0);
    for (std::int64_t k = band_nodes; k + band_nodes + 1 < nz; ++k)
        for (std::int64_t j = band_nodes; j + band_nodes + 1 < ny; ++j)
            for (std::int64_t i = band_nodes; i + band_nodes + 1 < nx; ++i) {
                const Vec3 centre = lo_ + Vec3{h_ * (static_cast<double>(i) + 0.5), h_ * (static_cast<double>(j) + 0.5),
                                               h_ * (static_cast<double>(k) + 0.5)};
                const bool clear = !near_a_kink(*exact_, centre, reach, h_);
                tabled_[static_cast<std::size_t>(i + nx * (j + ny * k))] = clear ? 1 : 0;
            }
}

bool TabulatedFlow::tabled(const Vec3& x) const {
    std::int64_t cell[3];
    for (int k = 0; k < 3; ++k) {
        const double s = std::floor((get(x, k) - get(lo_, k)) / h_);
        if (!(s >= 0.0 && s < static_cast<double>(n_[k] - 1))) return false;
        cell[k] = static_cast<std::int64_t>(s);
    }
    return tabled_[static_cast<std::size_t>(cell[0] + n_[0] * (cell[1] + n_[1] * cell[2]))] != 0;
}

Vec3 TabulatedFlow::velocity(const Vec3& x) const {
    double s[3];
    std::int64_t cell[3];
    for (int k = 0; k < 3; ++k) {
        s[k] = (get(x, k) - get(lo_, k)) / h_;
        const double c = std::floor(s[k]);
        if (!(c >= 0.0 && c < static_cast<double>(n_[k] - 1))) return exact_->velocity(x);
        cell[k] = static_cast<std::int64_t>(c);
        s[k] -= c;
    }
    const std::int64_t nx = n_[0], nxy = n_[0] * n_[1];
    const std::int64_t at = cell[0] + nx * cell[1] + nxy * cell[2];
    if (!tabled_[static_cast<std::size_t>(at)]) return exact_->velocity(x);
    double wx[4], wy[4], wz[4];
    weights(s[0], wx);
    weights(s[1], wy);
    weights(s[2], wz);
    // The 4 x 4 x 4 coefficients about the cell (a tabled cell is band_nodes inside the faces).
    const Vec3* c = &coefficients_[static_cast<std::size_t>(at - 1 - nx - nxy)];
    Vec3 u{};
    for (int dz = 0; dz < 4; ++dz) {
        Vec3 plane{};
        for (int dy = 0; dy < 4; ++dy) {
            const Vec3* row = c + dz * nxy + dy * nx;
            plane += (row[0] * wx[0] + row[1] * wx[1] + row[2] * wx[2] + row[3] * wx[3]) * wy[dy];
        }
        u += plane * wz[dz];
    }
    return u;
}

std::shared_ptr<const motion::GasFlow> tabulated_jets_of(const model::Case& c, std::shared_ptr<const JetsFlow> exact) {
    double reach = 0.0, diameter = 0.0;
    for (const RoundJet& j : exact->jets()) {
        reach = std::max(reach, std::hypot(j.origin.x, j.origin.y));
        diameter = std::max(diameter, j.diameter_m);
    }
    // The stream's box, and band_nodes + 2 nodes beyond it so that it is tabled up to its faces.
    const double h = c.gas.jets_table_m, margin = (TabulatedFlow::band_nodes + 2) * h;
    const double half = reach + 2.0 * diameter + margin;
    const double bottom = c.substrate.enabled() ? std::min(c.substrate.standoff_m, c.domain.depth_m) : c.domain.depth_m;
    const Vec3 lo{-half, -half, -margin}, hi{half, half, bottom + margin};
    // One table per run: the engine and each observer ask for the case's drag
    // law, so the last tables made are kept (while in use) by what defines them.
    std::string key = fmt::format("{:a} {:a} {:a} {:a} {:a} {:a} {:a}", lo.x, lo.y, lo.z, hi.x, hi.y, hi.z, h);
    for (const RoundJet& j : exact->jets())
        key += fmt::format(" {:a} {:a} {:a} {:a} {:a} {:a} {:a} {:a} {:a} {:a}", j.origin.x, j.origin.y, j.origin.z,
                           j.axis.x, j.axis.y, j.axis.z, j.exit_speed_m_s, j.diameter_m, j.core_diameters, j.spreading);
    if (const auto& w = exact->impingement())
        key += fmt::format(" wall {:a} {:a} {:a} {:a}", w->wall_z_m, w->height_m, w->axis_speed_m_s, w->half_width_m);
    // Held while a table is built: a second asker of the same one waits for it rather than building it again.
    static std::mutex mutex;
    static std::map<std::string, std::weak_ptr<const TabulatedFlow>> made;
    const std::lock_guard<std::mutex> lock(mutex);
    if (auto kept = made[key].lock()) return kept;
    std::erase_if(made, [](const auto& entry) { return entry.second.expired(); });  // a sweep's earlier cases
    auto table = std::make_shared<const TabulatedFlow>(std::move(exact), lo, hi, h);
    made[key] = table;
    return table;
}

}  // namespace dedstream::gas
