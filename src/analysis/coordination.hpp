#pragma once
// analysis/ owns every statistic of an equilibrated packing (MODEL.md section 7). It reads a
// Packing and returns numbers; it may call geometry/ and contact/.
#include "analysis/backbone.hpp"

#include <vector>

namespace granpack::analysis {

/// Coordination of treatment I (MODEL.md section 7): rattlers stay where they are but count in
/// x_0, and the rare contacts with or between rattlers are ignored.
struct Coordination {
    int n = 0;           ///< spheres
    int n_backbone = 0;  ///< spheres that are not rattlers
    double z = 0.0;      ///< 2 N_c / n, N_c the backbone (force-carrying) contacts
    double z_star = 0.0; ///< z / (1 - x_0), backbone coordination
    double z_all = 0.0;  ///< 2 N / n over every force-carrying contact, rattlers' included
    double x0 = 0.0;     ///< rattler fraction
    /// x[k] = fraction of all n spheres with k backbone contacts; x[0] counts the rattlers.
    std::vector<double> x;
    int contacts_with_rattlers = 0; ///< force-carrying contacts touching a rattler (ignored)
};

Coordination coordination(const Packing& p, const Backbone& b);

} // namespace granpack::analysis
