#include "md/equilibrium.hpp"

#include "contact/hertz_mindlin.hpp"

#include "contact/stress.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granpack::md {

const Criterion& EquilibriumReport::get(const std::string& name) const {
    for (const auto& c : criteria)
        if (c.name == name) return c;
    throw std::out_of_range("no equilibrium criterion named " + name);
}

double kinetic_energy_per_particle(const Packing& p) {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        e += 0.5 * p.mass(i) * p.v[i].squaredNorm() + 0.5 * p.inertia(i) * p.omega[i].squaredNorm();
    return p.size() ? e / static_cast<double>(p.size()) : 0.0;
}

EquilibriumReport check_equilibrium(const Packing& p, const EquilibriumThresholds& t) {
    const std::size_t n = p.size();
    std::vector<Vec3> F(n, Vec3::Zero()), M(n, Vec3::Zero());
    for (const auto& c : p.contacts) {
        const Vec3 f = c.N * c.n + c.T; // by i on j
        F[c.j] += f;
        F[c.i] -= f;
        const Vec3 nxT = c.n.cross(c.T);
        M[c.i] -= contact::lever_arm(p.R[c.i], c.h) * nxT;
        M[c.j] -= contact::lever_arm(p.R[c.j], c.h) * nxT;
    }
    double fmax = 0.0, mmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        fmax = std::max(fmax, F[i].norm());
        mmax = std::max(mmax, M[i].norm());
    }
    const contact::Stress s = contact::stress(p);
    double serr = 0.0;
    for (int a = 0; a < 3; ++a)
        serr = std::max(serr, std::abs(s.contact(a, a) - p.pressure_target) / p.pressure_target);
    EquilibriumReport r;
    r.criteria = {{"force", fmax, t.force},
                  {"moment", mmax, t.moment},
                  {"stress", serr, t.stress},
                  {"kinetic", kinetic_energy_per_particle(p), t.kinetic}};
    return r;
}

} // namespace granpack::md
