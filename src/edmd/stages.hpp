#pragma once
// edmd/ owns event-driven hard-sphere dynamics (MODEL.md section 5) and its stages.
// It may call geometry/ only.
#include "geometry/packing.hpp"

#include <cstdint>
#include <vector>

namespace granpack::edmd {

// Stages of the preparation recipes (MODEL.md sections 5 and 6), as plain functions that transform
// a Packing and return what they measured. Conventions for every result below:
// - "collisions per sphere" is N_coll / n, total collisions over the number of spheres, the
//   convention of LS codes and, by its counts, of the paper (each sphere takes part in twice
//   as many, since every collision involves two).
// - reduced pressure Z = P V / (n k T) from the collision virial,
//   P V = (2/3) K + (1/3 t) sum_coll J r_ij, with n k T = (2/3) K, K the kinetic energy
//   averaged over the time t of the measurement window. For elastic spheres Z is the
//   compressibility factor P / (rho k T).
// - mean free time: n t / (2 N_coll), the mean time between two collisions of a sphere (tau).

/// Measurements over one window of an event-driven run.
struct Window {
    std::uint64_t collisions = 0;
    double collisions_per_sphere = 0.0;
    double time = 0.0;             ///< tau
    double reduced_pressure = 0.0; ///< Z = P V / (n k T)
    double mean_free_time = 0.0;   ///< tau
};

struct MeltOptions {
    double q6_liquid = 0.05;  ///< stop once the global Q6 falls below this
    double bond_cutoff = 1.4; ///< d_c of the bonds entering Q6 (a), MODEL.md section 7
    double check_every = 5.0; ///< collisions per sphere between two Q6 evaluations
    double min_collisions_per_sphere = 0.0;
    double max_collisions_per_sphere = 5000.0; ///< give up (melted = false) beyond this
};
struct MeltResult {
    bool melted = false;
    double q6_initial = 0.0;
    double q6 = 0.0;                    ///< global Q6 at the end
    double collisions_per_sphere = 0.0; ///< total it took
    double time = 0.0;                  ///< tau
    Window last;                        ///< the last check interval (Z, mean free time)
};
/// Melt a crystal (the FCC start at 0.45 of granpack::fcc_lattice, with its Maxwell
/// velocities) by elastic hard-sphere dynamics at fixed volume until the global Q6 falls to
/// the liquid level. Positions, velocities and p.time are updated.
MeltResult melt(Packing& p, const MeltOptions& options = {});

struct MixResult {
    Window run;
    bool drew_velocities = false; ///< true if p had no kinetic energy and Maxwell was drawn
};
/// "Mixing" (MODEL.md section 5): elastic hard-sphere dynamics at fixed volume for a given number
/// of collisions per sphere. If p has no kinetic energy (a packing from MD), Maxwell velocities
/// at kT = 1 (m a^2/tau^2) are drawn from `seed` first; otherwise p's velocities are used.
MixResult mix(Packing& p, double collisions_per_sphere, std::uint64_t seed);

struct GrowOptions {
    double gamma = 1e-2;               ///< (d sigma/dt)/v_rms, MODEL.md section 5
    double target_phi = 0.61;          ///< stop when the solid fraction reaches it
    double max_reduced_pressure = 1e6; ///< ... or when Z over a window exceeds this (jammed)
    /// Velocities are rescaled to the initial v_rms, restoring gamma, after every this many
    /// collisions per sphere (collisions pump kinetic energy into growing spheres).
    double rescale_every = 1.0;
    std::vector<double> phi_edges{0.49, 0.58, 0.61}; ///< collision counts between these
    double max_collisions_per_sphere = 1e5;          ///< safety stop
    /// Scale positions and cell afterwards so that the radii return to their initial values
    /// (diameter 1, a = 1 units) at unchanged Phi.
    bool restore_initial_radii = true;
    bool record_history = true; ///< one GrowSample per window
};
struct PhiInterval {
    double phi_lo = 0.0;
    double phi_hi = 0.0;
    bool complete = false;              ///< the run went through the whole interval
    double collisions_per_sphere = 0.0; ///< collisions per sphere spent in it (so far)
};
struct GrowSample {
    double phi = 0.0;                   ///< at the window's end
    double collisions_per_sphere = 0.0; ///< cumulative
    double reduced_pressure = 0.0;      ///< over the window
    double mean_free_time = 0.0;        ///< over the window (tau)
};
struct GrowResult {
    double phi_initial = 0.0;
    double phi = 0.0; ///< final solid fraction
    bool reached_target = false;
    bool jammed = false; ///< stopped by max_reduced_pressure
    double collisions_per_sphere = 0.0;
    double time = 0.0;             ///< tau, in the units of the run (before the final rescaling)
    double reduced_pressure = 0.0; ///< over the last window
    double mean_free_time = 0.0;   ///< over the last window (tau)
    double min_separation_speed = 0.0;  ///< min over collisions of vn' - u_c (a/tau), >= 0
    std::vector<PhiInterval> intervals; ///< between consecutive phi_edges
    std::vector<GrowSample> history;
};
/// Lubachevsky-Stillinger compression (MODEL.md section 5) at fixed cell: all radii grow in
/// proportion with d sigma/dt = gamma v_rms (sigma the mean diameter, v_rms the initial
/// mass-weighted rms speed, restored at every rescale). p needs velocities (kinetic energy
/// > 0). At the end p holds the grown configuration, rescaled to the initial radii unless
/// disabled, with velocities rescaled to the initial v_rms.
GrowResult grow(Packing& p, const GrowOptions& options = {});

/// Homogeneous expansion by lambda: positions, cell lengths and cell velocity times lambda.
void expand(Packing& p, double lambda);

/// Hand-over of a hard-sphere configuration to soft-sphere MD: velocities and angular
/// velocities zero, no contacts.
void to_md(Packing& p);

/// Hand-over of an MD packing to hard spheres: expand by lambda (which must open every
/// contact), contacts cleared, omega zero, Maxwell velocities at kT (m a^2/tau^2) from seed.
/// Throws std::invalid_argument if spheres still overlap after the expansion.
void from_md(Packing& p, double lambda, double kT, std::uint64_t seed);

/// Carnahan-Starling compressibility factor of the hard-sphere fluid,
/// (1 + phi + phi^2 - phi^3)/(1 - phi)^3.
double carnahan_starling(double phi);

struct BenchResult {
    int n = 0;
    double phi = 0.0;
    std::uint64_t collisions = 0; ///< timed collisions
    double seconds = 0.0;         ///< wall-clock time of the timed part
    double collisions_per_second = 0.0;
    double Z = 0.0;                     ///< compressibility factor measured over the timed part
    double Z_carnahan_starling = 0.0;   ///< reference at phi
    double stale_fraction = 0.0;        ///< stale events per collision
    double updates_per_collision = 0.0; ///< neighbour-list updates per collision
    double mean_neighbours = 0.0;       ///< mean neighbour-list length at the end
};
/// EDMD speed: n = 4 k^3 spheres from FCC at phi with Maxwell velocities (seed), 50
/// collisions per sphere of warm-up (FCC at 0.45 melts within it), then `collisions` timed
/// collisions on this thread.
BenchResult run_benchmark(int n, double phi, long collisions, std::uint64_t seed);

} // namespace granpack::edmd
