#include "dedstream/gas/flows.hpp"

#include <zlib.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "dedstream/core/input_error.hpp"
#include "dedstream/gas/field_limits.hpp"
#include "dedstream/gas/vtk_field.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/inflow/speed.hpp"

namespace dedstream::gas {

namespace {
double get(const Vec3& v, int k) { return k == 0 ? v.x : (k == 1 ? v.y : v.z); }
}  // namespace

FieldAxes field_axes_of(const model::Gas& g) {
    FieldAxes out{};
    for (int k = 0; k < 3; ++k) {
        const std::string& a = g.field_axes[static_cast<std::size_t>(k)];
        out.sign[k] = a[0] == '-' ? -1.0 : 1.0;
        out.perm[k] = a.back() - 'x';
    }
    return out;
}

GridData grid_in_frame(const FieldGrid& field, const model::Gas& gas) {
    const FieldAxes a = field_axes_of(gas);
    const double L = gas.field_length_unit_m;
    GridData g;
    for (int k = 0; k < 3; ++k) {
        const auto f = static_cast<std::size_t>(a.perm[k]), kk = static_cast<std::size_t>(k);
        g.count[kk] = field.count[f];
        g.spacing[kk] = L * field.spacing[f];
        // The lowest node along dedstream's axis: the field's first node, or its last when the axis is flipped.
        const double first =
            a.sign[k] > 0.0 ? field.origin[f] : field.origin[f] + field.spacing[f] * double(field.count[f] - 1);
        g.origin[kk] = a.sign[k] * L * first + gas.field_origin_m[kk];
    }
    g.u.resize(g.count[0] * g.count[1] * g.count[2]);
    std::size_t n = 0;
    for (std::size_t i2 = 0; i2 < g.count[2]; ++i2)
        for (std::size_t i1 = 0; i1 < g.count[1]; ++i1)
            for (std::size_t i0 = 0; i0 < g.count[0]; ++i0, ++n) {
                const std::size_t i[3] = {i0, i1, i2};
                std::size_t j[3] = {0, 0, 0};  // the node's indices along the field's axes
                for (int k = 0; k < 3; ++k) {
                    const auto f = static_cast<std::size_t>(a.perm[k]);
                    j[f] = a.sign[k] > 0.0 ? i[k] : field.count[f] - 1 - i[k];
                }
                const Vec3& uf = field.u[j[0] + j[1] * field.count[0] + j[2] * field.count[0] * field.count[1]];
                g.u[n] = {a.sign[0] * get(uf, a.perm[0]), a.sign[1] * get(uf, a.perm[1]),
                          a.sign[2] * get(uf, a.perm[2])};
            }
    return g;
}

bool is_vtk_field_path(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) return true;  // an OpenFOAM case
    const std::string ext = std::filesystem::path(path).extension().string();
    for (const char* e : {".vti", ".vtu", ".vtr", ".vts", ".vtk", ".foam", ".OpenFOAM"})
        if (ext == e) return true;
    return false;
}

double RoundJet::centreline_speed(double x) const {
    const double core = core_diameters * diameter_m;
    return x <= core ? exit_speed_m_s : exit_speed_m_s * core / x;
}

Vec3 RoundJet::velocity(const Vec3& p) const {
    const Vec3 r = p - origin;
    const double x = dot(r, axis);
    if (x < exit_plane_m) return {};
    const double rho2 = norm2(r - axis * x), h = half_width(x);
    const double exponent = -std::log(2.0) * rho2 / (h * h);
    // Beyond exp(-40) = 4e-18 of the centreline speed (below 1e-16 m/s) the
    // jet is left out: no grain can feel it, and where the jets do not
    // overlap (most of a grain's way from its outlet) this saves their exponentials.
    if (exponent < -max_exponent) return {};
    return axis * (centreline_speed(x) * std::exp(exponent));
}

Vec3 Impingement::velocity(const Vec3& p) const {
    if (p.z > wall_z_m) return {};  // behind the wall
    const double r2 = p.x * p.x + p.y * p.y, a = std::log(2.0) / (half_width_m * half_width_m);
    const double profile = std::exp(-a * r2);
    const double uz = axis_speed_m_s * profile * (wall_z_m - p.z) / height_m;
    if (r2 == 0.0) return {0.0, 0.0, uz};
    // u_r / r = U0 (1 - exp(-a r^2)) / (2 a r^2 H): finite at r -> 0 (U0 / 2H).
    const double ur_over_r = axis_speed_m_s * -std::expm1(-a * r2) / (2.0 * a * r2 * height_m);
    return {ur_over_r * p.x, ur_over_r * p.y, uz};
}

