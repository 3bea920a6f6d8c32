#pragma once
// Shared test fixtures: the packings several test files build by hand (lattices, pairs of
// spheres, ideal gases, a relaxed random packing), scratch files, and the contact law's
// finite-difference reference: one copy of each, so a fix or a change of convention reaches
// every test. Header-only (each test links what it uses). Packings prepared by the shipped
// recipes are in fixtures_prepared.hpp (granpack_protocol).
#include "contact/hertz_mindlin.hpp"
#include "contact/overlaps.hpp"
#include "geometry/lattice.hpp"
#include "geometry/packing.hpp"
#include "rigidity/framework.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

namespace granpack::test {

// ----------------------------------------------------------------------------------- lattices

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

/// compressed_fcc(3, 1e-4) made frictional (mu = 0.3) and set in motion: velocities and spins
/// drawn from a normal law of width 1e-3 with `rng` (sphere by sphere, velocity then spin).
inline Packing moving_frictional_fcc(std::mt19937_64& rng) {
    Packing p = compressed_fcc(3, 1e-4);
    p.material.mu = 0.3;
    std::normal_distribution<double> g(0.0, 1e-3);
    p.v.assign(p.size(), Vec3::Zero());
    p.omega.assign(p.size(), Vec3::Zero());
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.v[i] = Vec3(g(rng), g(rng), g(rng));
        p.omega[i] = Vec3(g(rng), g(rng), g(rng));
    }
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

/// Simple cubic lattice of k^3 spheres of diameter 1, spacing `spacing`, in a cubic cell of
/// k spacings: sphere (x, y, z) at (x + offset, y + offset, z + offset) spacing. Zero
/// velocities, no contacts listed, material defaults.
inline Packing simple_cubic(int k, double spacing = 1.0, double offset = 0.5) {
    Packing p;
    p.cell.L = Vec3::Constant(k * spacing);
    for (int x = 0; x < k; ++x)
        for (int y = 0; y < k; ++y)
            for (int z = 0; z < k; ++z)
                p.r.push_back((Vec3(x, y, z) + Vec3::Constant(offset)) * spacing);
    p.R.assign(p.r.size(), 0.5);
    p.v.assign(p.r.size(), Vec3::Zero());
    p.omega.assign(p.r.size(), Vec3::Zero());
    return p;
}

// ------------------------------------------------------------------------- two spheres, gases

/// Two spheres in a large cubic cell (L = 10 a), so that no image interferes; no spin.
inline Packing two_spheres(const Vec3& r1, const Vec3& v1, double R1, const Vec3& r2,
                           const Vec3& v2, double R2) {
    Packing p;
    p.cell.L = Vec3(10.0, 10.0, 10.0);
    p.r = {r1, r2};
    p.v = {v1, v2};
    p.R = {R1, R2};
    p.omega.assign(2, Vec3::Zero());
    return p;
}

/// Two equal spheres (R = 0.5) on the x axis of the L = 10 cell, `gap` apart (negative: an
/// overlap), approaching each other at v0, with the material kappa, mu, zeta.
inline Packing head_on_pair(double gap, double v0, double kappa, double mu, double zeta) {
    Packing p = two_spheres(Vec3(4.0, 5.0, 5.0), Vec3(0.5 * v0, 0, 0), 0.5,
                            Vec3(5.0 + gap, 5.0, 5.0), Vec3(-0.5 * v0, 0, 0), 0.5);
    p.material.kappa = kappa;
    p.material.mu = mu;
    p.material.zeta = zeta;
    return p;
}

/// n points uniform in the box [0, L) (independent of each other: an ideal gas), from
/// std::mt19937_64(seed).
inline std::vector<Vec3> uniform_points(const Vec3& L, int n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Vec3> r;
    for (int i = 0; i < n; ++i)
        r.push_back(Vec3(u(rng), u(rng), u(rng)).cwiseProduct(L));
    return r;
}

/// An ideal gas of n spheres of diameter 1 at uniform_points(L, n, seed) in the cell L
/// (overlaps allowed, no velocities, no contacts).
inline Packing ideal_gas(const Vec3& L, int n, std::uint64_t seed) {
    Packing p;
    p.cell.L = L;
    p.r = uniform_points(L, n, seed);
    p.R.assign(n, 0.5);
    return p;
}

/// A compressed random packing: random centres at solid fraction phi, overlaps relaxed by
/// gradient descent on the harmonic overlap energy (a jammed, disordered contact network),
/// radii uniform in [0.45, 0.55] a. With mu > 0, random tangential forces up to 0.2 N.
inline Packing relaxed_random_packing(int n, double phi, double mu, std::uint64_t seed) {
    Packing p;
    p.material.mu = mu;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < n; ++i)
        p.R.push_back(0.45 + 0.1 * u(rng));
    p.cell.L = Vec3::Constant(std::cbrt(p.solid_volume() / phi));
    for (int i = 0; i < n; ++i)
        p.r.push_back(Vec3(u(rng), u(rng), u(rng)).cwiseProduct(p.cell.L));
    p.v.assign(n, Vec3::Zero());
    p.omega.assign(n, Vec3::Zero());
    std::vector<Vec3> grad(n);
    // Steepest descent; the step stays below 2 / (largest Hessian eigenvalue ~ z) for stability.
    for (int it = 0; it < 20000; ++it) {
        std::fill(grad.begin(), grad.end(), Vec3::Zero());
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j) {
                const Vec3 d = p.cell.branch(p.r[i], p.r[j]);
                const double r = d.norm(), h = p.R[i] + p.R[j] - r;
                if (h <= 0.0) continue;
                grad[i] += h * d / r;
                grad[j] -= h * d / r;
            }
        double gmax = 0.0;
        for (int i = 0; i < n; ++i) {
            p.r[i] = p.cell.wrap(p.r[i] + 0.05 * grad[i]);
            gmax = std::max(gmax, grad[i].norm());
        }
        if (gmax < 1e-12) break; // balanced: a local minimum of the overlap energy
    }
    contact::contacts_from_overlaps(p);
    if (mu > 0.0) // some tangential forces, only used by the stiffness
        for (auto& c : p.contacts) {
            Vec3 t1, t2;
            rigidity::tangent_basis(rigidity::contact_geometry(p, c).n, t1, t2);
            c.T = 0.2 * c.N * (u(rng) * t1 + (u(rng) - 0.5) * t2);
        }
    return p;
}

// -------------------------------------------------------------------------------------- files

/// A folder of this test process under the system's temporary folder,
/// granpack_test_TAG_PID, created if missing.
inline std::filesystem::path scratch_dir(const std::string& tag) {
    const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                    ("granpack_test_" + tag + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
}

/// The bytes of the file at `path` ("" when it cannot be read).
inline std::string file_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

/// Write `text` to the file at `path` (replacing it).
inline void write_file(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

// ------------------------------------------------------------------------ contact law, by hand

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
