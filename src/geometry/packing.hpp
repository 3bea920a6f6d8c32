#pragma once
// geometry/ owns the periodic cell, the packing state record and lattices.
// It may call nothing else in granpack.
#include "geometry/cell.hpp"
#include "geometry/provenance.hpp"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace granpack {

/// Material and loading in reduced units: diameter a = 1, mass m = 1 (for a = 1), target
/// pressure P = 1, time unit tau = sqrt(m / (a P)). MODEL.md section 1.
struct Material {
    double kappa = 39000.0; ///< stiffness number (Et/P)^(2/3); Et = kappa^1.5 in units of P
    double nu = 0.3;        ///< Poisson ratio
    double mu = 0.0;        ///< Coulomb friction coefficient; infinity means no sliding
    double zeta = 0.98;     ///< normal damping, fraction of critical
    // Variants of the tangential law (MODEL.md section 2), for sensitivity studies; the
    // defaults are the paper's law.
    bool walton = true;         ///< scale T by K_T(h)/K_T(h_old) when the deflection decreases
    bool rotate_T = true;       ///< T turns with the contact (false: projected on the new plane)
    bool coulomb_total = false; ///< Coulomb bound mu times the total N (false: the elastic N)
    double Et() const { return std::pow(kappa, 1.5); }
    bool paper_tangential_law() const { return walton && rotate_T && !coulomb_total; }
    bool frictionless() const { return mu == 0.0; }
    static double infinite_mu() { return std::numeric_limits<double>::infinity(); }
};

/// One contact's persistent state, stored with i < j. T is the elastic tangential force
/// exerted by i on j (units P a^2); N the elastic normal force (P a^2, > 0 repulsive) at the
/// last force evaluation; h the deflection R_i + R_j - r at that time (a); n the unit normal
/// from i to the nearest image of j at that time (kept so a resumed run rotates T exactly as
/// the uninterrupted one).
struct ContactState {
    int i = 0;
    int j = 0;
    Vec3 T{0.0, 0.0, 0.0};
    Vec3 n{0.0, 0.0, 0.0};
    double N = 0.0;
    double h = 0.0;
};

/// Where a recipe stands, so that an interrupted run resumes exactly where it stopped.
struct RecipeProgress {
    int stage = 0;                 ///< index of the stage under way (all before it are done)
    std::uint64_t stage_steps = 0; ///< MD steps done in that stage
    std::int64_t probe_start = -1; ///< equilibrate: stage step at which velocities were zeroed
};

/// The state of a packing: what a recipe transforms, analysis reads and I/O stores.
/// Positions are physical (units a), wrapped in the cell; velocities are the peculiar
/// (non-affine) velocities L . ds/dt (a/tau); angular velocities in 1/tau.
struct Packing {
    Cell cell;
    std::vector<Vec3> r;                ///< centres
    std::vector<Vec3> v;                ///< peculiar velocities
    std::vector<Vec3> omega;            ///< angular velocities
    std::vector<double> R;              ///< radii (a/2 for the paper's monodisperse samples)
    std::vector<ContactState> contacts; ///< contacts with their tangential history
    /// The number of each sphere as it was made or imported (1-based, as LAMMPS atom ids; unique),
    /// which stays with the sphere when md runs renumber the spheres for speed
    /// (geometry/renumber.hpp); empty: sphere i is number i + 1.
    std::vector<std::int64_t> id;

    Material material;
    double pressure_target = 1.0; ///< Sigma, isotropic, units of P (always 1 in reduced units)
    double pressure_kPa = 10.0;   ///< the physical P this packing stands for (metadata)
    std::uint64_t seed = 0;
    /// Where the packing began, set once by whatever made it (a lattice, an import, Python);
    /// the stages that followed are in `provenance`, and history() reads both.
    std::string recipe;
    double time = 0.0;       ///< simulated time, tau
    std::uint64_t steps = 0; ///< MD steps done so far
    RecipeProgress progress;
    Provenance provenance; ///< parameters and stage records of the recipes that made it

    /// Readable history of how the packing was made (origin, then one clause per stage).
    std::string history() const { return granpack::history(recipe, provenance); }

    std::size_t size() const { return r.size(); }
    /// Mass of sphere i: density chosen so that a sphere of diameter 1 has mass 1.
    double mass(std::size_t i) const { return 8.0 * R[i] * R[i] * R[i]; }
    /// Moment of inertia of a solid sphere, 2/5 m R^2.
    double inertia(std::size_t i) const { return 0.4 * mass(i) * R[i] * R[i]; }
    double solid_volume() const {
        double s = 0.0;
        for (double Ri : R)
            s += 4.0 / 3.0 * M_PI * Ri * Ri * Ri;
        return s;
    }
    /// Solid fraction Phi.
    double phi() const { return solid_volume() / cell.volume(); }
    double max_radius() const {
        double m = 0.0;
        for (double Ri : R)
            m = std::max(m, Ri);
        return m;
    }
};

} // namespace granpack
