#include "dedstream/observe/density_sampler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "dedstream/model/presets.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;
using namespace dedstream::observe;

TEST(DensitySampler, SamplesTheParabolaAtRegularTimesInsideTheSlice) {
    DensitySampler s(1e-5, 0.4e-3, motion::FlightLaw({0, 0, 9.81}));
    s.on_free_flight(7, 2.5e-6, {0, 0.1e-3, 0}, {1.0, 0, 5.0});
    ContactRecord c;
    c.grain_i = 7;
    c.grain_j = 8;
    c.onset_time_s = 4.5e-5;  // samples at 1e-5 .. 4e-5
    s.on_contact_began(c);
    ASSERT_EQ(s.samples().size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
        const double t = 1e-5 * static_cast<double>(k + 1), tau = t - 2.5e-6;
        EXPECT_DOUBLE_EQ(s.samples()[k].time_s, t);
        EXPECT_NEAR(s.samples()[k].x_m, tau, 1e-18);
        EXPECT_NEAR(s.samples()[k].z_m, 5.0 * tau + 0.5 * 9.81 * tau * tau, 1e-18);
    }
    // Outside the slice: no samples.
    s.on_free_flight(9, 0.0, {0, 1e-3, 0}, {0, 0, 5});
    s.on_grain_left(9, 1e-4, {}, {});
    EXPECT_EQ(s.samples().size(), 4u);
}

namespace {
// Both engines' samples of the stream of `c` (reference, then fast), each sorted by (time, x, z).
std::vector<std::vector<DensitySampler::Sample>> samples_of_both_engines(model::Case c) {
    std::vector<std::vector<DensitySampler::Sample>> out;
    for (auto e : {model::EngineKind::reference, model::EngineKind::fast}) {
        c.run.engine = e;
        DensitySampler s(2e-5, 0.4e-3, motion::FlightLaw::of(c));
        RunOptions o;
        o.observers.push_back(&s);
        o.keep_contacts = false;
        run_case(c, o);
        std::vector<DensitySampler::Sample> v = s.samples();
        std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
            return std::tie(a.time_s, a.x_m, a.z_m) < std::tie(b.time_s, b.x_m, b.z_m);
        });
        out.push_back(std::move(v));
    }
    return out;
}
}  // namespace

TEST(DensitySampler, BothEnginesGiveTheSameStreamDensity) {
    // The same case: the free flights both engines report must give the same
    // samples, up to the few grains whose paths chaos has changed.
    model::Case c = model::default_case();
    c.powder.grains = 200;
    const auto with_contacts = samples_of_both_engines(c);
    EXPECT_GT(with_contacts[0].size(), 1000u);
    EXPECT_NEAR(static_cast<double>(with_contacts[1].size()), static_cast<double>(with_contacts[0].size()),
                0.02 * with_contacts[0].size());
}

// Without contacts every grain flies its inflow parabola in both engines,
// whose one free flight each reports as the inflow drew it: the same samples,
// one by one, bit for bit (measured: no difference at all).
TEST(DensitySampler, WithoutContactsBothEnginesGiveTheSameSamples) {
    model::Case c = model::default_case();
    c.powder.grains = 200;
    c.contact.enabled = false;
    const auto samples = samples_of_both_engines(c);
    const auto &ref = samples[0], &fast = samples[1];
    ASSERT_GT(ref.size(), 1000u);
    ASSERT_EQ(fast.size(), ref.size());
    for (std::size_t k = 0; k < ref.size(); ++k) {
        EXPECT_EQ(fast[k].time_s, ref[k].time_s) << "sample " << k;
        EXPECT_EQ(fast[k].x_m, ref[k].x_m) << "sample " << k;
        EXPECT_EQ(fast[k].z_m, ref[k].z_m) << "sample " << k;
    }
}