JetsFlow::JetsFlow(std::vector<RoundJet> jets, std::optional<Impingement> wall) : jets_(std::move(jets)), wall_(wall) {
    // The second lane of a last record without a jet: a jet far behind the
    // point (its axis +z, its exit at z = 1e300), so left out as RoundJet
    // leaves out a jet behind its exit plane; and with zero speeds, so its
    // centreline and hence its momentum flux are +-0 (no NaN).
    JetTerms none{};
    none.oz = Pair{1e300, 1e300};
    none.az = Pair{1.0, 1.0};
    terms_.resize((jets_.size() + 1) / 2, none);
    for (std::size_t k = 0; k < jets_.size(); ++k) {
        const RoundJet& j = jets_[k];
        JetTerms& t = terms_[k / 2];
        const std::size_t l = k % 2;
        const double core = j.core_diameters * j.diameter_m;  // as centreline_speed
        t.ox[l] = j.origin.x;
        t.oy[l] = j.origin.y;
        t.oz[l] = j.origin.z;
        t.ax[l] = j.axis.x;
        t.ay[l] = j.axis.y;
        t.az[l] = j.axis.z;
        t.half_exit_m[l] = 0.5 * j.diameter_m;
        t.spreading[l] = j.spreading;
        t.core_m[l] = core;
        t.exit_speed_m_s[l] = j.exit_speed_m_s;
        t.speed_times_core[l] = j.exit_speed_m_s * core;
    }
    if (wall_) stagnation_top_m_ = wall_->wall_z_m - wall_->height_m;
}

namespace {
using Pair = double __attribute__((vector_size(16)));
using PairMask = long long __attribute__((vector_size(16)));

constexpr Pair both(double v) { return Pair{v, v}; }

Pair sqrt_pair(Pair v) {
#if defined(__SSE2__)
    return _mm_sqrt_pd(v);  // correctly rounded, lane by lane, as sqrtsd (std::sqrt's instruction)
#else
    return Pair{std::sqrt(v[0]), std::sqrt(v[1])};
#endif
}

// |v| lane by lane, as std::abs: the sign bits cleared.
Pair abs_pair(Pair v) {
    return reinterpret_cast<Pair>(reinterpret_cast<PairMask>(v) & ~reinterpret_cast<PairMask>(both(-0.0)));
}

// a where `take_a`, else b: lane by lane.
Pair select(PairMask take_a, Pair a, Pair b) {
    return reinterpret_cast<Pair>((reinterpret_cast<PairMask>(a) & take_a) | (reinterpret_cast<PairMask>(b) & ~take_a));
}
}  // namespace

// RoundJet::velocity for every jet, summed as Reichardt's momentum fluxes:
// the drag integration's most frequent call (~6 a step). The same
// operations in the same order as RoundJet's, so the same bits, two jets at
// a time: the profiles of a pass's jets, then their exponentials (a call
// of exp among the arithmetic would make the compiler save and restore
// every register around it), then their momentum fluxes, added in the jets'
// order. A jet that RoundJet leaves out (behind its exit plane, or beyond
// exp(-40)) gets a profile of 0 and so adds +0 or -0, which leaves the sum
// as it is (it starts at +0, and a sum of nonzero terms is never -0).
// Inline in velocity, the drag's virtual call: one call an evaluation, not two.
[[gnu::always_inline]] inline Vec3 JetsFlow::sum_of_jets(const Vec3& p) const {
    constexpr std::size_t chunk = 4;  // pairs a pass holds
    double mx = 0.0, my = 0.0, mz = 0.0;
    for (std::size_t first = 0; first < terms_.size(); first += chunk) {
        const std::size_t n = std::min(chunk, terms_.size() - first);
        const JetTerms* jets = terms_.data() + first;
        Pair along[chunk], exponent[chunk], centreline[chunk], profile[chunk];
        for (std::size_t k = 0; k < n; ++k) {
            const JetTerms& j = jets[k];
            const Pair rx = p.x - j.ox, ry = p.y - j.oy, rz = p.z - j.oz;
            const Pair x = rx * j.ax + ry * j.ay + rz * j.az;
            const Pair dx = rx - j.ax * x, dy = ry - j.ay * x, dz = rz - j.az * x;
            const Pair rho2 = dx * dx + dy * dy + dz * dz, h = j.half_exit_m + j.spreading * x;
            along[k] = x;
            exponent[k] = both(-std::log(2.0)) * rho2 / (h * h);
            centreline[k] = select(x <= j.core_m, j.exit_speed_m_s, j.speed_times_core / x);
        }
        for (std::size_t k = 0; k < n; ++k)
            for (int l = 0; l < 2; ++l) {
                const bool left_out = along[k][l] < RoundJet::exit_plane_m || exponent[k][l] < -RoundJet::max_exponent;
                profile[k][l] = left_out ? 0.0 : std::exp(exponent[k][l]);
            }
        for (std::size_t k = 0; k < n; ++k) {
            const JetTerms& j = jets[k];
            const Pair speed = centreline[k] * profile[k];
            const Pair ux = j.ax * speed, uy = j.ay * speed, uz = j.az * speed;
            const Pair size = sqrt_pair(ux * ux + uy * uy + uz * uz);
            const Pair fx = ux * size, fy = uy * size, fz = uz * size;
            for (int l = 0; l < 2; ++l) {
                mx += fx[l];
                my += fy[l];
                mz += fz[l];
            }
        }
    }
    const double size = std::sqrt(mx * mx + my * my + mz * mz);
    if (!(size > 0.0)) return {};
    const double scale = 1.0 / std::sqrt(size);  // as Vec3's operator/
    return {mx * scale, my * scale, mz * scale};
}

