#pragma once
// md/ owns soft-sphere molecular dynamics: the force loop, the integrator, the stress-controlled
// cell and the equilibrium criteria. It may call geometry/, contact/, neighbor/.
//
// The seam between the procedures (protocol/) and an engine: every stage drives its dynamics
// through Dynamics, made by make_dynamics from a packing and Options. granpack's Engine
// (md/engine.hpp) is the first implementation.
#include "contact/stress.hpp"
#include "geometry/packing.hpp"

#include <limits>
#include <memory>
#include <span>
#include <vector>

namespace granpack::md {

/// The engine reports its stress through the one stress routine of contact/.
using contact::Stress;

/// How one diagonal component of the cell moves (MODEL.md section 3).
struct AxisControl {
    enum class Kind {
        fixed,       ///< L_a does not change
        stress,      ///< M L_a'' = (Omega / L_a)(sigma_aa - target), |L_a'/L_a| capped at I_max
        strain_rate, ///< L_a' / L_a = rate, imposed
    };
    Kind kind = Kind::fixed;
    double value = 0.0; ///< stress: the target sigma_aa (P); strain_rate: the rate (1/tau)
};

/// How the dynamics runs. Reduced units: a = m = P = 1, tau = sqrt(m/(a P)). Made from the run
/// parameters by protocol::md_options (the one translation); the defaults serve tests.
struct Options {
    double dt = 0.0;               ///< time step, tau; 0: derived from the contact stiffness
    double dt_factor = 0.1;        ///< dt = dt_factor sqrt(m / K_N(N = P a^2)), see time_step()
    bool stress_control = true;    ///< every axis at the packing's pressure target; false: fixed
    double cell_mass = 0.0;        ///< M of the cell equation; 0: cell_mass_factor x total mass
    double cell_mass_factor = 1.0; ///< recipes pass parameters.def's (0.3)
    double I_max = std::numeric_limits<double>::infinity(); ///< cap on |L_a'/L_a| tau
    double skin = 0.1;                                      ///< Verlet skin, a
    int threads = 1;                                        ///< OpenMP threads of the force loop
};

/// Special modes of a run, given when the engine is made; the default is none of them.
struct Modes {
    /// Per sphere, 1 for a sphere that does not move (empty: every sphere moves). Contacts
    /// between two frozen spheres are not evaluated; their histories stay as they were.
    /// Dynamics::freeze adds spheres to it during the run (treatment II: a rattler at rest
    /// becomes a support for the others).
    std::vector<char> frozen;
    /// Constant extra force on each sphere, P a^2 (empty: none; treatment II pushes rattlers).
    std::vector<Vec3> external_force;
    /// Only pairs that carry a contact history (touching at the last step, or listed in
    /// Packing::contacts when the engine was made) interact: a contact that opens is gone for
    /// good and no new one forms (the divalent stability test of the paper's appendix D).
    bool no_new_contacts = false;
};

/// The dynamics of one packing, as the procedures see it. The engine works on the Packing it
/// was made from: positions, velocities and the cell are current there after every run();
/// the contact histories after sync_contacts().
class Dynamics {
  public:
    virtual ~Dynamics() = default;
    /// `steps` time steps.
    virtual void run(long steps) = 0;
    void step() { run(1); }
    virtual double dt() const = 0;
    /// Stress of the last step: kinetic (mid-step velocities) + contact (viscous included).
    virtual const Stress& last_stress() const = 0;
    /// Kinetic energy per sphere (translation and rotation), P a^3.
    virtual double kinetic_energy() const = 0;
    /// Net contact force and moment on each sphere at the last evaluation (without the
    /// external forces of Modes).
    virtual std::span<const Vec3> force() const = 0;
    virtual std::span<const Vec3> torque() const = 0;
    /// From the next step on, axis a (0, 1, 2) moves as `c` says.
    virtual void set_axis(int a, const AxisControl& c) = 0;
    virtual const AxisControl& axis(int a) const = 0;
    /// Largest |L_a'/L_a| seen so far, 1/tau.
    virtual double max_strain_rate() const = 0;
    /// Write the contacts (touching pairs with their histories) back into Packing::contacts.
    virtual void sync_contacts() = 0;
    virtual const Modes& modes() const = 0;
    /// From the next step on, sphere i does not move.
    virtual void freeze(std::size_t i) = 0;
};

/// The engine for `p` (granpack's md::Engine).
std::unique_ptr<Dynamics> make_dynamics(Packing& p, const Options& o, Modes modes = {});

} // namespace granpack::md
