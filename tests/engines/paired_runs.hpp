#pragma once
// The engines' agreement on a stream, grain by grain: both engines run one
// case (one inflow), and their collided fractions at each stand-off are
// compared as paired outcomes.
//
// SPEC §9's tolerance (three combined standard errors plus 0.01) treats the
// two runs as independent samples. They are not: every grain enters both at
// the same instant and place, so a grain no contact reaches, or whose
// contacts both engines resolve alike, has the same outcome in both, and the
// difference of the fractions has an error from the discordant grains alone,
// 3-10x smaller at 400-600 grains (and zero when none differ). A contact
// resolved otherwise flips both its grains (and what they meet next), so the
// grains' differences come in clusters: the error is taken as that of
// clusters of two, sqrt(2) times the independent one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "dedstream/model/case.hpp"
#include "dedstream/observe/measurements.hpp"
#include "dedstream/simulation.hpp"

namespace dedstream::test_support {

struct PairedFractionDifference {
    double difference = 0.0;      // b - a
    double standard_error = 0.0;  // of the difference
    std::int64_t a_only = 0, b_only = 0;
};

inline PairedFractionDifference paired_collided_difference(const observe::CollidedFraction& a,
                                                           const observe::CollidedFraction& b, std::size_t standoff) {
    constexpr double cluster = 2.0;
    PairedFractionDifference p;
    const std::int64_t n = a.total_grains();
    for (std::int64_t g = 0; g < n; ++g) {
        const bool in_a = a.collided(standoff, g), in_b = b.collided(standoff, g);
        p.a_only += in_a && !in_b;
        p.b_only += in_b && !in_a;
    }
    const double G = static_cast<double>(n);
    p.difference = static_cast<double>(p.b_only - p.a_only) / G;
    // d_g = b_g - a_g is -1, 0 or 1: its variance is E[d^2] - E[d]^2.
    const double variance = static_cast<double>(p.a_only + p.b_only) / G - p.difference * p.difference;
    p.standard_error = std::sqrt(cluster * std::max(variance, 0.0) / G);
    return p;
}

// Both engines' runs of a case, and which grains collided within each stand-off in each.
struct EngineRuns {
    RunResult reference, fast;
    observe::CollidedFraction reference_grains, fast_grains;

    EngineRuns(model::Case c, RunOptions o)
        : reference_grains(c.domain.standoffs_m, c.powder.grains), fast_grains(c.domain.standoffs_m, c.powder.grains) {
        const std::vector<observe::Observer*> given = o.observers;
        for (const auto& [engine, grains, result] :
             {std::tuple{model::EngineKind::reference, &reference_grains, &reference},
              std::tuple{model::EngineKind::fast, &fast_grains, &fast}}) {
            c.run.engine = engine;
            o.observers = given;
            o.observers.push_back(grains);
            *result = run_case(c, o);
        }
    }
    EngineRuns(const EngineRuns&) = delete;  // the runs' observers were these members
    EngineRuns& operator=(const EngineRuns&) = delete;
};

// Every stand-off's collided fraction differs between the engines by at most
// three standard errors of the paired difference (exactly 0 when no grain's
// outcome differs).
inline void expect_paired_agreement(const EngineRuns& runs, const std::string& what) {
    for (std::size_t s = 0; s < runs.reference.standoffs.size(); ++s) {
        const PairedFractionDifference p = paired_collided_difference(runs.reference_grains, runs.fast_grains, s);
        // The observers saw what the runs report.
        EXPECT_NEAR(runs.fast.standoffs[s].fraction - runs.reference.standoffs[s].fraction, p.difference, 1e-12)
            << what;
        EXPECT_LE(std::abs(p.difference), 3.0 * p.standard_error)
            << what << ", stand-off " << s << ": reference " << runs.reference.standoffs[s].fraction << ", fast "
            << runs.fast.standoffs[s].fraction << " (" << p.a_only << " grains collided in the reference engine only, "
            << p.b_only << " in the fast engine only)";
    }
}

}  // namespace dedstream::test_support
