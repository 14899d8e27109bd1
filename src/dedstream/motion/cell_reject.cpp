#include "dedstream/motion/cell_reject.hpp"

#include "dedstream/motion/flight_law.hpp"

namespace dedstream::motion {

namespace {

std::uint64_t baseline(const FreeFlight& fi, double ri, const FlightPair* lines, std::size_t grains, double t_now) {
    std::uint64_t kept = 0;
    for (std::size_t k = 0; k < grains; k += 2)
        kept |= static_cast<std::uint64_t>(FlightLaw::touch_candidates(fi, ri, lines[k / 2], t_now)) << k;
    return grains >= 64 ? kept : kept & ((std::uint64_t{1} << grains) - 1);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define DEDSTREAM_CELL_REJECT_AVX2 1

using Quad = double __attribute__((vector_size(32)));
using Half = FlightPair::Lanes;

// Lanes 0-1 from one pair's component, 2-3 from the next pair's.
[[gnu::target("avx2"), gnu::always_inline]] inline Quad join(const double (&lo)[2], const double (&hi)[2]) {
    return __builtin_shufflevector(FlightPair::load(lo), FlightPair::load(hi), 0, 1, 2, 3);
}

[[gnu::target("avx2")]] std::uint64_t avx2(const FreeFlight& fi, double ri, const FlightPair* lines,
                                           std::size_t grains, double t_now) {
    std::uint64_t kept = 0;
    std::size_t k = 0;
    for (; k + 2 < grains; k += 4) {  // two pairs (the second may be half used: masked below)
        const FlightPair& a = lines[k / 2];
        const FlightPair& b = lines[k / 2 + 1];
        const Quad Ux = join(a.Ux, b.Ux), Uy = join(a.Uy, b.Uy), Uz = join(a.Uz, b.Uz);
        const Quad wx = Ux - fi.U.x, wy = Uy - fi.U.y, wz = Uz - fi.U.z;
        const Quad dx = (join(a.Px, b.Px) - fi.P.x) + wx * t_now, dy = (join(a.Py, b.Py) - fi.P.y) + wy * t_now,
                   dz = (join(a.Pz, b.Pz) - fi.P.z) + wz * t_now;
        const Quad bb = dx * wx + dy * wy + dz * wz;
        const Quad reach = ri + join(a.radius, b.radius);
        const Quad c = (dx * dx + dy * dy + dz * dz) - reach * reach;
        const auto rejected = (c > 0.0) & ((bb >= 0.0) | (bb * bb < (wx * wx + wy * wy + wz * wz) * c));
        const unsigned mask = (rejected[0] ? 0u : 1u) | (rejected[1] ? 0u : 2u) | (rejected[2] ? 0u : 4u) |
                              (rejected[3] ? 0u : 8u);
        kept |= static_cast<std::uint64_t>(mask) << k;
    }
    for (; k < grains; k += 2)  // a last pair alone
        kept |= static_cast<std::uint64_t>(FlightLaw::touch_candidates(fi, ri, lines[k / 2], t_now)) << k;
    return grains >= 64 ? kept : kept & ((std::uint64_t{1} << grains) - 1);
}
#endif

}  // namespace

CellReject cell_reject_baseline() { return baseline; }

CellReject cell_reject_avx2() {
#ifdef DEDSTREAM_CELL_REJECT_AVX2
    if (__builtin_cpu_supports("avx2")) return avx2;
#endif
    return nullptr;
}

CellReject cell_reject() {
    static const CellReject chosen = cell_reject_avx2() ? cell_reject_avx2() : baseline;
    return chosen;
}

}  // namespace dedstream::motion
