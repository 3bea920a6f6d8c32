#pragma once
// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness and stability. It may call geometry/, contact/ and analysis/backbone.
#include "rigidity/framework.hpp"

#include <Eigen/Core>

#include <vector>

namespace granpack::rigidity {

/// Free rolling of a divalent sphere i touching j and k (MODEL.md section 7, paper appendix D),
/// per unit w0: Omega_i = 2 e, v_i = D t, e = (n_ik - n_ij)/|n_ik - n_ij|, t along n_ij x n_ik,
/// D = 2 R_i sqrt(1 - (e.n_ij)^2) (= a sqrt(1 - (e.n_ij)^2) for equal spheres). Both contact
/// points are then at rest: the sphere rolls without sliding on its two fixed neighbours.
struct DivalentMechanism {
    int sphere = -1;
    int contact_a = -1, contact_b = -1; ///< indices into Packing::contacts
    Vec3 e{0.0, 0.0, 0.0};              ///< axis of the rolling (line of the contact points)
    Vec3 velocity{0.0, 0.0, 0.0};       ///< v_i per unit w0, a
    Vec3 rotation{0.0, 0.0, 0.0};       ///< Omega_i per unit w0 (= 2 e)
    double D = 0.0;                     ///< a
    double tan_alpha = 0.0;             ///< tan of the angle between n_ij and e (<= mu needed)
    double residual = 0.0;              ///< |G v|_max / (|v| max|G|): 0 for an exact mechanism
    bool in_kernel = false;             ///< residual below the kernel tolerance
};

/// The independent count of k: mechanisms identified one by one from the geometry.
/// 1. Peeling: free spheres with at most 1 (friction) or 3 (frictionless) contacts to the
///    spheres that remain are peeled off repeatedly. Re-attached in reverse order, each brings
///    d = 6 (3) columns and 3c (c) rows acting on its own columns through a block that is checked
///    to have full row rank, so it adds exactly d - 3c (d - c) mechanisms and no self-stress.
/// 2. The core left behind: 3 trivial translations when no sphere is fixed (if the core is
///    empty, the 3 strains alone), plus one rolling mechanism per divalent core sphere, each
///    verified to lie in ker G numerically. Its other degrees of freedom are taken as blocked:
///    that is the claim of MODEL.md section 7 which `identity_holds` tests.
struct MechanismCount {
    int trivial = 0;                  ///< 3 translations (or the 3 free strains of an empty core)
    int divalent = 0;                 ///< divalent core spheres whose mechanism is in ker G
    int divalent_spheres = 0;         ///< core spheres with exactly 2 contacts (friction only)
    int divalent_pairs_touching = 0;  ///< contacts between two divalent spheres (paper: none)
    int divalent_cone_violations = 0; ///< divalent spheres with tan alpha > mu
    int peeled_spheres = 0;
    int peeled_mechanisms = 0;
    int core_spheres = 0;
    bool determined = true; ///< every peeled block had full row rank
    int total() const { return trivial + divalent + peeled_mechanisms; }
    std::vector<DivalentMechanism> mechanisms; ///< the divalent ones
    std::vector<char> core_contact;            ///< per framework contact: not removed by peeling
};

/// The mechanism vector of a divalent sphere as a column vector of the framework (N_f).
Eigen::VectorXd mechanism_vector(const Framework& f, const DivalentMechanism& m);

/// Count mechanisms from the geometry; `G` is rigidity_matrix(p, f), used only to verify the
/// divalent vectors (|G v| <= kernel_tolerance |v| max|G|).
MechanismCount count_mechanisms(const Packing& p, const Framework& f, const SparseMatrix& G,
                                double kernel_tolerance = 1e-9);

} // namespace granpack::rigidity
