#include "dedstream/motion/dop853.hpp"

#include <algorithm>
#include <cmath>

namespace dedstream::motion {

namespace {

constexpr int stages = 12;

// Hairer's DOP853 tableau: E. Hairer, S. P. Norsett, G. Wanner, Solving
// Ordinary Differential Equations I, 2nd ed. (Springer 1993), Section II.10,
// the coefficients of Hairer's dop853.f as scipy tabulates them
// (scipy/integrate/_ivp/dop853_coefficients.py: C, A, B, E3, E5), each the
// double nearest the published 30-digit value. Written here as data.
// Row i of a: the stage's weights of stages 0 .. i - 1 (zeros included).
constexpr double a[stages][stages] = {
    {},
    {0.05260015195876773},
    {0.0197250569845379, 0.0591751709536137},
    {0.02958758547680685, 0.0, 0.08876275643042054},
    {0.2413651341592667, 0.0, -0.8845494793282861, 0.924834003261792},
    {0.037037037037037035, 0.0, 0.0, 0.17082860872947386, 0.12546768756682242},
    {0.037109375, 0.0, 0.0, 0.17025221101954405, 0.06021653898045596, -0.017578125},
    {0.03709200011850479, 0.0, 0.0, 0.17038392571223998, 0.10726203044637328, -0.015319437748624402,
     0.008273789163814023},
    {0.6241109587160757, 0.0, 0.0, -3.3608926294469414, -0.868219346841726, 27.59209969944671, 20.154067550477894,
     -43.48988418106996},
    {0.47766253643826434, 0.0, 0.0, -2.4881146199716677, -0.590290826836843, 21.230051448181193, 15.279233632882423,
     -33.28821096898486, -0.020331201708508627},
    {-0.9371424300859873, 0.0, 0.0, 5.186372428844064, 1.0914373489967295, -8.149787010746927, -18.52006565999696,
     22.739487099350505, 2.4936055526796523, -3.0467644718982196},
    {2.273310147516538, 0.0, 0.0, -10.53449546673725, -2.0008720582248625, -17.9589318631188, 27.94888452941996,
     -2.8589982771350235, -8.87285693353063, 12.360567175794303, 0.6433927460157636},
};
// The eighth-order weights.
constexpr double b[stages] = {0.054293734116568765,
                              0.0,
                              0.0,
                              0.0,
                              0.0,
                              4.450312892752409,
                              1.8915178993145003,
                              -5.801203960010585,
                              0.3111643669578199,
                              -0.1521609496625161,
                              0.20136540080403034,
                              0.04471061572777259};
// The eighth-order solution minus the fifth- and the third-order ones.
constexpr double e5[stages] = {0.01312004499419488,
                               0.0,
                               0.0,
                               0.0,
                               0.0,
                               -1.2251564463762044,
                               -0.4957589496572502,
                               1.6643771824549864,
                               -0.35032884874997366,
                               0.3341791187130175,
                               0.08192320648511571,
                               -0.022355307863886294};
constexpr double e3[stages] = {-0.18980075407240762,
                               0.0,
                               0.0,
                               0.0,
                               0.0,
                               4.450312892752409,
                               1.8915178993145003,
                               -5.801203960010585,
                               -0.4226823213237919,
                               -0.1521609496625161,
                               0.20136540080403034,
                               0.02265179219836082};

// sum_j w[j] k[j] over the nonzero weights of the first n.
Vec3 combine(const double* w, const Vec3* k, int n) {
    Vec3 s{};
    for (int j = 0; j < n; ++j)
        if (w[j] != 0.0) s += k[j] * w[j];
    return s;
}

// Hairer's error of one part: h |err5|^2 / sqrt(|err5|^2 + 0.01 |err3|^2), each scaled by the tolerance.
double part_error(const Vec3* k, double h, double tolerance) {
    const double n5 = norm2(combine(e5, k, stages)) / (tolerance * tolerance);
    const double n3 = norm2(combine(e3, k, stages)) / (tolerance * tolerance);
    const double denominator = n5 + 0.01 * n3;
    return denominator > 0.0 ? h * n5 / std::sqrt(denominator) : 0.0;
}

}  // namespace

Dop853Step dop853_step(const Vec3& gravity, const Drag& drag, double radius_m, const Vec3& x, const Vec3& v,
                       const Vec3& a0, double h, double position_tol_m, double velocity_tol_m_s) {
    // y = (x, v), y' = (v, a(x, v)): kx are the stages' velocities, kv their accelerations.
    Vec3 kx[stages], kv[stages];
    kx[0] = v;
    kv[0] = a0;
    for (int i = 1; i < stages; ++i) {
        const Vec3 xi = x + combine(a[i], kx, i) * h, vi = v + combine(a[i], kv, i) * h;
        kx[i] = vi;
        kv[i] = gravity + drag.acceleration(xi, vi, radius_m);
    }
    Dop853Step s;
    s.x = x + combine(b, kx, stages) * h;
    s.v = v + combine(b, kv, stages) * h;
    s.error = std::max(part_error(kx, h, position_tol_m), part_error(kv, h, velocity_tol_m_s));
    return s;
}

}  // namespace dedstream::motion
