// md/ owns soft-sphere molecular dynamics: the force loop, the integrator, the stress-controlled
// cell and the equilibrium criteria. It may call geometry/, contact/, neighbor/.
#include "md/health.hpp"

#include "md/dynamics.hpp"
#include "md/equilibrium.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace granpack::md {

HealthMonitor::HealthMonitor(const Packing& p, std::string what, std::string knobs, HealthLimits l)
    : what_(std::move(what)), knobs_(std::move(knobs)), limits_(l), L0_(p.cell.L) {
    const double ke = kinetic_energy_per_particle(p);
    kinetic_limit_ = limits_.kinetic_growth * std::max(std::isfinite(ke) ? ke : 0.0, 1.0);
}

void HealthMonitor::fail(const Packing& p, const std::string& what,
                         const std::string& cause) const {
    throw BlowUp(fmt::format("{}: the run blew up at MD step {} (t = {:.6g} tau): {}. {} ({})",
                             what_, p.steps, p.time, what, cause, knobs_));
}

void HealthMonitor::check(const Packing& p) const {
    const std::string bad = first_non_finite(p);
    if (!bad.empty())
        fail(p, "the " + bad + " is not finite",
             "The time step is too large for the contact stiffness or the damping is out of "
             "range: lower dt_factor or zeta");
    double worst = 0.0;
    const ContactState* wc = nullptr;
    for (const ContactState& c : p.contacts) {
        const double rel = c.h / std::min(p.R[c.i], p.R[c.j]);
        if (rel > worst) {
            worst = rel;
            wc = &c;
        }
    }
    if (wc && worst > limits_.max_deflection)
        fail(p,
             fmt::format("spheres {} and {}{} overlap by {:.3g} of the smaller radius (limit {})",
                         wc->i, wc->j,
                         p.id.size() != p.size()
                             ? std::string()
                             : fmt::format(" (ids {} and {})", p.id[wc->i], p.id[wc->j]),
                         worst, limits_.max_deflection),
             "The Hertz law holds for small deflections only: the stiffness number kappa is "
             "too small for this pressure (kappa ~ 1 / typical deflection), or the time step "
             "too large; raise kappa (lower P_kPa) or lower dt_factor");
    const double ke = kinetic_energy_per_particle(p);
    if (ke > kinetic_limit_)
        fail(p,
             fmt::format("the kinetic energy per sphere is {:.3g} P a^3, above {:.3g} ({} times "
                         "its start value or P a^3)",
                         ke, kinetic_limit_, limits_.kinetic_growth),
             "The integration is unstable: lower dt_factor; with the stress control, a larger "
             "cell_mass or a finite I_max slows the cell");
    for (int a = 0; a < 3; ++a) {
        const double ratio = p.cell.L[a] / L0_[a];
        if (!(ratio < limits_.cell_change && ratio > 1.0 / limits_.cell_change))
            fail(p,
                 fmt::format("the cell length L_{} went from {:.6g} to {:.6g} (limit: a factor "
                             "{})",
                             "xyz"[a], L0_[a], p.cell.L[a], limits_.cell_change),
                 "The stress control diverged: give a finite I_max or a larger cell_mass, and "
                 "check that the target pressure suits kappa");
    }
}

void HealthMonitor::run(Dynamics& engine, Packing& p, long steps,
                        const std::function<void(const Dynamics&)>& each_step) const {
    try {
        if (!each_step) {
            engine.run(steps);
        } else {
            for (long s = 0; s < steps; ++s) {
                engine.run(1);
                each_step(engine);
            }
        }
    } catch (const BlowUp& e) {
        engine.sync_contacts();
        fail(p, e.what(), "The state diverged within the last steps: lower dt_factor or zeta");
    }
    engine.sync_contacts();
    check(p);
}

} // namespace granpack::md
