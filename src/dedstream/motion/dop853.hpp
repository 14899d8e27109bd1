#pragma once
// One step of Hairer's DOP853, the explicit Runge-Kutta pair of order 8 with
// error estimators of orders 5 and 3 (docs/theory/gas.md#integrators), for
// a grain's x'' = a(x, x'): the alternative to Dormand-Prince 5(4) for a drag
// path's pieces (gas.integrator = "dop853"). Twelve stages, the first being
// a(x0, v0) (the previous step's end); the caller evaluates a at the new
// state only once it accepts the step, so a step costs 11 evaluations and an
// accepted one 12.
#include "dedstream/core/vec3.hpp"
#include "dedstream/motion/drag.hpp"

namespace dedstream::motion {

struct Dop853Step {
    Vec3 x, v;         // the eighth-order solution at t + h
    double error = 0;  // the scaled error estimate: the step is accepted at <= 1
};

// From (x, v) with x'' = a0 there, a step h of x'' = g + drag.acceleration(x, x', r);
// the error is Hairer's combination of the fifth- and third-order estimates,
// per part (position against position_tol_m, velocity against velocity_tol_m_s), the larger.
Dop853Step dop853_step(const Vec3& gravity, const Drag& drag, double radius_m, const Vec3& x, const Vec3& v,
                       const Vec3& a0, double h, double position_tol_m, double velocity_tol_m_s);

// The error estimate's order plus one: the step controller's exponent is -1 / this.
inline constexpr double dop853_error_exponent = 8.0;

}  // namespace dedstream::motion
