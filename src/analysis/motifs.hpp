#pragma once
// analysis/ owns every statistic of an equilibrated packing (MODEL.md section 7). It reads a
// Packing and returns numbers; it may call geometry/ and contact/.
#include "analysis/backbone.hpp"

#include <vector>

namespace granpack::analysis {

/// Small cliques of the backbone contact graph (vertices: backbone spheres; edges: backbone
/// contacts). MODEL.md section 7, "Motifs".
struct Motifs {
    int n_backbone = 0;
    long triangles = 0; ///< 3-cliques
    /// Mean number of triangles a backbone sphere belongs to, 3 T / n_b.
    double triangles_per_sphere = 0.0;
    long tetrahedra = 0; ///< 4-cliques (four mutually touching spheres)
    int spheres_in_tetrahedron = 0;
    double fraction_in_tetrahedron = 0.0; ///< spheres_in_tetrahedron / n_b
    /// Pairs of tetrahedra with a common face (three common spheres): sum over triangles of
    /// C(t, 2), t the tetrahedra containing the triangle.
    long face_sharing_tetrahedron_pairs = 0;
};
Motifs contact_motifs(const Packing& p, const Backbone& b);

/// One divalent sphere i: a backbone sphere with exactly two backbone contacts, with j and k.
struct DivalentSphere {
    int i = 0, j = 0, k = 0;
    /// tan alpha, alpha the angle between n_ij and the line of the contact points
    /// e = (n_ik - n_ij)/|n_ik - n_ij|: tan alpha = sqrt(1 - (e.n_ij)^2) / |e.n_ij|.
    /// Equilibrium needs tan alpha <= mu.
    double tan_alpha = 0.0;
    double force = 0.0; ///< |F| carried, the mean of |F_ij| and |F_ik| (equal at rest), P a^2
    double N_ij = 0.0, N_ik = 0.0; ///< normal forces of its two contacts, P a^2
};
struct Divalent {
    std::vector<DivalentSphere> spheres;
    double x2 = 0.0; ///< spheres.size() / n
    double mean_tan_alpha = 0.0;
    double max_tan_alpha = 0.0;
    int beyond_coulomb = 0;         ///< spheres with tan alpha > mu (1 + 1e-6): not at rest
    double mean_force = 0.0;        ///< mean of `force`, P a^2
    double mean_force_over_N = 0.0; ///< mean_force / <N> (all backbone contacts)
    int touching_pairs = 0; ///< backbone contacts joining two divalent spheres (MODEL.md: 0)
};
Divalent divalent_spheres(const Packing& p, const Backbone& b);

} // namespace granpack::analysis
