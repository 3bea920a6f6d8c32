#pragma once
// io/ owns files: the HDF5 packing file (docs/FORMAT.md) and the exchange formats of
// docs/IMPORT_EXPORT.md. It reads and writes Packings and never decides physics. It may call
// geometry/, contact/ for contacts rebuilt from overlaps, and analysis/ for the per-sphere fields
// of .vtu and pictures.
#include "io/formats.hpp"

#include <string>
#include <vector>

namespace granpack::io {

/// A LAMMPS dump snapshot read as a packing, with what the reduced units hide.
struct LammpsDump {
    /// Reduced units: lengths divided by the mean diameter, v = omega = 0, Packing::steps =
    /// the timestep, contacts rebuilt from the overlaps (tangential_forces_known = false).
    Imported imported;
    double length_unit = 1.0; ///< the mean diameter, in the dump's length unit
    long timestep = 0;
    std::vector<long> ids; ///< LAMMPS atom id of each sphere (spheres are ordered by id)
};

/// Read a LAMMPS text dump ("dump ... custom ... id type x y z radius" or diameter; also
/// xs/ys/zs scaled or xu/yu/zu unwrapped coordinates; extra columns are skipped) of an
/// orthogonal periodic box ("ITEM: BOX BOUNDS pp pp pp"), snapshot opt.frame. The material
/// is Material's defaults overridden by `opt` (a dump does not hold it), so forces follow from
/// the Hertz law with Et = kappa^1.5 in units of P a^2. Lengths are divided by the mean
/// diameter (a = 1, exact for equal spheres of diameter 1). Errors are FileError
/// "FILE:LINE: reason".
LammpsDump read_lammps_dump_snapshot(const std::string& path, const ImportOptions& opt = {});

} // namespace granpack::io
