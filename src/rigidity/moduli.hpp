#pragma once
// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness, stability and the static elastic moduli. It may call geometry/, contact/
// and analysis/ (backbone; the Coulomb-limit test of analysis/forces.hpp).
#include "geometry/packing.hpp"
#include "rigidity/framework.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace granpack::rigidity {

/// 6 x 6 elastic tensor in Voigt notation: components 1..6 = xx, yy, zz, yz, xz, xy; strains
/// compression-positive (eps_aa = -dL_a/L_a, as the strain columns of the rigidity matrix), with
/// engineering shears eps_4 = 2 eps_yz ...; stresses compression-positive (contact::stress).
/// dsigma_I = C_IJ deps_J, units of P (reduced units) like the stress.
using Voigt6 = Eigen::Matrix<double, 6, 6>;

/// Isotropic projections of one tensor (docs/ANALYSIS.md "Elastic moduli").
struct TensorSummary {
    Voigt6 C = Voigt6::Zero();
    double B = 0.0; ///< Voigt average bulk: (C11+C22+C33 + 2(C12+C13+C23)) / 9
    double G = 0.0; ///< Voigt average shear: (C11+C22+C33 - (C12+C13+C23) + 3(C44+C55+C66))/15
    double B_reuss = 0.0;          ///< from S = C^-1: 1 / (S11+S22+S33 + 2(S12+S13+S23))
    double G_reuss = 0.0;          ///< 15 / (4(S11+S22+S33) - 4(S12+S13+S23) + 3(S44+S55+S66))
    bool reuss_defined = false;    ///< symmetric part of C positive definite
    double anisotropy_index = 0.0; ///< A^U = 5 G/G_reuss + B/B_reuss - 6 (0: isotropic)
    double anisotropy_norm = 0.0;  ///< |C - C_iso| / |C| (Frobenius, Mandel form)
    double asymmetry = 0.0;        ///< |C - C^T| / |C| (non-zero only with K2)
    double deviatoric_xy = 0.0;    ///< (C11 + C22 - C12 - C21) / 4: response to (e, -e, 0)
};

/// A tensor from its components: projections, Reuss averages, anisotropy.
TensorSummary summarise(const Voigt6& C);

struct ModuliOptions {
    double rattler_tolerance = 1e-4; ///< find_backbone's relative force tolerance
    double kernel_tolerance = 1e-9;  ///< divalent mechanisms (count_mechanisms)
    /// Contacts at the Coulomb limit (analysis::at_coulomb_limit): false keeps them elastic
    /// (the default: the static tensor of small reversible increments); true gives them a zero
    /// tangential stiffness along T (they slide freely in that direction).
    bool sliding = false;
    bool with_K2 = true; ///< also the tensor with the geometric stiffness (LU of K1 + K2)
};

/// The elastic moduli of a packing (docs/ANALYSIS.md "Elastic moduli").
struct Moduli {
    bool solved = false; ///< K1's particle block was positive definite once blocked
    std::string failure; ///< why not, when not
    bool frictional = false;
    bool sliding = false; ///< the option used
    int n = 0;
    int n_backbone = 0;
    int contacts = 0;           ///< backbone contacts
    int sliding_contacts = 0;   ///< of them at the Coulomb limit
    int blocked_mechanisms = 0; ///< divalent rolling mechanisms blocked by a penalty
    int held_sphere = -1;       ///< sphere whose translation was held
    int order = 0;              ///< order of the particle system solved
    double volume = 0.0;        ///< cell volume, a^3
    Eigen::Matrix3d stress = Eigen::Matrix3d::Zero(); ///< elastic contact stress, P
    double pressure_kPa = 0.0; ///< the physical P the reduced unit stands for
    double mean_KN = 0.0;      ///< <K_N> over backbone contacts, P a
    double mean_KT = 0.0;      ///< <K_T> (elastic value, sliding or not), P a
    TensorSummary K1;          ///< relaxed, constitutive stiffness only
    TensorSummary K1_affine;   ///< Voigt (affine) estimate: K_ee / V
    TensorSummary K1K2;        ///< relaxed with K1 + K2, Cauchy stress increment
    TensorSummary K1K2_affine;
    bool has_K2 = false;
    double seconds = 0.0;
};

/// The static elastic tensor of an equilibrated packing under its confining stress: the
/// backbone's translations and rotations relax (condensed out, C = (1/V)(K_ee - K_eu K_uu^-1
/// K_ue)) for the six macroscopic strains. K1: CHOLMOD; K1 + K2: sparse LU (K2 is not
/// symmetric with friction). Throws std::invalid_argument for a packing without contacts.
Moduli elastic_moduli(const Packing& p, const ModuliOptions& o = {});

/// {"moduli": {...}}: every key documented in docs/ANALYSIS.md.
nlohmann::json to_json(const Moduli& m);
nlohmann::json tensor_json(const TensorSummary& t);

/// The rigidity matrix of a framework (made with strains) with its three diagonal strain
/// columns replaced by the six Voigt ones: columns 0 .. m-1 the particles' (m = f.columns - 3),
/// m + J the strain eps_J; du_ij = ... + (sum_J B_J eps_J) r_ij.
SparseMatrix rigidity_matrix6(const Packing& p, const Framework& f);

/// The geometric stiffness K2 (rigidity/stiffness.hpp) in the layout of rigidity_matrix6:
/// dr_ij = u~_j - u~_i - eps . r_ij and the strain forces -sum F . (B_J r_ij).
SparseMatrix geometric_stiffness6(const Packing& p, const Framework& f);

/// The strain matrix of Voigt component J (0..5): eps = sum_J B_J eps_J, B_3 = (e_y e_z^T +
/// e_z e_y^T)/2 for the engineering shear eps_4 = 2 eps_yz, and so on.
Eigen::Matrix3d voigt_basis(int J);

} // namespace granpack::rigidity
