#pragma once
// analysis/ owns every statistic of an equilibrated packing (MODEL.md section 7). It reads a
// Packing and returns numbers; it may call geometry/ and contact/.
#include "geometry/packing.hpp"
#include "geometry/steinhardt.hpp"

#include <array>
#include <complex>
#include <string>
#include <vector>

namespace granpack::analysis {

/// A reference point of the (Q4_loc, Q6_loc) plane used to classify spheres (MODEL.md section 7).
struct OrderReference {
    std::string name;
    double Q4 = 0.0;
    double Q6 = 0.0;
};

/// fcc (0.191, 0.574), hcp (0.097, 0.485) and, when d_c is one of 1.1, 1.2, 1.3, 1.4 a, the
/// three most frequent disordered pairs of MODEL.md section 7 ("disordered_dense",
/// "disordered_phi0.626", "disordered_phi0.596").
std::vector<OrderReference> builtin_order_references(double dc);

struct BondOrderOptions {
    double dc = 1.4; ///< bond cut-off on the centre distance, a (unequal spheres: R_i + R_j)
    /// Bonds are the radical Voronoi neighbours (faces of the power tessellation, voro++)
    /// instead of the pairs closer than dc; dc is then unused (BondOrder::dc = 0).
    bool voronoi = false;
    double crystalline_product = 0.5;       ///< |sum_m qbar6m(i) qbar6m(j)*| threshold
    int crystalline_min_bonds = 7;          ///< crystalline bonds making a crystalline sphere
    double window = 0.05;                   ///< half-width of the classification box in Q4 and Q6
    bool builtin_references = true;         ///< prepend builtin_order_references(dc)
    std::vector<OrderReference> references; ///< further (Q4, Q6) pairs
};

/// Steinhardt bond-orientational order of all spheres (treatment I), MODEL.md section 7.
struct BondOrder {
    double dc = 0.0;        ///< a
    int n = 0;              ///< spheres
    int n_bonds = 0;        ///< pairs with centre distance < dc
    std::vector<int> bonds; ///< per sphere: number of bonds
    std::vector<double> Q4; ///< per sphere: Q4_loc (0 for a sphere without bonds)
    std::vector<double> Q6; ///< per sphere: Q6_loc
    /// per sphere: qbar_6m for m = 0 .. 6, normalised so sum over m = -6..6 of |qbar|^2 = 1
    std::vector<std::array<std::complex<double>, 7>> qbar6;
    std::vector<int> crystalline_bonds; ///< per sphere
    std::vector<char> crystalline;      ///< per sphere: 1 if >= crystalline_min_bonds
    std::vector<int> cluster;           ///< per sphere: crystalline cluster id, -1 if none
    std::vector<int> cluster_sizes;     ///< sizes of the crystalline clusters

    double Q4_global = 0.0;           ///< Q4 with q_4m averaged over all bonds of the sample
    double Q6_global = 0.0;           ///< Q6 likewise (the "global Q6")
    double Q4_local_mean = 0.0;       ///< mean of Q4_loc over spheres with at least one bond
    double Q6_local_mean = 0.0;       ///< mean of Q6_loc over spheres with at least one bond
    double Q6_crystalline_mean = 0.0; ///< mean of Q6_loc over crystalline spheres (0 if none)
    int n_crystalline = 0;
    int n_crystalline_bonds = 0;       ///< bonds with |qbar6(i) . qbar6(j)*| >= threshold
    double x_cr = 0.0;                 ///< n_crystalline / n
    double Z = 0.0;                    ///< bonds per sphere, 2 n_bonds / n
    double Z_cr = 0.0;                 ///< mean number of bonds of a crystalline sphere (0 if none)
    double cluster_mass_average = 0.0; ///< <n_cr> = sum s^2 / sum s over crystalline clusters
    int largest_cluster = 0;
    std::vector<OrderReference> references;  ///< the pairs classified against
    std::vector<double> reference_fractions; ///< fraction of all n spheres in each box
};

BondOrder bond_order(const Packing& p, const BondOrderOptions& opt);
/// Same with default options at cut-off dc (a).
BondOrder bond_order(const Packing& p, double dc);

} // namespace granpack::analysis
