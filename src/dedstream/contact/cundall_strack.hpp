#pragma once
// The elastic-frictional contact law of the paper (eqs. 1-5): YADE's
// Ip2_FrictMat_FrictMat_FrictPhys stiffnesses and Law2_ScGeom_FrictPhys_CundallStrack
// forces, with ScGeom's contact kinematics. Both engines call this one function,
// so they share the physics by construction.
//
// Conventions (as in YADE): grain i is "1", grain j is "2"; the normal n points
// from i to j; the overlap u_N = r_i + r_j - |x_j - x_i| > 0 in contact.
#include "dedstream/core/vec3.hpp"

namespace dedstream::contact {

// K_N = 4 E_i r_i E_j r_j / (2 E_i r_i + 2 E_j r_j)   (paper eq. 1; E r for equal grains)
double normal_stiffness(double youngs_i, double radius_i, double youngs_j, double radius_j);

// YADE's FrictPhys uses the same harmonic mean for E nu; for one material this is
// exactly K_S = nu K_N (paper eq. 2).
double shear_stiffness(double youngs_i, double radius_i, double poisson_i, double youngs_j, double radius_j,
                       double poisson_j);

// Stiffnesses and friction of one pair, fixed for the life of a contact.
struct PairProperties {
    double normal_stiffness = 0.0;   // K_N [N/m]
    double shear_stiffness = 0.0;    // K_S [N/m]
    double friction_coefficient = 0.0;  // mu = tan(friction angle)
};

// History carried from step to step by one contact.
struct ContactState {
    Vec3 normal;        // contact normal at the previous step
    Vec3 shear_force;   // F_S, kept in the (turning) tangent plane
    bool fresh = true;  // no step computed yet: the contact has just begun
    bool sliding = false;  // the Coulomb cap was active at the last step
};

// The two grains as the force computation sees them at one step: positions at
// t, velocities and spins at the half step t - dt/2 (leapfrog).
struct PairKinematics {
    Vec3 position_i, position_j;
    Vec3 velocity_i, velocity_j;
    Vec3 spin_i, spin_j;
    double radius_i = 0.0, radius_j = 0.0;
};

struct ContactForces {
    Vec3 force_on_i;   // the force on j is its opposite
    Vec3 torque_on_i;
    Vec3 torque_on_j;
    double normal_force = 0.0;  // K_N u_N (scalar, >= 0)
    double overlap = 0.0;       // u_N
};

// One contact-law step for a pair known to overlap. Updates the contact state
// (normal, shear force) and returns the forces and torques to apply.
ContactForces cundall_strack_step(ContactState& state, const PairKinematics& k, const PairProperties& p,
                                  double dt);

}  // namespace dedstream::contact
