#pragma once
// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness and stability. It may call geometry/, contact/ and analysis/backbone.
#include "analysis/backbone.hpp"
#include "geometry/packing.hpp"

#include <Eigen/SparseCore>

#include <vector>

namespace granpack::rigidity {

using SparseMatrix = Eigen::SparseMatrix<double>; ///< column-major, int indices

/// A framework: which spheres carry degrees of freedom, which contacts constrain them.
/// Columns (paper II.B): per free sphere the translation u~ (3, units a) then, with friction,
/// the rotation dtheta (3, radians); then the three diagonal cell strains eps_a = -dL_a/L_a
/// (dimensionless, compression positive) when `strains`. Rows: per contact the relative
/// displacement du_ij of i with respect to j at the contact point (MODEL.md section 2, units a):
/// with friction its normal and two tangential components, without friction the normal one.
struct Framework {
    bool friction = true;          ///< 3 rows per contact and rotation columns (mu > 0)
    bool strains = true;           ///< the three strain columns are present
    std::vector<int> contact_ids;  ///< rows' contacts: indices into Packing::contacts
    std::vector<int> first_column; ///< per sphere: first column of its block, -1 if none
    std::vector<char> present;     ///< per sphere: free or fixed (takes part in contacts)
    int n_free = 0;                ///< spheres with columns
    int n_fixed = 0;               ///< present spheres without columns (held in place)
    int columns = 0;               ///< N_f
    int rows = 0;                  ///< 3 N_c with friction, N_c without

    int dofs_per_sphere() const { return friction ? 6 : 3; }
    int rows_per_contact() const { return friction ? 3 : 1; }
    int first_row(int contact_row_index) const { return rows_per_contact() * contact_row_index; }
    int strain_column(int a) const { return columns - 3 + a; }
    int n_contacts() const { return static_cast<int>(contact_ids.size()); }
};

/// General constructor. `free[i]`: sphere i has columns; `fixed[i]`: sphere i is held in place
/// (no columns, but its contacts constrain its neighbours); `use_contact[c]` selects entries of
/// Packing::contacts (only those with N > 0 and both ends free or fixed, one end free, enter).
/// Empty masks mean: every sphere free, none fixed, every force-carrying contact.
Framework make_framework(const Packing& p, const std::vector<char>& free,
                         const std::vector<char>& fixed, const std::vector<char>& use_contact,
                         bool strains);

/// Whole packing: every sphere free, every contact with N > 0, strains included
/// (N_f = 6 n + 3 with friction, 3 n + 3 without).
Framework whole_framework(const Packing& p);

/// Backbone (rattlers removed with their contacts, analysis::find_backbone), strains included:
/// N_f* = 6 n_b + 3 with friction, 3 n_b + 3 without.
Framework backbone_framework(const Packing& p, const analysis::Backbone& b);

/// Unit normal n_ij from i to the nearest image of j, and the branch vector r_ij = r_j - r_i.
struct ContactGeometry {
    Vec3 n;
    Vec3 branch; ///< r_ij, a
    double r = 0.0;
    double h = 0.0; ///< deflection R_i + R_j - r from the positions, a
};
ContactGeometry contact_geometry(const Packing& p, const ContactState& c);

/// Orthonormal tangent pair (t1, t2) with (n, t1, t2) right-handed; deterministic in n.
void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2);

/// The rigidity matrix G (rows x N_f): G q = du, the contacts' relative displacements for the
/// degrees of freedom q (paper eq. 10, MODEL.md section 2):
///   du_ij = u~_i + dtheta_i x R_i n - u~_j + dtheta_j x R_j n + eps . r_ij.
/// Row order per contact: n, t1, t2 of tangent_basis(n).
SparseMatrix rigidity_matrix(const Packing& p, const Framework& f);

} // namespace granpack::rigidity
