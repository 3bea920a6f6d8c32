#pragma once
// io/ owns files: the HDF5 packing file (docs/FORMAT.md) and the exchange formats of
// docs/IMPORT_EXPORT.md. It reads and writes Packings and never decides physics. It may call
// geometry/, contact/ for contacts rebuilt from overlaps, and analysis/ for the per-sphere fields
// of .vtu and pictures.
#include "geometry/packing.hpp"
#include "geometry/renumber.hpp"
#include "io/packing_file.hpp"

#include <optional>
#include <string>
#include <vector>

namespace granpack::io {

/// The file formats granpack reads and writes (docs/IMPORT_EXPORT.md).
enum class Format {
    h5,          ///< granpack HDF5 packing file: the full state (read and write)
    lammps_data, ///< LAMMPS data file, atom_style sphere (read and write)
    lammps_dump, ///< LAMMPS text dump, custom id type x y z radius vx vy vz (read and write)
    vtu,         ///< VTK XML unstructured grid for ParaView (write only)
    xyz,         ///< extended XYZ (read and write)
};

/// "h5", "lammps-data", "lammps-dump", "vtu", "xyz".
std::string format_name(Format f);
/// Accepts the names above and the short forms "data", "dump", "extxyz", "hdf5";
/// throws FileError listing the known names otherwise.
Format format_from_name(const std::string& name);
/// From the file extension (.h5 .hdf5, .data .lmp, .dump .lammpstrj, .vtu, .xyz .extxyz);
/// nullopt when the extension is not one of these.
std::optional<Format> format_from_extension(const std::string& path);
/// false for formats that granpack only writes (vtu).
bool readable(Format f);

/// What a text file does not say about the packing. Given values override what the file
/// states (granpack writes kappa, mu, nu, zeta and P into its data and xyz headers); the
/// rest falls back to the file, then to Material's defaults.
struct ImportOptions {
    std::optional<double> kappa, mu, nu, zeta;
    std::optional<double> pressure_kPa;
    int frame = -1; ///< dumps and multi-frame xyz: 0 the first snapshot, -1 the last
};

/// A packing read from any readable format.
struct Imported {
    Packing packing;
    /// false for the text formats: T is not stored there, contacts are rebuilt from the
    /// overlaps with the Hertz force and T = 0 (pass to analysis::Options).
    bool tangential_forces_known = true;
    Format format = Format::h5;
};

/// Read `path` in format `f`; every error is a FileError "FILE:LINE: reason" (text formats)
/// or "FILE: field: reason" (HDF5).
Imported read_any(const std::string& path, Format f, const ImportOptions& opt = {});
/// Read with the format chosen from the extension; FileError when it is unknown.
Imported read_any(const std::string& path, const ImportOptions& opt = {});
/// Write `p` to `path` in format `f`. HDF5 keeps the spheres in their order with their ids
/// (particles/id); the exchange formats list them by id (in_id_order; vtu with the fields of
/// sphere_fields of that copy), LAMMPS's with the ids as atom ids.
void write_any(const std::string& path, const Packing& p, Format f);
/// A copy of p with its spheres sorted by id (the order they were made or imported in).
Packing in_id_order(const Packing& p);
/// Importers: the file's atom ids of the spheres in their order, kept as Packing::id unless
/// they are 1..n (then id stays empty).
void keep_ids(Packing& p, const std::vector<long>& ids);

/// LAMMPS data file for `atom_style sphere` (columns id type diameter density x y z), units
/// lj with a = 1: diameter 2R, density 6/pi so that the mass is 8 R^3 (a sphere of diameter
/// 1 has mass 1), box [0, L_a) periodic. A Velocities section holds v and omega. The first
/// (comment) line carries the material as key=value pairs so granpack reads it back.
void write_lammps_data(const std::string& path, const Packing& p);
Imported read_lammps_data(const std::string& path, const ImportOptions& opt = {});

/// LAMMPS text dump, one snapshot: ITEM: ATOMS id type x y z radius vx vy vz, timestep =
/// Packing::steps, box [0, L_a) pp pp pp (io/lammps_dump.cpp).
void write_lammps_dump(const std::string& path, const Packing& p);
/// read_lammps_dump_snapshot(path, opt).imported (io/lammps_dump.hpp): lengths are divided by
/// the mean diameter (exact for equal spheres of diameter 1), velocities are not imported
/// (zero), contacts rebuilt.
Imported read_lammps_dump(const std::string& path, const ImportOptions& opt = {});

/// Extended XYZ: Lattice="Lx 0 0 0 Ly 0 0 0 Lz" Properties=species:S:1:pos:R:3:radius:R:1:
/// velo:R:3:omega:R:3 pbc="T T T" plus the material as key=value pairs; species "G".
void write_xyz(const std::string& path, const Packing& p);
/// Reads orthogonal lattices only; needs pos and radius (or radii) properties, reads velo
/// (or vel, velocities) and omega when present, skips any other property column.
Imported read_xyz(const std::string& path, const ImportOptions& opt = {});

/// Per-sphere fields written into a .vtu (computed by analysis/ at its defaults).
struct SphereFields {
    std::vector<int> coordination; ///< backbone contacts per sphere (0 for rattlers)
    std::vector<char> rattler;     ///< 1 if rattler (analysis::find_backbone, tolerance 1e-4)
    std::vector<double> Q6;        ///< local Q6 at d_c = 1.4 a (analysis::bond_order)
    std::vector<char> contact_in_backbone; ///< per entry of Packing::contacts
};
/// Fields of `p`; Q6 is 0 when the cell is too small for the d_c = 1.4 cell list.
SphereFields sphere_fields(const Packing& p);

/// VTK XML UnstructuredGrid (ASCII). Points 0 .. n-1 are the sphere centres carrying radius,
/// velocity, coordination, rattler, Q6, sphere (its index) and image = 0. A contact whose
/// nearest image of j is not the j in the cell adds one point at r_i + r_ij (image = 1,
/// fields of j), so no line crosses the cell. Cells: n VTK_VERTEX (one per sphere), then one
/// VTK_LINE per entry of Packing::contacts with cell fields normal_force N and
/// tangential_force |T| (P a^2; 0 on the vertices) and backbone (1 for backbone contacts).
/// FieldData "cell_lengths" holds L.
void write_vtu(const std::string& path, const Packing& p, const SphereFields& fields);

/// Contacts of a packing read without them: every pair with R_i + R_j - r > 0, N from the
/// Hertz law of p.material, T = 0, n the unit branch vector. Throws FileError (naming
/// `path`) when the cell is too small for the cell list. Every text reader comes here: the one
/// call into the overlap search of the layers below.
void rebuild_contacts(Packing& p, const std::string& path);

} // namespace granpack::io
