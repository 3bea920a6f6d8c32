#pragma once
// geometry/ owns the periodic cell, the packing state record and lattices.
// It may call nothing else in granpack.
//
// The numbering of the spheres: which sphere is stored where. Physics does not depend on it,
// but the speed of the force loop does (neighbours in space close in memory), and so do the
// bits of a run (the order of each sphere's force sum). Packing::id keeps the number each sphere
// was made or imported with, whatever its place.
#include "geometry/packing.hpp"

#include <vector>

namespace granpack {

/// The spheres in the order of cubic bins of about one largest diameter in scaled coordinates,
/// z slowest, then y, then x; within a bin, as they are now (a stable sort). Halves of this
/// order are slabs across z, so the threads of md::Engine (contiguous ranges of spheres) share
/// only two faces; consecutive spheres are neighbours in space. A deterministic function of the
/// positions, radii and cell.
std::vector<int> spatial_order(const Packing& p);

/// Renumber p: new sphere k is old sphere order[k] (a permutation of 0..n-1, else
/// std::invalid_argument). Positions, velocities, spins, radii and ids follow (ids are made
/// 1..n first if empty); the contacts are renamed, turned so that i < j (their tangential force
/// and normal change sign) and sorted by (i, j).
void renumber(Packing& p, const std::vector<int>& order);

/// Put p's spheres back in the order of their ids (renumber); ids that are then 1..n are
/// dropped (Packing::id empty), as a packing that was never renumbered has them.
void renumber_by_id(Packing& p);

/// The sphere ids of p: Packing::id, or 1..n when it is empty.
std::vector<std::int64_t> sphere_ids(const Packing& p);

} // namespace granpack
