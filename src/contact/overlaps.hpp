#pragma once
// contact/ owns the contact law of MODEL.md section 2 (Hertz, normal viscosity, Mindlin tangential
// spring with Walton rescaling, Coulomb, transport with the contact), the contacts a packing's
// overlaps imply and the stress of its contact forces. It calls only geometry/.
#include "geometry/packing.hpp"

namespace granpack::contact {

/// Replace p.contacts by the overlapping pairs (nearest image), sorted by (i, j), with Hertz
/// normal forces from p.material and no tangential force (what a file without contact data
/// allows: LAMMPS dumps, XYZ; and the rigidity test networks). Any cell size: the periodic
/// pair search falls back to all pairs in cells too small for its cell list.
void contacts_from_overlaps(Packing& p);

} // namespace granpack::contact
