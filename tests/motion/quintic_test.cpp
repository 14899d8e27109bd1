// The first root of a quintic (motion/quintic.hpp), against quintics built
// from known roots: the first one at or after the start is found, never
// early and within the stated resolution, however close the next root is.
#include "dedstream/motion/quintic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace dedstream::motion;

namespace {

// Power coefficients of k (s - r_0) ... (s - r_4).
std::vector<double> from_roots(const std::vector<double>& roots, double k) {
    std::vector<double> c{k};
    for (double r : roots) {
        std::vector<double> next(c.size() + 1, 0.0);
        for (std::size_t i = 0; i < c.size(); ++i) {
            next[i + 1] += c[i];
            next[i] -= r * c[i];
        }
        c = next;
    }
    return c;
}

struct Case {
    std::vector<double> c;
    double s_from = 0.0;
    double first = 0.0;  // the expected root, NaN for none
};

// Five simple roots, some inside [0, 1], some outside, one pair `gap` apart;
// the sign chosen so that p is negative at the start.
Case random_case(std::mt19937_64& rng, double gap) {
    std::uniform_real_distribution<double> u(-0.5, 1.5), start(0.0, 0.6);
    std::vector<double> roots;
    const double pair = u(rng);
    roots.push_back(pair);
    roots.push_back(pair + gap);
    for (int i = 0; i < 3; ++i) roots.push_back(u(rng));
    Case c;
    c.s_from = std::bernoulli_distribution(0.5)(rng) ? 0.0 : start(rng);
    // Keep the start clear of every root (a root at the start is the "on the wall" case, tested apart).
    for (double r : roots)
        if (std::abs(r - c.s_from) < 1e-3) roots[0] = 2.0 + gap;
    std::sort(roots.begin(), roots.end());
    c.c = from_roots(roots, 1.0);
    if (quintic::eval(c.c.data(), c.s_from) > 0.0) c.c = from_roots(roots, -1.0);
    c.first = std::nan("");
    for (double r : roots)
        if (r > c.s_from && r <= 1.0) {
            c.first = r;
            break;
        }
    return c;
}

}  // namespace

TEST(Quintic, FirstReachIsTheFirstRootNeverEarly) {
    std::mt19937_64 rng(7);
    int found = 0, none = 0;
    for (double gap : {0.3, 1e-2, 1e-4}) {
        for (int n = 0; n < 4000; ++n) {
            const Case c = random_case(rng, gap);
            const double s = quintic::first_reach(c.c.data(), c.s_from);
            if (std::isnan(c.first)) {
                EXPECT_TRUE(std::isnan(s)) << "gap " << gap << " case " << n << ": found " << s;
                ++none;
                continue;
            }
            ASSERT_FALSE(std::isnan(s)) << "gap " << gap << " case " << n << ": missed the root " << c.first << " from "
                                        << c.s_from;
            // The coefficients' round-off moves the root by up to ~eps sum |c_k| / |p'(root)|.
            double size = 0.0;
            for (double ck : c.c) size += std::abs(ck);
            const double moved = 8e-16 * size / std::abs(quintic::deriv(c.c.data(), c.first));
            EXPECT_GE(s, c.first - moved) << "gap " << gap << " case " << n;          // never early
            EXPECT_LE(s, c.first + 1e-13 + moved) << "gap " << gap << " case " << n;  // to the resolution
            EXPECT_GE(quintic::eval(c.c.data(), s), -8e-16 * size) << "gap " << gap;  // reached there
            ++found;
        }
    }
    EXPECT_GT(found, 4000);  // both kinds are exercised
    EXPECT_GT(none, 1000);
}

// On the wall at the start: heading out counts at once, heading back does not.
TEST(Quintic, OnTheWallAtTheStartCountsOnlyWhenHeadingOut) {
    const std::vector<double> out = from_roots({0.25, 2, 3, 4, 5}, 1.0);       // rises through 0 at 0.25
    EXPECT_EQ(quintic::first_reach(out.data(), 0.25), 0.25);                   // p'(0.25) > 0: through now
    const std::vector<double> back = from_roots({0.25, 0.75, 2, 3, 4}, -1.0);  // p' < 0 at 0.25: back inside
    const double s = quintic::first_reach(back.data(), 0.25);
    EXPECT_NEAR(s, 0.75, 1e-13);
    EXPECT_GE(s, 0.75 - 1e-15);
}

// Two roots closer than the subdivision can see apart are not a miss. Near
// such a pair p is below its round-off (~1e-14 here) for ~1e-7 around it, so
// "there" is as good as doubles can say.
TEST(Quintic, AGrazingPairOfRootsIsNotMissed) {
    for (double gap : {1e-9, 1e-11, 1e-13}) {
        const std::vector<double> c = from_roots({0.4, 0.4 + gap, 2, 3, 4}, 1.0);
        const double s = quintic::first_reach(c.data(), 0.0);
        ASSERT_FALSE(std::isnan(s)) << gap;
        EXPECT_GE(s, 0.4 - 1e-7) << gap;
        EXPECT_LE(s, 0.4 + gap + 1e-13) << gap;
    }
}

// The Bernstein coefficients are computed two at a time (and for two
// quintics at once in the cell exits): the same numbers, to the bit, as the
// plain sum b_k = 0.0 + sum over i <= k of C(k, i) / C(5, i) c_i in order.
TEST(Quintic, BernsteinCoefficientsTwoAtATimeAreThePlainSumsToTheBit) {
    const double binom[6][6] = {{1, 0, 0, 0, 0, 0}, {1, 1, 0, 0, 0, 0}, {1, 2, 1, 0, 0, 0},
                                {1, 3, 3, 1, 0, 0}, {1, 4, 6, 4, 1, 0}, {1, 5, 10, 10, 5, 1}};
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0), scale(-12.0, 2.0);
    for (int n = 0; n < 2000; ++n) {
        double c[6], d[6], want_c[6], want_d[6];
        for (int i = 0; i < 6; ++i) {
            c[i] = u(rng) * std::pow(10.0, scale(rng));
            d[i] = u(rng) * std::pow(10.0, scale(rng));
        }
        for (int k = 0; k < 6; ++k) {
            want_c[k] = want_d[k] = 0.0;
            for (int i = 0; i <= k; ++i) {
                want_c[k] += binom[k][i] / binom[5][i] * c[i];
                want_d[k] += binom[k][i] / binom[5][i] * d[i];
            }
        }
        double one[6], b0[6], b1[6];
        quintic::to_bernstein(c, one);
        quintic::to_bernstein(c, d, b0, b1);
        for (int k = 0; k < 6; ++k) {
            ASSERT_EQ(one[k], want_c[k]) << k;
            ASSERT_EQ(b0[k], want_c[k]) << k;
            ASSERT_EQ(b1[k], want_d[k]) << k;
        }
    }
}
