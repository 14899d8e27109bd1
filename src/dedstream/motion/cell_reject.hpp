#pragma once
// The touch reject over a whole cell's lines: FlightLaw::touch_candidates for
// every grain of the cell at once, four grains at a time with AVX2 where the
// processor has it, two at a time (SSE2, the x86-64 baseline) otherwise. The
// same operations in the same order lane by lane, without fused multiply-adds
// (AVX2 alone does not enable FMA), so both give touch_candidates' verdicts
// bit for bit (tests/motion/cell_reject_test.cpp).
#include <cstddef>
#include <cstdint>

#include "dedstream/motion/free_flight.hpp"

namespace dedstream::motion {

// Bit k set: grain k of a cell (lane k % 2 of lines[k / 2]), k < grains <= 64,
// is not rejected for grain i (line fi, radius ri) at time t_now.
using CellReject = std::uint64_t (*)(const FreeFlight& fi, double ri, const FlightPair* lines, std::size_t grains,
                                     double t_now);

// The version for this processor (chosen once).
CellReject cell_reject();
// Each version, for the test: the baseline's, and AVX2's (nullptr where the processor lacks it).
CellReject cell_reject_baseline();
CellReject cell_reject_avx2();

}  // namespace dedstream::motion