Vec3 JetsFlow::velocity(const Vec3& x) const {
    if (wall_ && x.z >= stagnation_top_m_) return wall_->velocity(x);
    return sum_of_jets(x);
}

Vec3 JetsFlow::free_velocity(const Vec3& x) const { return sum_of_jets(x); }

double JetsFlow::time_to_kink(const Vec3& x, const Vec3& v, const Vec3& a, double within) const {
    double first = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < jets_.size(); k += 2) {
        const JetTerms& j = terms_[k / 2];
        const Pair along = (x.x - j.ox) * j.ax + (x.y - j.oy) * j.ay + (x.z - j.oz) * j.az;
        const Pair speed = v.x * j.ax + v.y * j.ay + v.z * j.az, accel = a.x * j.ax + a.y * j.ay + a.z * j.az;
        // first_plane_crossing's reject, for both planes of both jets at once
        // and against `within`: a plane out of reach within it is out of reach
        // within any shorter time too (the rounded reach is monotone), so
        // skipping it leaves `first` as the plane-by-plane loop leaves it.
        const Pair reach =
            (abs_pair(speed) * within + both(0.5) * abs_pair(accel) * within * within) * both(1.0 + 1e-9) +
            both(1e-300);
        const PairMask exit_far = abs_pair(along - both(RoundJet::exit_plane_m)) > reach;
        const PairMask core_far = abs_pair(along - j.core_m) > reach;
        for (std::size_t l = 0; l < 2 && k + l < jets_.size(); ++l) {
            if (!exit_far[l])
                first = std::min(first, motion::first_plane_crossing(along[l] - RoundJet::exit_plane_m, speed[l],
                                                                     accel[l], first < within ? first : within));
            if (!core_far[l])
                first = std::min(first, motion::first_plane_crossing(along[l] - j.core_m[l], speed[l], accel[l],
                                                                     first < within ? first : within));
        }
    }
    if (wall_)
        first = std::min(first, motion::first_plane_crossing(x.z - stagnation_top_m_, v.z, a.z,
                                                             first < within ? first : within));
    return first;
}

double JetsFlow::max_speed_m_s() const {
    // |u| = sqrt(|sum u_i |u_i||) <= sqrt(sum U_i^2); the stagnation flow's u_z <= U0 and
    // u_r <= U0 max_x (1 - e^-x) / (2 sqrt(x)) b / (sqrt(ln 2) H) = 0.3831 U0 b / H.
    double s2 = 0.0;
    for (const RoundJet& j : jets_) s2 += j.exit_speed_m_s * j.exit_speed_m_s;
    double bound = std::sqrt(s2);
    if (wall_) {
        const double u0 = wall_->axis_speed_m_s;
        bound = std::max(bound, std::hypot(u0, 0.3831 * u0 * wall_->half_width_m / wall_->height_m));
    }
    return bound;
}

