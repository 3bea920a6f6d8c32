#pragma once
// analysis/ owns every statistic of an equilibrated packing (MODEL.md section 7). It reads a
// Packing and returns numbers; it may call geometry/ and contact/.
#include "geometry/packing.hpp"

#include <vector>

namespace granpack::analysis {

/// Pair correlation g(r) of the spheres selected by `include` (all when empty), normalised so
/// that n points placed independently and uniformly in the cell give 1 in every bin:
/// g(r_k) = N_k / [ (n (n - 1) / 2) (V_shell,k / V) ], N_k the pairs with r in bin k.
/// With a few distinct radii (a mixture: 2 to kMaxSpecies of them) the partial g_ab(r) of every
/// species pair a <= b too, each normalised the same way by its own pair count: n_a (n_a - 1) / 2
/// for a = b, n_a n_b for a != b; the pair-count weighted mean of the partials is g(r).
struct PairCorrelation {
    int n = 0;             ///< spheres counted
    double dr = 0.0;       ///< bin width, a
    std::vector<double> r; ///< bin centres, a
    std::vector<double> g;
    std::vector<long> pairs; ///< N_k, for error bars (relative error ~ 1/sqrt(N_k))
    struct Partial {
        int a = 0, b = 0; ///< species, indices into `radii`
        std::vector<double> g;
        std::vector<long> pairs;
    };
    std::vector<double> radii;     ///< the species' radii, ascending (empty: one size, or too many)
    std::vector<int> species_n;    ///< selected spheres of each species
    std::vector<Partial> partials; ///< (0,0), (0,1), ..., (1,1), ... in that order
};
inline constexpr int kMaxSpecies = 4;
/// r_max (a) is clipped below half the shortest cell edge. On the OpenMP threads; integer
/// counts, so the same result for any thread count.
PairCorrelation pair_correlation(const Packing& p, double r_max, double dr,
                                 const std::vector<char>& include = {});

/// Gap-dependent coordination z(h): mean number of neighbours j of a selected sphere with
/// gap r_ij - R_i - R_j below h (contacts, gap <= 0, count at every h), among the spheres
/// selected by `include` (all when empty): z(h) = 2 #{pairs with gap < h} / n_selected.
/// Treatment I selects all spheres, treatment III the backbone. On the OpenMP threads (the
/// gaps are sorted before counting: the same result for any thread count).
struct GapCoordination {
    int n = 0;             ///< spheres counted
    std::vector<double> h; ///< gaps, a (logarithmic grid)
    std::vector<double> z;
};
GapCoordination gap_coordination(const Packing& p, double h_min = 1e-5, double h_max = 0.5,
                                 int points_per_decade = 10, const std::vector<char>& include = {});

/// Least-squares fit z(h) = B + A h^beta over the grid points with h_lo <= h <= h_hi (paper:
/// h_lo = 1e-4 a, h_hi ~ 0.3 a for A, 0.2 B, 0.04 C, 0.05 D). B and A are linear given beta,
/// so beta is bracketed by a scan of the reduced one-dimensional problem and then all three
/// are refined by Levenberg-Marquardt.
struct PowerLawFit {
    double B = 0.0, A = 0.0, beta = 0.0;
    double h_lo = 0.0, h_hi = 0.0; ///< fit range actually used (grid points inside), a
    int points = 0;
    double rms_residual = 0.0; ///< sqrt(mean (z - fit)^2)
    double max_residual = 0.0; ///< max |z - fit|
    double r_squared = 0.0;    ///< 1 - SS_res / SS_tot
    bool converged = false;
};
PowerLawFit fit_power_law(const GapCoordination& zh, double h_lo, double h_hi);

} // namespace granpack::analysis
