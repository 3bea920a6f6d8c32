#pragma once
// contact/ owns the contact law of MODEL.md section 2 (Hertz, normal viscosity, Mindlin tangential
// spring with Walton rescaling, Coulomb, transport with the contact), the contacts a packing's
// overlaps imply and the stress of its contact forces. It calls only geometry/.
#include "geometry/packing.hpp"

#include <Eigen/Core>

namespace granpack::contact {

/// Stress tensor (units P), split into its kinetic and contact parts.
struct Stress {
    Eigen::Matrix3d kinetic = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d contact = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d total() const { return kinetic + contact; }
    double pressure() const { return total().trace() / 3.0; }
};

/// sigma_ab = (1/Omega)[sum_i m v_i^a v_i^b + sum_{i<j} F_ij^a r_ij^b] (MODEL.md section 3). The
/// one routine that turns sums into a stress: the cell controller (md/), the equilibrium
/// detector, the analysis report and the tests all go through it. It lives below md/ and
/// analysis/ so that analysis/ reads stresses without depending on the dynamics.
Stress make_stress(const Eigen::Matrix3d& mvv_sum, const Eigen::Matrix3d& virial_sum,
                   double volume);

/// sum_i m v_i v_i^T over the peculiar velocities.
Eigen::Matrix3d kinetic_sum(const Packing& p);

/// sum over the packing's contacts of F_ij r_ij^T with the elastic force F_ij = N n + T.
Eigen::Matrix3d elastic_virial_sum(const Packing& p);

/// Stress of a packing from its velocities and its contacts' elastic forces.
Stress stress(const Packing& p);

} // namespace granpack::contact
