#pragma once
// geometry/ owns the periodic cell, the packing state record, lattices and the geometric
// kernels on them (periodic pair search, radical Voronoi neighbours, bond orientation). It
// may call nothing else.
#include "geometry/pair_search.hpp"

#include <vector>

namespace granpack {

/// Neighbours in the radical (power, Laguerre) Voronoi tessellation of spheres of radii R in
/// the periodic cell: every pair i < j whose cells share a face of positive area, with d the
/// nearest-image branch vector r_j - r_i and r = |d| as pairs_within gives them, sorted by
/// (i, j). Equal radii give the ordinary Voronoi tessellation (fcc: 12 neighbours, bcc: 14).
/// Computed by voro++ (Rycroft 2009; container_poly, periodic on every axis), one thread. A
/// pair whose cells meet through faces of two images (cells a few diameters wide) is listed
/// once. Throws std::invalid_argument for sizes that differ or fewer than 2 spheres.
std::vector<Pair> radical_voronoi_pairs(const Cell& cell, const std::vector<Vec3>& r,
                                        const std::vector<double>& R);

} // namespace granpack