double combined_half_width_m(const JetsFlow& flow, double z_m) {
    const double on_axis = flow.free_velocity({0.0, 0.0, z_m}).z;
    if (!(on_axis > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    // Outwards in steps of 10 um to the first point below half, then bisection.
    double lo = 0.0, hi = 0.0;
    for (int k = 1; k <= 100000; ++k) {
        hi = 1e-5 * k;
        if (flow.free_velocity({hi, 0.0, z_m}).z < 0.5 * on_axis) break;
        lo = hi;
    }
    for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (flow.free_velocity({mid, 0.0, z_m}).z < 0.5 * on_axis ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
}

std::shared_ptr<JetsFlow> jets_flow_of(const model::Case& c, double carrier_gas_m_s,
                                       const std::vector<inflow::OutletFrame>& outlets) {
    std::vector<RoundJet> jets = jets_of(c, carrier_gas_m_s, outlets);
    if (!c.substrate.enabled()) return std::make_shared<JetsFlow>(std::move(jets));
    const JetsFlow free(jets);
    const double s = c.substrate.standoff_m;
    Impingement w;
    w.wall_z_m = s;
    w.height_m = c.gas.impingement_height_m > 0.0 ? c.gas.impingement_height_m : combined_half_width_m(free, s);
    if (c.gas.impingement_height_m >= s)
        throw InputError(
            fmt::format("gas.impingement_height_mm = {:.12g}: the stagnation region must start below the nozzle, under "
                        "substrate.standoff_mm = {:.12g}",
                        c.gas.impingement_height_m / 1e-3, s / 1e-3));
    w.axis_speed_m_s = free.free_velocity({0.0, 0.0, s - w.height_m}).z;
    w.half_width_m = combined_half_width_m(free, s - w.height_m);
    if (!(w.height_m > 0.0) || !(w.axis_speed_m_s > 0.0) || !(w.half_width_m > 0.0))
        throw InputError(
            fmt::format("gas.model = \"jets\" with a work piece at substrate.standoff_mm = {:.12g}: the jets do not "
                        "reach it (their "
                        "axial speed on the axis above it is {:.3g} m/s), so there is no stagnation flow to match",
                        s / 1e-3, w.axis_speed_m_s));
    return std::make_shared<JetsFlow>(std::move(jets), w);
}

std::vector<RoundJet> jets_of(const model::Case& c, double carrier_gas_m_s,
                              const std::vector<inflow::OutletFrame>& outlets) {
    std::vector<RoundJet> jets;
    const model::Gas& g = c.gas;
    for (const inflow::OutletFrame& f : outlets)
        jets.push_back(
            {f.centre, f.axis, carrier_gas_m_s, c.nozzle.outlet_diameter_m, g.jet_core_diameters, g.jet_spreading});
    if (g.shield_m3_s > 0.0) {
        const double d = g.shield_diameter_m;
        jets.push_back({Vec3{}, Vec3{0.0, 0.0, 1.0}, g.shield_m3_s / (M_PI * d * d / 4.0), d, g.jet_core_diameters,
                        g.jet_spreading});
    }
    return jets;
}

GridFlow::GridFlow(GridData grid, bool outside_error, double margin_cells)
    : grid_(std::move(grid)), outside_error_(outside_error), margin_cells_(margin_cells) {
    for (const Vec3& u : grid_.u) max_speed_ = std::max(max_speed_, norm(u));
}

std::string GridFlow::extent_mm() const {
    const auto end = [&](int k) { return grid_.origin[k] + grid_.spacing[k] * double(grid_.count[k] - 1); };
    return fmt::format("x {:.4g} to {:.4g}, y {:.4g} to {:.4g}, z {:.4g} to {:.4g} mm", grid_.origin[0] * 1e3,
                       end(0) * 1e3, grid_.origin[1] * 1e3, end(1) * 1e3, grid_.origin[2] * 1e3, end(2) * 1e3);
}

bool GridFlow::covers(const Vec3& x) const {
    for (int k = 0; k < 3; ++k) {
        const double lo = grid_.origin[k], hi = lo + grid_.spacing[k] * static_cast<double>(grid_.count[k] - 1);
        const double slack = std::max(1e-9, margin_cells_) * grid_.spacing[k];
        if (!(get(x, k) >= lo - slack && get(x, k) <= hi + slack)) return false;
    }
    return true;
}

void throw_outside_field(const Vec3& x) {
    throw InputError(
        fmt::format("a grain at ({:.6g}, {:.6g}, {:.6g}) mm is outside the gas field "
                    "(gas.outside = \"error\"; \"still\" takes still gas there)",
                    x.x * 1e3, x.y * 1e3, x.z * 1e3));
}

Vec3 GridFlow::velocity(const Vec3& x) const {
    if (!covers(x)) {
        if (outside_error_) throw_outside_field(x);
        return {};
    }
    std::size_t i[3];
    double w[3];
    for (int k = 0; k < 3; ++k) {
        const double s = (get(x, k) - grid_.origin[k]) / grid_.spacing[k];
        const double cell = std::clamp(std::floor(s), 0.0, static_cast<double>(grid_.count[k] - 2));
        i[k] = static_cast<std::size_t>(cell);
        w[k] = std::clamp(s - cell, 0.0, 1.0);
    }
    const std::size_t nx = grid_.count[0], nxy = nx * grid_.count[1];
    Vec3 u{};
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
                const double weight = (dx ? w[0] : 1.0 - w[0]) * (dy ? w[1] : 1.0 - w[1]) * (dz ? w[2] : 1.0 - w[2]);
                u += grid_.u[(i[0] + dx) + (i[1] + dy) * nx + (i[2] + dz) * nxy] * weight;
            }
    return u;
}

double GridFlow::time_to_kink(const Vec3& x, const Vec3& v, const Vec3& a, double within) const {
    double first = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
        const double o = grid_.origin[k], h = grid_.spacing[k], y = get(x, k);
        const double last = static_cast<double>(grid_.count[k] - 1);
        // The node planes around y (two either side: y may sit on one, and a step may reach the next).
        const double cell = std::floor((y - o) / h);
        for (double i = cell - 1.0; i <= cell + 2.0; i += 1.0) {
            if (i < 0.0 || i > last) continue;  // beyond the grid the gas is still (or an error): smooth
            first = std::min(first, motion::first_plane_crossing(y - (o + i * h), get(v, k), get(a, k),
                                                                 first < within ? first : within));
        }
    }
    return first;
}

namespace {

void parse_axes(const model::Gas& g, int perm[3], double sign[3]) {
    const FieldAxes a = field_axes_of(g);
    for (int k = 0; k < 3; ++k) {
        perm[k] = a.perm[k];
        sign[k] = a.sign[k];
    }
}

// A field file's lines as zlib decompresses them (a plain file reads as itself), a buffer at a time: the
// text is never held whole (a 3 MB gzip may hold 3 GB of it).
class FieldLines {
public:
    explicit FieldLines(const std::string& path) : path_(path) {
        std::error_code ec;
        const auto status = std::filesystem::status(path, ec);
        if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
            throw InputError(
                fmt::format("gas.field_file = \"{}\": not a regular file (a FIFO, device or socket; allowed: a "
                            "CSV file, optionally gzip-compressed; with VTK, a VTK file or an OpenFOAM case directory)",
                            shown(path)));
        f_ = gzopen(path.c_str(), "rb");
        if (!f_)
            throw InputError(
                fmt::format("gas.field_file = \"{}\": cannot be opened (allowed: a readable CSV file, "
                            "optionally gzip-compressed)",
                            shown(path)));
    }
    ~FieldLines() { gzclose(f_); }
    FieldLines(const FieldLines&) = delete;
    FieldLines& operator=(const FieldLines&) = delete;

    // The next line, without its "\n" or "\r\n", into `line`; false after the last one.
    bool next(std::string& line) {
        line.clear();
        bool any = false;
        for (;;) {
            if (pos_ == len_ && !fill()) {
                if (any) ++line_no_;
                drop_byte_order_mark(line);
                return any;
            }
            any = true;
            const char* start = buffer_.data() + pos_;
            const auto* newline = static_cast<const char*>(std::memchr(start, '\n', len_ - pos_));
            const std::size_t take = newline ? static_cast<std::size_t>(newline - start) : len_ - pos_;
            if (line.size() + take > max_line_chars)
                throw InputError(fmt::format(
                    "gas.field_file = \"{}\", line {}: longer than {} characters (allowed: a CSV file of rows "
                    "x,y,z,ux,uy,uz)",
                    shown(path_), line_no_ + 1, max_line_chars));
            line.append(start, take);
            pos_ += take;
            if (newline) {
                ++pos_;
                ++line_no_;
                if (!line.empty() && line.back() == '\r') line.pop_back();
                drop_byte_order_mark(line);
                return true;
            }
        }
    }
    // The UTF-8 byte order mark some programs (spreadsheets) put before the first line: not part of it.
    void drop_byte_order_mark(std::string& line) const {
        if (line_no_ == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    }
    std::size_t line_no() const { return line_no_; }

private:
    static constexpr std::size_t max_line_chars = 1 << 16;

    bool fill() {
        const int n = gzread(f_, buffer_.data(), static_cast<unsigned>(buffer_.size()));
        if (n > 0) {
            pos_ = 0;
            len_ = static_cast<std::size_t>(n);
            return true;
        }
        int error = Z_OK;
        gzerror(f_, &error);
        // zlib reads a gzip cut short (its data, or only its CRC and size trailer) as far as it goes and then
        // reports the end it did not find as Z_BUF_ERROR, not as an error of gzread's.
        if (n == 0 && error == Z_BUF_ERROR)
            throw InputError(fmt::format(
                "gas.field_file = \"{}\": a truncated gzip (it ends before the end of its compressed data or "
                "before its CRC and size; allowed: a whole gzip file, or plain text)",
                shown(path_)));
        if (n < 0) throw InputError(fmt::format("gas.field_file = \"{}\": a corrupt gzip stream", shown(path_)));
        return false;
    }

    std::string path_;
    gzFile f_ = nullptr;
    std::vector<char> buffer_ = std::vector<char>(std::size_t{1} << 17);
    std::size_t pos_ = 0, len_ = 0, line_no_ = 0;
};

// The rows a field file holds (lines neither empty nor comments, less the header), counted before any is
// read into memory; refused once their memory would exceed the limit.
std::size_t count_rows(const std::string& path, double limit_bytes) {
    FieldLines lines(path);
    std::string line;
    std::size_t rows = 0;
    bool header = false;
    const double most = limit_bytes / csv_bytes_per_row;
    while (lines.next(line)) {
        if (line.empty() || line[0] == '#') continue;
        if (!header) {
            header = true;
            continue;
        }
        if (static_cast<double>(++rows) > most)
            require_field_fits(path, fmt::format("{} rows or more", rows),
                               static_cast<double>(rows) * csv_bytes_per_row, limit_bytes);
    }
    return rows;
}

// The distinct values of one coordinate as a regular axis.
void regular_axis(std::vector<double> values, const std::string& path, char name, double& origin, double& spacing,
                  std::size_t& count) {
    std::sort(values.begin(), values.end());
    std::vector<double> distinct;
    for (double v : values)
        if (distinct.empty() || v - distinct.back() > 1e-9 * (std::abs(v) + 1e-30)) distinct.push_back(v);
    if (distinct.size() < 2)
        throw InputError(
            fmt::format("gas.field_file = \"{}\": the grid has {} distinct {} value(s) (allowed: a "
                        "regular grid with at least 2 nodes along each axis)",
                        shown(path), distinct.size(), name));
    count = distinct.size();
    origin = distinct.front();
    spacing = (distinct.back() - distinct.front()) / static_cast<double>(count - 1);
    for (std::size_t i = 0; i < count; ++i)
        if (std::abs(distinct[i] - (origin + spacing * static_cast<double>(i))) > 1e-6 * spacing) {
            // Name the first step that differs from the first one: where the grid goes wrong.
            std::size_t k = 2;
            const double first_step = distinct[1] - distinct[0];
            while (k + 1 < count && std::abs(distinct[k] - distinct[k - 1] - first_step) <= 1e-6 * spacing) ++k;
            throw InputError(fmt::format(
                "gas.field_file = \"{}\": the {} values are not evenly spaced (steps of {} from {}, then {} after "
                "{}; allowed: a regular grid)",
                shown(path), name, first_step, distinct[0], distinct[k], distinct[k - 1]));
        }
}

}  // namespace

GridData read_field_csv(const std::string& path, const model::Gas& gas, double limit_bytes) {
    std::vector<std::array<double, 6>> rows;
    rows.reserve(count_rows(path, limit_bytes));
    FieldLines lines(path);
    std::string line;
    int perm[3];
    double sign[3];
    parse_axes(gas, perm, sign);
    const double L = gas.field_length_unit_m;
    bool header = false;
    while (lines.next(line)) {
        const std::size_t line_no = lines.line_no();
        if (line.empty() || line[0] == '#') continue;
        if (!header) {
            std::string h;
            for (char ch : line)
                if (ch != ' ') h += ch;
            if (h != "x,y,z,ux,uy,uz")
                throw InputError(
                    fmt::format("gas.field_file = \"{}\", line {}: header \"{}\" (allowed: "
                                "x,y,z,ux,uy,uz; lines starting with # before it are comments)",
                                shown(path), line_no, shown(line, 80)));
            header = true;
            continue;
        }
        std::array<double, 6> r{};
        const char* const begin = line.c_str();
        const char* p = begin;
        std::size_t field_columns[6] = {};
        const auto column = [&](const char* at) { return static_cast<std::size_t>(at - begin) + 1; };
        const auto blank = [](char ch) { return ch == ' ' || ch == '\t'; };
        for (int k = 0; k < 6; ++k) {
            while (blank(*p)) ++p;
            field_columns[k] = column(p);
            char* after = nullptr;
            r[static_cast<std::size_t>(k)] = std::strtod(p, &after);
            if (after == p || !std::isfinite(r[static_cast<std::size_t>(k)]))
                throw InputError(
                    fmt::format("gas.field_file = \"{}\", line {}, column {}: \"{}\" (allowed: six finite numbers "
                                "x,y,z,ux,uy,uz separated by commas)",
                                shown(path), line_no, column(p), shown(line, 80)));
            p = after;
            while (blank(*p)) ++p;
            if (k < 5 && *p != ',')
                throw InputError(
                    fmt::format("gas.field_file = \"{}\", line {}, column {}: \"{}\" (allowed: six numbers "
                                "separated by commas)",
                                shown(path), line_no, column(p), shown(line, 80)));
            if (k == 5 && *p != '\0')  // "5.0junk", a seventh column: not the six numbers a row holds
                throw InputError(
                    fmt::format("gas.field_file = \"{}\", line {}, column {}: \"{}\" has text after the sixth number "
                                "(allowed: six numbers x,y,z,ux,uy,uz separated by commas, nothing after them)",
                                shown(path), line_no, column(p), shown(line, 80)));
            if (k < 5) ++p;
        }
        // Into dedstream's frame (position_k = sign_k L p_field[perm_k] + origin_k, the velocity likewise
        // rotated), where the nodes' spacing and indices are computed: a coordinate beyond reach would make
        // them infinite (x nodes at +-1e308 span more than a double holds).
        std::array<double, 6> t{};
        for (int k = 0; k < 3; ++k) {
            const auto f = static_cast<std::size_t>(perm[k]), kk = static_cast<std::size_t>(k);
            t[kk] = sign[k] * L * r[f] + gas.field_origin_m[kk];
            t[kk + 3] = sign[k] * r[f + 3];
            if (!(std::abs(t[kk]) <= max_field_coordinate_m))
                throw InputError(fmt::format(
                    "gas.field_file = \"{}\", line {}, column {}: {} = {} is {:.4g} m from dedstream's origin after "
                    "the transform keys (allowed: nodes within {:g} m of it; the file's lengths are in "
                    "gas.field_length_unit_m = {:g} m)",
                    shown(path), line_no, field_columns[f], static_cast<char>('x' + perm[k]), r[f], std::abs(t[kk]),
                    max_field_coordinate_m, L));
        }
        rows.push_back(t);
    }
    if (!header) throw InputError(fmt::format("gas.field_file = \"{}\": no header x,y,z,ux,uy,uz", shown(path)));
    GridData g;
    for (int k = 0; k < 3; ++k) {
        std::vector<double> values;
        values.reserve(rows.size());
        for (const auto& r : rows) values.push_back(r[static_cast<std::size_t>(k)]);
        regular_axis(std::move(values), path, static_cast<char>('x' + k), g.origin[static_cast<std::size_t>(k)],
                     g.spacing[static_cast<std::size_t>(k)], g.count[static_cast<std::size_t>(k)]);
    }
    // Each count is at most the rows', so the product is compared in doubles: it cannot wrap around.
    const double node_count = double(g.count[0]) * double(g.count[1]) * double(g.count[2]);
    const std::size_t nodes = g.count[0] * g.count[1] * g.count[2];
    if (double(rows.size()) != node_count)
        throw InputError(
            fmt::format("gas.field_file = \"{}\": {} rows for a {} x {} x {} grid (allowed: one row per "
                        "node of a regular grid)",
                        shown(path), rows.size(), g.count[0], g.count[1], g.count[2]));
    g.u.assign(nodes, Vec3{});
    std::vector<std::uint8_t> seen(nodes, 0);
    for (const auto& r : rows) {
        std::size_t idx[3];
        for (int k = 0; k < 3; ++k)
            idx[k] =
                static_cast<std::size_t>(std::llround((r[static_cast<std::size_t>(k)] - g.origin[k]) / g.spacing[k]));
        for (int k = 0; k < 3; ++k)
            if (!(idx[k] < g.count[k])) throw std::logic_error("read_field_csv: a node off its regular axis");
        const std::size_t n = idx[0] + idx[1] * g.count[0] + idx[2] * g.count[0] * g.count[1];
        if (seen[n])
            throw InputError(
                fmt::format("gas.field_file = \"{}\": node ({}, {}, {}) appears twice (allowed: one row "
                            "per node)",
                            shown(path), r[0], r[1], r[2]));
        seen[n] = 1;
        g.u[n] = {r[3], r[4], r[5]};
    }
    return g;
}

GridData read_field_csv(const std::string& path, const model::Gas& gas) {
    return read_field_csv(path, gas, field_memory_limit_bytes());
}

std::shared_ptr<const motion::GasFlow> flow_of(const model::Case& c) {
    return flow_of(c, inflow::carrier_gas_speed_m_s(c.nozzle, c.process), inflow::outlet_frames(c.nozzle));
}

std::shared_ptr<const motion::GasFlow> flow_of(const model::Case& c, double carrier_gas_m_s,
                                               const std::vector<inflow::OutletFrame>& outlets) {
    switch (c.gas.model) {
        case model::GasModel::none: return nullptr;
        case model::GasModel::uniform:
            return std::make_shared<UniformFlow>(
                Vec3{c.gas.velocity_m_s[0], c.gas.velocity_m_s[1], c.gas.velocity_m_s[2]});
        case model::GasModel::jets: return jets_flow_of(c, carrier_gas_m_s, outlets);
        case model::GasModel::field: break;
    }
    if (c.gas.field_file.empty())
        throw InputError(
            "gas.model = \"field\" needs gas.field_file (allowed: the path of a CSV x,y,z,ux,uy,uz; with VTK, a "
            "VTK file or an OpenFOAM case)");
    // A run asks for its flow several times (engine, observers, outputs): read the file once.
    static std::mutex mutex;
    static std::map<std::string, std::weak_ptr<const FieldFlow>> cache;
    static std::map<std::string, std::shared_ptr<const FieldFlow>> padded_cache;  // kept: its note is said once
    const std::string key =
        fmt::format("{}|{}|{},{},{}|{},{},{}|{}|{}", c.gas.field_file, c.gas.field_length_unit_m, c.gas.field_axes[0],
                    c.gas.field_axes[1], c.gas.field_axes[2], c.gas.field_origin_m[0], c.gas.field_origin_m[1],
                    c.gas.field_origin_m[2], c.gas.outside_error, c.gas.field_array);
    std::shared_ptr<const FieldFlow> flow;
    {
        const std::lock_guard<std::mutex> lock(mutex);
        flow = cache[key].lock();
        if (!flow) {
            try {
                if (is_vtk_field_path(c.gas.field_file))
                    flow = read_vtk_field(c.gas.field_file, c.gas);
                else
                    flow =
                        std::make_shared<const GridFlow>(read_field_csv(c.gas.field_file, c.gas), c.gas.outside_error);
            } catch (const std::bad_alloc&) {  // what the estimates did not foresee (a memory limit below them)
                throw InputError(fmt::format(
                    "gas.field_file = \"{}\": out of memory while reading it (allowed: a field that fits the memory "
                    "this process may use, at most {} on this machine)",
                    shown(c.gas.field_file), bytes_text(field_memory_limit_bytes())));
            }
            cache[key] = flow;
        }
    }
    // The grains start on the outlet discs: the field must hold them.
    const auto uncovered = [&](const FieldFlow& field) -> std::optional<Vec3> {
        for (const inflow::OutletFrame& f : outlets)
            for (double sr : {-0.5, 0.5})
                for (int dir = 0; dir < 2; ++dir) {
                    const Vec3 p = f.centre + (dir ? f.radial : f.tangential) * (sr * c.nozzle.outlet_diameter_m);
                    if (!field.covers(p)) return p;
                }
        return std::nullopt;
    };
    std::optional<Vec3> outside = uncovered(*flow);
    // A cell-centred export's nodes start half a cell inside the domain it was computed on: each cell's value
    // holds up to its walls, so within half a cell of the nodes the grid is taken to reach (each point takes
    // its nearest nodes' velocity), said once on stderr.
    const auto* grid = dynamic_cast<const GridFlow*>(flow.get());
    if (outside && grid && grid->margin_cells() == 0.0) {
        const GridFlow padded(grid->grid(), c.gas.outside_error, 0.5);
        if (!uncovered(padded)) {
            const std::lock_guard<std::mutex> lock(mutex);
            std::shared_ptr<const FieldFlow>& kept = padded_cache[key];
            if (!kept) {
                kept = std::make_shared<const GridFlow>(padded);
                fmt::print(stderr,
                           "dedstream: note: gas.field_file = \"{}\": the outlets reach up to half a cell beyond the "
                           "field's nodes ({} after the transform keys; a cell-centred export's nodes start half a "
                           "cell inside its domain): there the gas takes the nearest nodes' velocity\n",
                           shown(c.gas.field_file), flow->extent_mm());
            }
            flow = kept;
            outside.reset();
        }
    }
    if (outside)
        throw InputError(fmt::format(
            "gas.field_file = \"{}\" does not cover the outlets: ({:.4g}, {:.4g}, {:.4g}) mm on an outlet disc is "
            "outside the field ({} after the transform keys gas.field_length_unit_m, gas.field_axes, "
            "gas.field_origin_mm; a regular grid's nodes may stop half a cell short of the outlets)",
            shown(c.gas.field_file), outside->x * 1e3, outside->y * 1e3, outside->z * 1e3, flow->extent_mm()));
    // Velocities are read in m/s: a field far beyond any gas nozzle's speeds is most likely in other units.
    if (!(flow->max_speed_m_s() <= max_field_speed_m_s))
        throw InputError(
            fmt::format("gas.field_file = \"{}\": a gas speed of {:.4g} m/s (allowed: at most {:g} m/s; "
                        "the field's velocities are read in m/s)",
                        shown(c.gas.field_file), flow->max_speed_m_s(), max_field_speed_m_s));
    return flow;
}

}  // namespace dedstream::gas
