// md/ owns soft-sphere molecular dynamics: the force loop, the integrator, the stress-controlled
// cell and the equilibrium criteria. It may call geometry/, contact/, neighbor/.
#include "md/relax.hpp"

#include "md/dynamics.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace granpack::md {

RelaxOutcome relax(Dynamics& engine, Packing& p, const HealthMonitor& health,
                   const RelaxRule& rule) {
    if (rule.block < 1) throw std::invalid_argument("relax: block must be at least 1 step");
    if (rule.max_steps < 0) throw std::invalid_argument("relax: max_steps must not be negative");
    if (!rule.look) throw std::invalid_argument("relax: no stop rule");
    using Clock = std::chrono::steady_clock;
    auto last_checkpoint = Clock::now();
    Dynamics* e = &engine;
    RelaxOutcome out;
    while (out.steps < rule.max_steps) {
        const long n = std::min(rule.block, rule.max_steps - out.steps);
        health.run(*e, p, n, rule.each_step);
        out.steps += n;
        const Next next = rule.look(out.steps);
        if (next == Next::stop) return out;
        if (out.steps >= rule.max_steps) break;
        if (rule.checkpoint &&
            std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >=
                rule.checkpoint_interval_s) {
            rule.checkpoint();
            last_checkpoint = Clock::now();
        }
        if (next == Next::renew) {
            if (!rule.renew)
                throw std::logic_error("relax: the rule renews without RelaxRule::renew");
            e = &rule.renew();
        }
    }
    out.stopped = false;
    return out;
}

} // namespace granpack::md
