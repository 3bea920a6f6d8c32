#pragma once
// Shared test fixtures: the lattices several test files build (one copy of each, so a fix or
// a change of convention reaches every test). Header-only; each test links what it uses.
#include "contact/hertz_mindlin.hpp"
#include "contact/overlaps.hpp"
#include "geometry/lattice.hpp"
#include "geometry/packing.hpp"

#include <cmath>

namespace granpack::test {

/// fcc of n = 4 k^3 spheres of diameter 1 in a cubic cell, scaled so that the nearest-
/// neighbour distance is 1 - h: for h = 0 every neighbour just touches, for h > 0 each of the
/// 12 overlaps by h. No contacts listed, zero velocities, material defaults (mu = 0).
inline Packing fcc_unit(int k, double h = 0.0) {
    Packing p = fcc_lattice(k, 0.6, 0.0, 1);
    const double scale = (1.0 - h) / (p.cell.L.x() / k / std::sqrt(2.0));
    for (auto& ri : p.r)
        ri *= scale;
    p.cell.L *= scale;
    return p;
}

/// fcc_unit(k, h) with its overlaps as contacts (Hertz normal forces of h, no tangential
/// force): a frictionless packing whose every statistic is known in closed form.
inline Packing compressed_fcc(int k, double h) {
    Packing p = fcc_unit(k, h);
    p.material.mu = 0.0;
    contact::contacts_from_overlaps(p);
    return p;
}

/// hcp with nearest-neighbour distance 1 in an orthorhombic cell of nx x ny x nz cells of
/// size 1 x sqrt(3) x sqrt(8/3), 4 spheres each (A layer at z = 0, B layer at z = c/2).
inline Packing hcp_lattice(int nx, int ny, int nz) {
    Packing p;
    const double b = std::sqrt(3.0), c = std::sqrt(8.0 / 3.0);
    p.cell.L = Vec3(nx, ny * b, nz * c);
    const double basis[4][3] = {
        {0, 0, 0}, {0.5, 0.5, 0}, {0.5, 1.0 / 6.0, 0.5}, {0, 2.0 / 3.0, 0.5}};
    for (int x = 0; x < nx; ++x)
        for (int y = 0; y < ny; ++y)
            for (int z = 0; z < nz; ++z)
                for (const auto& e : basis)
                    p.r.push_back(Vec3(x + e[0], (y + e[1]) * b, (z + e[2]) * c));
    p.R.assign(p.r.size(), 0.5);
    return p;
}

/// The contact law's force on stored contact c when its branch vector becomes d_new and the
/// spheres turn by ti, tj over a unit time step, starting from the stored history (T, normal n,
/// force N): the finite-difference reference the stiffness tests compare K1 + K2 with.
inline contact::Force law_force(const contact::Law& law, const Packing& p, const ContactState& c,
                                const Vec3& branch, const Vec3& n, const Vec3& d_new,
                                const Vec3& ti, const Vec3& tj, bool friction) {
    contact::History hist{friction ? c.T : Vec3::Zero(), n, 1e-300, c.N};
    contact::PairState s{};
    s.d = d_new;
    s.vrel = d_new - branch;
    s.omega_i = ti;
    s.omega_j = tj;
    s.Ri = p.R[c.i];
    s.Rj = p.R[c.j];
    s.meff = 1.0;
    s.sqrt_Rstar = std::sqrt(contact::Law::reduced_radius(s.Ri, s.Rj));
    return contact::evaluate(law, s, 1.0, hist);
}

} // namespace granpack::test
