#pragma once
// analysis/ owns every statistic of an equilibrated packing (MODEL.md section 7). It reads a
// Packing and returns numbers; it may call geometry/ and contact/.
#include "geometry/packing.hpp"

#include <vector>

namespace granpack::analysis {

/// Rattlers and backbone by iterative removal (paper II.C.1, MODEL.md section 7).
struct Backbone {
    std::vector<char> rattler;             ///< per sphere: 1 if rattler
    std::vector<int> backbone_contacts;    ///< per sphere: contacts with other backbone spheres
    std::vector<char> contact_in_backbone; ///< per entry of Packing::contacts
    int n = 0;                             ///< spheres
    int n_rattlers = 0;
    int n_contacts = 0; ///< force-carrying contacts N > 0 (all spheres)
    int n_backbone_contacts = 0;
    int sweeps = 0;               ///< removal sweeps until nothing changed
    double mean_force = 0.0;      ///< <N> over force-carrying contacts
    double z = 0.0;               ///< 2 N_c / n over backbone contacts
    double z_star = 0.0;          ///< z / (1 - x0)
    double x0 = 0.0;              ///< rattler fraction
    int min_contacts = 0;         ///< threshold used: 4 frictionless, 2 frictional
    double force_tolerance = 0.0; ///< absolute: spheres whose forces all lie below it rattle
};

/// Iteratively remove spheres with fewer than `min_contacts` contacts (4 frictionless, 2
/// frictional when min_contacts <= 0) or whose contact forces all lie below tol * <N>.
Backbone find_backbone(const Packing& p, double relative_tolerance = 1e-4, int min_contacts = 0);

} // namespace granpack::analysis
