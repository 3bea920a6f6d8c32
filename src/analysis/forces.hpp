#pragma once
// analysis/ owns every statistic of an equilibrated packing (MODEL.md section 7). It reads a
// Packing and returns numbers; it may call geometry/ and contact/.
#include "analysis/backbone.hpp"

#include <cmath>
#include <vector>

namespace granpack::analysis {

/// Force statistics of one class of contacts (all backbone contacts, or those of 2- or
/// 3-coordinated backbone spheres). Forces in units of P a^2.
struct ContactClassForces {
    int n_contacts = 0;
    double mean_N = 0.0; ///< <N> over the class (N^(2), N^(3) for the 2-, 3-coordinated)
    double Z_5_3 = 0.0;  ///< <N^(5/3)> / <N>^(5/3) within the class
    double Z_2 = 0.0;    ///< <N^2> / <N>^2 within the class
    double X1 = 0.0;     ///< fraction of the class with N > <N>_all (the all-contact mean)
    double M1 = 0.0;     ///< mean |T|/N over the class with N > <N>_all (0 if none)
    double M2 = 0.0;     ///< mean |T|/N over the class with N <= <N>_all (0 if none)
    /// Fraction of the class at the Coulomb limit, |T| >= (1 - sliding_tolerance) mu N;
    /// 0 when mu = 0 or mu = infinity (no contact can slide).
    double sliding_fraction = 0.0;
};

/// Relative tolerance of the sliding test |T| >= (1 - tol) mu N.
inline constexpr double sliding_tolerance = 1e-6;

/// A contact at the Coulomb limit (sliding): |T| >= (1 - sliding_tolerance) mu N. Never for
/// mu = 0 (no tangential force) or mu = infinity (no sliding).
inline bool at_coulomb_limit(const ContactState& c, double mu) {
    return mu > 0.0 && std::isfinite(mu) && c.N > 0.0 &&
           c.T.norm() >= (1.0 - sliding_tolerance) * mu * c.N;
}

struct ForceOptions {
    int bins = 50;      ///< P(f) bins on [0, f_max)
    double f_max = 5.0; ///< upper end of the histogram, in units of <N>
};

struct ForceStatistics {
    ContactClassForces all;    ///< backbone contacts
    ContactClassForces two;    ///< contacts of backbone spheres with 2 backbone contacts
    ContactClassForces three;  ///< contacts of backbone spheres with 3 backbone contacts
    double bin_width = 0.0;    ///< in units of <N>
    std::vector<double> f;     ///< bin centres, f = N / <N>
    std::vector<double> P_f;   ///< probability density of f (integral over [0, f_max) <= 1)
    double beyond_f_max = 0.0; ///< fraction of contacts with f >= f_max
    /// z Phi <N> / (pi a^2) with z = z_all (all force-carrying contacts) and <N> their mean:
    /// equals the pressure when all branch vectors have length a and T is negligible.
    double pressure_z_phi_N = 0.0;
};

ForceStatistics force_statistics(const Packing& p, const Backbone& b, const ForceOptions& opt = {});

} // namespace granpack::analysis
