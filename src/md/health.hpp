#pragma once
// md/ owns soft-sphere molecular dynamics: the force loop, the integrator, the stress-controlled
// cell and the equilibrium criteria. It may call geometry/, contact/, neighbor/.
#include "geometry/packing.hpp"
#include "geometry/state_check.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace granpack::md {

class Dynamics;

/// Limits beyond which a run is declared blown up (MODEL.md section 3). None is reached by a
/// healthy run of any shipped recipe by orders of magnitude; each is a symptom of an unstable
/// integration or of parameters outside the contact law's range.
struct HealthLimits {
    /// Largest contact deflection h / min(R_i, R_j) (geometry's kOverlapRefused).
    double max_deflection = kOverlapRefused;
    /// Kinetic energy per sphere beyond this many times max(its value at the start, P a^3).
    /// Compressing a gas at Phi = 0.45 into a packing releases ~0.3 P a^3 per sphere.
    double kinetic_growth = 1e3;
    /// Cell lengths beyond this factor of their start values, either way.
    double cell_change = 10.0;
};

/// Watches an MD run: `check` after every block of steps (it reads the packing after
/// Dynamics::sync_contacts) and `run` around Dynamics::run. A failure throws BlowUp with the step,
/// what went wrong, the likely cause and what to change; the caller keeps its last good
/// checkpoint (written only after a passed check).
class HealthMonitor {
  public:
    /// `what` names the run in messages ("equilibrate", "treatment II"); `advice` is the
    /// run's own knobs ("dt_factor = 0.1, zeta = 0.98, kappa = 1e4").
    HealthMonitor(const Packing& p, std::string what, std::string knobs, HealthLimits l = {});
    /// Throws BlowUp when the state of `p` (contacts synchronised) breaks a limit.
    void check(const Packing& p) const;
    /// engine.run(steps) (one step at a time, each followed by `each_step`, when that is
    /// given), then sync_contacts and check; an exception of the engine itself (a pair search
    /// on non-finite positions) becomes a BlowUp with the same context. md::relax runs its
    /// blocks through it.
    void run(Dynamics& engine, Packing& p, long steps,
             const std::function<void(const Dynamics&)>& each_step = {}) const;

  private:
    [[noreturn]] void fail(const Packing& p, const std::string& what,
                           const std::string& cause) const;
    std::string what_, knobs_;
    HealthLimits limits_;
    double kinetic_limit_ = 0.0;
    Vec3 L0_;
};

} // namespace granpack::md
