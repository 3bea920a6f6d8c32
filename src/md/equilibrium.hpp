#pragma once
// md/ owns soft-sphere molecular dynamics: the force loop, the integrator, the stress-controlled
// cell and the equilibrium criteria. It may call geometry/, contact/, neighbor/.
#include "geometry/packing.hpp"

#include <string>
#include <vector>

namespace granpack::md {

/// Thresholds of MODEL.md section 4, in reduced units (P = a = 1).
struct EquilibriumThresholds {
    double force = 1e-4;   ///< net elastic force on every sphere, P a^2
    double moment = 1e-4;  ///< net elastic moment on every sphere, P a^3 (ours)
    double stress = 1e-4;  ///< |sigma_aa - Sigma| / Sigma, each diagonal elastic stress
    double kinetic = 1e-8; ///< kinetic energy per particle, P a^3
};

struct Criterion {
    std::string name;
    double value = 0.0;
    double threshold = 0.0;
    bool met() const { return value < threshold; }
};

struct EquilibriumReport {
    std::vector<Criterion> criteria; ///< force, moment, stress, kinetic, in that order
    bool all_met() const {
        for (const auto& c : criteria)
            if (!c.met()) return false;
        return !criteria.empty();
    }
    const Criterion& get(const std::string& name) const;
};

/// Evaluate every criterion of MODEL.md section 4 from the packing's contacts (elastic forces
/// only) and velocities.
EquilibriumReport check_equilibrium(const Packing& p, const EquilibriumThresholds& t = {});

/// Kinetic energy per particle, translations and rotations, P a^3.
double kinetic_energy_per_particle(const Packing& p);

} // namespace granpack::md
