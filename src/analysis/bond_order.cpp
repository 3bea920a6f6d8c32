#include "analysis/bond_order.hpp"

#include "geometry/voronoi.hpp"

#include <algorithm>

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace granpack::analysis {

namespace {
using cplx = std::complex<double>;

int find_root(std::vector<int>& parent, int i) {
    while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
    return i;
}
} // namespace

std::vector<OrderReference> builtin_order_references(double dc) {
    std::vector<OrderReference> refs{{"fcc", 0.191, 0.574}, {"hcp", 0.097, 0.485}};
    // MODEL.md section 7: the most frequent disordered (Q4, Q6) for d_c = 1.1, 1.2, 1.3, 1.4.
    static const double dcs[4] = {1.1, 1.2, 1.3, 1.4};
    static const double dense[4][2] = {{0.23, 0.44}, {0.16, 0.45}, {0.13, 0.42}, {0.10, 0.38}};
    static const double p626[4][2] = {{0.25, 0.44}, {0.19, 0.44}, {0.15, 0.40}, {0.11, 0.36}};
    static const double p596[4][2] = {{0.30, 0.45}, {0.23, 0.44}, {0.16, 0.38}, {0.14, 0.35}};
    for (int k = 0; k < 4; ++k)
        if (std::abs(dc - dcs[k]) < 1e-9) {
            refs.push_back({"disordered_dense", dense[k][0], dense[k][1]});
            refs.push_back({"disordered_phi0.626", p626[k][0], p626[k][1]});
            refs.push_back({"disordered_phi0.596", p596[k][0], p596[k][1]});
        }
    return refs;
}

BondOrder bond_order(const Packing& p, const BondOrderOptions& opt) {
    BondOrder b;
    b.dc = opt.dc;
    b.n = static_cast<int>(p.size());
    // Unequal spheres: a bond is a centre distance below dc times the pair's mean diameter
    // R_i + R_j (equal spheres of diameter 1: below dc itself, the paper's rule).
    const bool equal = std::all_of(p.R.begin(), p.R.end(), [&](double x) { return x == 0.5; });
    std::vector<Pair> pairs;
    if (opt.voronoi) {
        b.dc = 0.0;
        pairs = radical_voronoi_pairs(p.cell, p.r, p.R);
    } else {
        pairs = pairs_within(p, equal ? opt.dc : 2.0 * p.max_radius() * opt.dc);
        if (!equal)
            std::erase_if(
                pairs, [&](const Pair& pr) { return !(pr.r < opt.dc * (p.R[pr.i] + p.R[pr.j])); });
    }
    b.n_bonds = static_cast<int>(pairs.size());
    const std::ptrdiff_t nbonds = static_cast<std::ptrdiff_t>(pairs.size());
    // Blocks of bonds: Y_4m and Y_6m of a block on the OpenMP threads, then added up in the
    // order of the (i, j)-sorted list on one thread, so that every sum is the same for any
    // thread count (l even: Y_lm(-n) = Y_lm(n), the bond counts the same for both ends).
    b.bonds.assign(b.n, 0);
    std::vector<std::array<cplx, 5>> q4(b.n, std::array<cplx, 5>{});
    std::vector<std::array<cplx, 7>> q6(b.n, std::array<cplx, 7>{});
    std::array<cplx, 5> g4{};
    std::array<cplx, 7> g6{};
    constexpr std::ptrdiff_t block = 1 << 14;
    std::vector<std::array<cplx, 5>> y4(static_cast<std::size_t>(std::min(block, nbonds)));
    std::vector<std::array<cplx, 7>> y6(y4.size());
    for (std::ptrdiff_t q0 = 0; q0 < nbonds; q0 += block) {
        const std::ptrdiff_t q1 = std::min(nbonds, q0 + block);
#pragma omp parallel for schedule(static)
        for (std::ptrdiff_t q = q0; q < q1; ++q) {
            const auto& pr = pairs[static_cast<std::size_t>(q)];
            const Vec3 u = pr.d / pr.r;
            spherical_harmonics(4, u, y4[static_cast<std::size_t>(q - q0)].data());
            spherical_harmonics(6, u, y6[static_cast<std::size_t>(q - q0)].data());
        }
        for (std::ptrdiff_t q = q0; q < q1; ++q) {
            const auto& pr = pairs[static_cast<std::size_t>(q)];
            const auto& a4 = y4[static_cast<std::size_t>(q - q0)];
            const auto& a6 = y6[static_cast<std::size_t>(q - q0)];
            for (int m = 0; m < 5; ++m) {
                q4[pr.i][m] += a4[m];
                q4[pr.j][m] += a4[m];
                g4[m] += a4[m];
            }
            for (int m = 0; m < 7; ++m) {
                q6[pr.i][m] += a6[m];
                q6[pr.j][m] += a6[m];
                g6[m] += a6[m];
            }
            ++b.bonds[pr.i];
            ++b.bonds[pr.j];
        }
    }
    b.Q4_global = global_order_from_sum(g4, pairs.size());
    b.Q6_global = global_order_from_sum(g6, pairs.size());
    b.Q4.assign(b.n, 0.0);
    b.Q6.assign(b.n, 0.0);
    b.qbar6.assign(b.n, std::array<cplx, 7>{});
    int with_bonds = 0;
    for (int i = 0; i < b.n; ++i) {
        if (b.bonds[i] == 0) continue;
        ++with_bonds;
        for (auto& c : q4[i])
            c /= static_cast<double>(b.bonds[i]);
        for (auto& c : q6[i])
            c /= static_cast<double>(b.bonds[i]);
        b.Q4[i] = steinhardt(q4[i]);
        b.Q6[i] = steinhardt(q6[i]);
        b.Q4_local_mean += b.Q4[i];
        b.Q6_local_mean += b.Q6[i];
        const double norm = std::sqrt(norm2_full(q6[i]));
        if (norm > 0.0)
            for (int m = 0; m < 7; ++m)
                b.qbar6[i][m] = q6[i][m] / norm;
    }
    if (with_bonds > 0) {
        b.Q4_local_mean /= with_bonds;
        b.Q6_local_mean /= with_bonds;
    }

    b.crystalline_bonds.assign(b.n, 0);
    std::vector<char> solid(pairs.size());
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t q = 0; q < nbonds; ++q) {
        const auto& pr = pairs[static_cast<std::size_t>(q)];
        solid[static_cast<std::size_t>(q)] =
            std::abs(dot_full(b.qbar6[pr.i], b.qbar6[pr.j])) >= opt.crystalline_product;
    }
    for (std::size_t q = 0; q < pairs.size(); ++q)
        if (solid[q]) {
            const auto& pr = pairs[q];
            ++b.n_crystalline_bonds;
            ++b.crystalline_bonds[pr.i];
            ++b.crystalline_bonds[pr.j];
        }
    b.crystalline.assign(b.n, 0);
    long bonds_of_crystalline = 0;
    for (int i = 0; i < b.n; ++i)
        if (b.crystalline_bonds[i] >= opt.crystalline_min_bonds) {
            b.crystalline[i] = 1;
            ++b.n_crystalline;
            b.Q6_crystalline_mean += b.Q6[i];
            bonds_of_crystalline += b.bonds[i];
        }
    if (b.n > 0) {
        b.x_cr = static_cast<double>(b.n_crystalline) / b.n;
        b.Z = 2.0 * b.n_bonds / b.n;
    }
    if (b.n_crystalline > 0) {
        b.Q6_crystalline_mean /= b.n_crystalline;
        b.Z_cr = static_cast<double>(bonds_of_crystalline) / b.n_crystalline;
    }

    // Crystalline clusters: connected components of crystalline spheres joined by bonds.
    std::vector<int> parent(b.n);
    std::iota(parent.begin(), parent.end(), 0);
    for (const auto& pr : pairs)
        if (b.crystalline[pr.i] && b.crystalline[pr.j])
            parent[find_root(parent, pr.i)] = find_root(parent, pr.j);
    b.cluster.assign(b.n, -1);
    std::vector<int> id_of_root(b.n, -1);
    for (int i = 0; i < b.n; ++i) {
        if (!b.crystalline[i]) continue;
        const int r = find_root(parent, i);
        if (id_of_root[r] < 0) {
            id_of_root[r] = static_cast<int>(b.cluster_sizes.size());
            b.cluster_sizes.push_back(0);
        }
        b.cluster[i] = id_of_root[r];
        ++b.cluster_sizes[id_of_root[r]];
    }
    double s1 = 0.0, s2 = 0.0;
    for (int s : b.cluster_sizes) {
        s1 += s;
        s2 += static_cast<double>(s) * s;
        b.largest_cluster = std::max(b.largest_cluster, s);
    }
    b.cluster_mass_average = s1 > 0.0 ? s2 / s1 : 0.0;

    if (opt.builtin_references) b.references = builtin_order_references(opt.voronoi ? 0.0 : opt.dc);
    b.references.insert(b.references.end(), opt.references.begin(), opt.references.end());
    for (const auto& ref : b.references) {
        int count = 0;
        for (int i = 0; i < b.n; ++i)
            if (b.bonds[i] > 0 && std::abs(b.Q4[i] - ref.Q4) <= opt.window &&
                std::abs(b.Q6[i] - ref.Q6) <= opt.window)
                ++count;
        b.reference_fractions.push_back(b.n > 0 ? static_cast<double>(count) / b.n : 0.0);
    }
    return b;
}

BondOrder bond_order(const Packing& p, double dc) {
    BondOrderOptions opt;
    opt.dc = dc;
    return bond_order(p, opt);
}

} // namespace granpack::analysis
