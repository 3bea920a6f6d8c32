#pragma once
// io/ owns files: the HDF5 packing file (docs/FORMAT.md) and the exchange formats of
// docs/IMPORT_EXPORT.md. It reads and writes Packings and never decides physics. It may call
// geometry/.
#include "geometry/packing.hpp"

#include <cmath>
#include <string>

namespace granpack::io {

/// Spheres whose centre lies further than this many cell lengths outside the cell are refused
/// by the text readers: an unwrapped coordinate is a few images away at most, while 1e300 is
/// no periodic image of anything (wrapping it loses every digit).
inline constexpr double kMaxImagesOutside = 1000.0;

/// True when the coordinate x of a cell [lo, lo + L) lies more than kMaxImagesOutside cell
/// lengths away from it (or is not finite).
inline bool far_outside(double x, double lo, double L) {
    return !(std::abs(x - lo) <= kMaxImagesOutside * L);
}

/// The one entry check of every reader (HDF5, LAMMPS data and dump, extended XYZ): a packing
/// that later layers can trust without crashing or lying. Throws FileError
/// "FILE: field 'FIELD': reason" (FIELD names the dataset or the quantity, with the sphere or
/// contact index) when
///   - there are no spheres, or the per-sphere arrays differ in length;
///   - a cell length is not finite, not positive, or smaller than the largest diameter
///     (a sphere would overlap its own image: 1e-300 is refused here);
///   - a radius is not finite or not positive;
///   - a position is not finite or lies outside [0, L] (readers wrap before calling; the
///     HDF5 file stores wrapped positions), a velocity or angular velocity is not finite;
///   - the material is out of range (kappa finite > 0, mu >= 0 or inf, nu in (-1, 0.5],
///     zeta finite >= 0), or pressure_kPa, time or cell/Ldot are not finite;
///   - a stored contact names a sphere out of range, itself, or has a non-finite force,
///     deflection or normal.
/// Only reads: the packing is never modified (bit identity of what passes).
void validate_packing(const Packing& p, const std::string& path);

/// The geometric entry check of every reader, after validate_packing (geometry's
/// check_geometry): refuses (FileError naming particles/position) spheres that interpenetrate
/// by more than kOverlapRefused of the smaller radius, or more than 50 overlapping pairs per
/// sphere (all spheres at one point); warns on stderr above kOverlapFlagged (positions or cell
/// scaled wrongly?); and when stored contacts disagree with the positions (deflection, normal,
/// spheres that do not touch, touching pairs not stored) warns and rebuilds them from the
/// overlaps with Hertz forces and T = 0. Returns true when it rebuilt the contacts.
bool check_geometry_on_entry(Packing& p, const std::string& path);

/// "granpack: warning: PATH: what" on standard error.
void warn(const std::string& path, const std::string& what);

} // namespace granpack::io
