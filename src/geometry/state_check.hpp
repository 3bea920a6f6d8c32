#pragma once
// geometry/ owns the periodic cell, the packing state record, lattices and the geometric
// kernels on them (periodic pair search, bond orientation). It may call nothing else.
#include "geometry/packing.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>

namespace granpack {

/// A run whose state stopped being physical (non-finite numbers, spheres that interpenetrate,
/// a cell that collapsed or exploded). The message names the step, the likely cause and what to
/// change; the command line exits with code 2 on it, as for a bad input.
struct BlowUp : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Overlap h_ij / min(R_i, R_j) beyond which a state is not a packing of elastic spheres any
/// more: the Hertz law is a small-deflection law, and at half the radius a sphere's centre
/// is inside its neighbour's half. Readers refuse such files; the dynamics stops on them.
inline constexpr double kOverlapRefused = 0.5;
/// Overlap beyond which a packing is flagged on entry: above what the largest contact forces
/// (~5 P a^2) give at kappa = 84 (100 MPa for glass), about 0.07 of the radius.
inline constexpr double kOverlapFlagged = 0.1;

/// The geometry of a packing against its stored contacts (MODEL.md section 2).
struct GeometryCheck {
    double max_overlap = 0.0; ///< largest (R_i + R_j - d_ij) / min(R_i, R_j), 0 if none
    int worst_i = -1, worst_j = -1;
    std::size_t overlapping_pairs = 0;
    /// More overlapping pairs than any packing has (50 per sphere): the search stopped there.
    bool gave_up = false;
    /// Stored contacts whose deflection or normal disagrees with the positions (beyond
    /// 1e-6 a + 1e-3 h, or 1e-6 on the normal), or that name spheres that do not touch.
    std::size_t stored_inconsistent = 0;
    /// Touching pairs (overlap beyond 1e-9 a) that no stored contact names.
    std::size_t touching_not_stored = 0;
    std::string first_inconsistency; ///< readable description of the first one found
    bool contacts_consistent() const {
        return stored_inconsistent == 0 && touching_not_stored == 0;
    }
};

/// Overlaps of every touching pair (one pair search) and the stored contacts compared with
/// them. Requires finite positions and radii and a cell wider than the largest diameter
/// (what io::validate_packing checks before calling it).
GeometryCheck check_geometry(const Packing& p);

/// Empty when every position, velocity, spin, radius and cell length of `p` is finite;
/// otherwise what is not ("position of sphere 17", "cell length L_y").
std::string first_non_finite(const Packing& p);

} // namespace granpack
