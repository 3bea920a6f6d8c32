#pragma once
// The peer benchmark, defined once: the system of bench/lammps_iso_compress.in (and of the
// LIGGGHTS and YADE inputs beside it) as granpack runs it, for `granpack bench iso-compress`
// and bench_md. A stress-controlled compression of a frictional Hertz-Mindlin gas from an FCC
// lattice at Phi = 0.45 (WARM steps), then a timed dense phase (STEPS steps). Its MD options
// come from the parameter table (parameters.def) through md_options, as a preparation's do.
#include "geometry/packing.hpp"
#include "md/engine.hpp"
#include "protocol/parameters.hpp"

#include <cstdint>

namespace granpack::protocol {

/// The peer inputs' time step, tau (LAMMPS `timestep 2.5e-4`).
inline constexpr double peer_dt = 2.5e-4;
/// The seed of the lattice velocities (the LAMMPS input's `velocity ... 4928459`).
inline constexpr std::uint64_t peer_seed = 4928459;

/// The run parameters of the benchmark with n = 4 k^3 spheres: the inputs' material (mu = 0.3,
/// nu = 0.3, Et = 7.70e6 in units of P, i.e. kappa = 39000; zeta = 0.98, the paper's normal
/// damping where LAMMPS has Tsuji's), the seed above, the cell mass M = the total particle mass
/// (cell_mass = 0, cell_mass_factor = 1), no strain-rate cap (I_max = -1); skin, threads and
/// renumber_interval as given (peer_options sets the time step to peer_dt). Throws
/// std::invalid_argument when n is not 4 k^3.
RecipeParams peer_params(int n, int threads, double skin, int renumber_interval);

/// The start: params.n spheres of diameter 1 on an FCC lattice at Phi = 0.45 with Maxwell
/// velocities at kT = 1 drawn from params.seed, with the parameters' material.
Packing peer_gas(const RecipeParams& params);

/// The engine's options of the benchmark: md_options(params, true) (stress-controlled cell).
md::Options peer_options(const RecipeParams& params);

/// What a run reports of its timed phase.
struct PeerTiming {
    double wall_s = 0.0;   ///< wall clock of the timed phase
    double cpu_s = 0.0;    ///< CPU time of the process in the timed phase (all threads)
    int builds = 0;        ///< neighbour-list builds in the timed phase
    double pressure = 0.0; ///< of the last step
};

/// Run `warm` untimed steps of `p`, then `steps` timed ones. As equilibrate does (and LAMMPS
/// sorts its atoms every 1000 steps by default), the spheres are renumbered in bins of the cell
/// (geometry/renumber.hpp) every params.renumber_interval steps (0: never) and the engine made
/// anew; that work is timed too. On return p holds the final state, contacts synchronised.
PeerTiming run_peer_benchmark(const RecipeParams& params, Packing& p, long warm, long steps);

/// A digest (FNV-1a over 64-bit words) of the bits of the positions, in the spheres' order: two
/// runs that print the same one ended in the same state bit for bit.
std::uint64_t positions_digest(const Packing& p);

} // namespace granpack::protocol
