#pragma once
// md/ owns soft-sphere molecular dynamics: the force loop, the integrator, the stress-controlled
// cell and the equilibrium criteria. It may call geometry/, contact/, neighbor/.
#include "geometry/packing.hpp"
#include "md/health.hpp"

#include <functional>

namespace granpack::md {

class Dynamics;

/// What a caller's stop rule says after a block of steps.
enum class Next {
    go_on, ///< run the next block
    stop,  ///< the rule holds: relax returns
    renew, ///< after the checkpoint, relax goes on with the engine RelaxRule::renew makes
           ///< (a renumbering of the spheres)
};

/// How a relaxation runs and when it ends: the only thing each caller states.
struct RelaxRule {
    long block = 1;     ///< steps between two looks (health check, rule, checkpoint)
    long max_steps = 0; ///< relax never runs more; the last block is cut to fit
    /// After each block, the contacts synchronised and the health checked, with the steps run
    /// so far by this call: go on, stop or renew. It may throw (a run that must fail).
    std::function<Next(long steps)> look;
    /// When set, called after every step (it reads the engine's stress of that step).
    std::function<void(const Dynamics&)> each_step;
    /// When set, called after a look that did not stop, once `checkpoint_interval_s` of wall
    /// time has passed since the start or the last checkpoint (never after a failed check).
    std::function<void()> checkpoint;
    double checkpoint_interval_s = 60.0;
    /// Called when the rule says renew: the engine to go on with (it stays the caller's).
    std::function<Dynamics&()> renew;
};

struct RelaxOutcome {
    long steps = 0;      ///< run by this call
    bool stopped = true; ///< by the rule; false: max_steps were run first
};

/// The one relaxation loop: blocks of `rule.block` steps of `engine` until the rule stops or
/// max_steps are run, every block watched by `health` (a blow-up throws BlowUp, and the
/// checkpoint taken before it stays the last good state). Order after a block: health, the
/// rule's look, then (unless it stopped or max_steps are reached) the checkpoint when due,
/// then the renewal when asked.
RelaxOutcome relax(Dynamics& engine, Packing& p, const HealthMonitor& health,
                   const RelaxRule& rule);

} // namespace granpack::md
