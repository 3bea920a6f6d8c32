#pragma once
// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness and stability. It may call geometry/, contact/ and analysis/backbone.
#include "rigidity/mechanisms.hpp"
#include "rigidity/suitesparse.hpp"

#include <Eigen/Core>

#include <array>

namespace granpack::rigidity {

/// Contact stiffnesses, one per row of G: K_N = Et sqrt(R*) h^(1/2) on normal rows and
/// K_T = (2 - 2 nu)/(2 - nu) K_N on tangential rows (units P a). h is the deflection implied by
/// the stored elastic normal force N (so K_N = dN/dh at the recorded force).
Eigen::VectorXd contact_stiffness(const Packing& p, const Framework& f);

/// Constitutive stiffness K1 = G^T diag(K) G (N_f x N_f, symmetric positive semi-definite).
SparseMatrix constitutive_stiffness(const SparseMatrix& G, const Eigen::VectorXd& K);

/// Geometric stiffness K2 (MODEL.md section 7, paper appendix B): minus the derivative of the
/// generalised contact forces (forces on u~, moments on dtheta, -sum F_a r_a on eps_a) due to
/// the change of geometry at fixed contact springs: dn = (1/r)(1 - nn) dr_ij,
/// dF = N dn + dT2, dT2 = -[T . dr_ij] n / r + 1/2 [(dtheta_i + dtheta_j) . n] (n x T),
/// moments -R (dn x T + n x dT2), and the change of the lever r_ij in the strain forces,
/// with dr_ij = u~_j - u~_i - eps . r_ij. Non-symmetric with friction. K1 + K2 is the full
/// tangent stiffness: -d(generalised contact force) = (K1 + K2) dq. The load stiffness of the
/// external pressure (the P dOmega term on the strains) is not included.
SparseMatrix geometric_stiffness(const Packing& p, const Framework& f);

/// Columns of the 12 particle degrees of freedom of a contact between spheres i and j in the
/// framework (translations of i, rotations of i, translations of j, rotations of j; -1 where
/// the framework has no such column: a frozen sphere, rotations without friction): the scatter
/// map of per-contact stiffness blocks.
std::array<int, 12> particle_columns(const Framework& f, int i, int j);

/// One contact's part of K2 before it meets the degrees of freedom: the derivatives, with
/// respect to s = (dr_ij, dtheta_i, dtheta_j), of the force F exerted by i on j and of the
/// contact moments on i and on j, at fixed springs (the geometric terms listed above).
/// geometric_stiffness and the elastic moduli (rigidity/moduli.hpp, six strain components)
/// both assemble from it.
struct ContactTangent {
    Eigen::Matrix<double, 3, 9> dF;  ///< d F / d s
    Eigen::Matrix<double, 3, 9> dMi; ///< d (moment on i) / d s, lever change included
    Eigen::Matrix<double, 3, 9> dMj;
    Vec3 F{0.0, 0.0, 0.0};      ///< N n + T (T made tangent; zero without friction)
    Vec3 branch{0.0, 0.0, 0.0}; ///< r_ij
};
ContactTangent contact_tangent(const Packing& p, const ContactState& c, bool friction);

/// Stability by Cholesky (MODEL.md section 7): the trivial translations removed by holding the
/// translation of one free sphere (the one with the largest diagonal stiffness) when no sphere is
/// fixed, and each divalent rolling mechanism blocked by a penalty lambda v v^T / |v|^2, lambda the
/// largest diagonal entry of the matrix tested.
struct StabilityResult {
    bool positive_definite = false; ///< factorised and min pivot > pivot_tolerance * max diag
    double min_pivot = 0.0;         ///< units of the stiffness (P a for translations)
    double max_pivot = 0.0;
    double relative_min_pivot = 0.0; ///< min pivot / max diagonal
    double pivot_tolerance = 0.0;
    int blocked_mechanisms = 0;
    int held_sphere = -1; ///< sphere whose translation was held (-1: none)
    int size = 0;         ///< order of the matrix factorised
    double seconds = 0.0;
};
StabilityResult stability(const Framework& f, const SparseMatrix& K, const MechanismCount& m,
                          double pivot_tolerance = 1e-12);

} // namespace granpack::rigidity
