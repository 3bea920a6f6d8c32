// Tests of geometry/: the periodic cell (wrap, nearest-image branch vectors against brute force
// over the 27 images, scaled <-> physical, volume), the one periodic pair search (equal to brute
// force, small-cell fallback, order) and the global Steinhardt order on lattices.
#include "fixtures.hpp"
#include "geometry/cell.hpp"
#include "geometry/pair_search.hpp"
#include "geometry/renumber.hpp"
#include "geometry/size_distribution.hpp"
#include "geometry/steinhardt.hpp"
#include "geometry/voronoi.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

using namespace granpack;

namespace {

Cell box(double x, double y, double z) {
    Cell c;
    c.L = Vec3(x, y, z);
    return c;
}

/// n random points in the cell (uniform in the scaled cube), some just at its faces.
std::vector<Vec3> random_points(const Cell& c, int n, std::uint64_t seed) {
    std::vector<Vec3> r = test::uniform_points(c.L, n, seed);
    r.push_back(Vec3::Zero());
    r.push_back(c.L * (1.0 - 1e-15));
    return r;
}

/// The shortest of the 27 image vectors r_j + n L - r_i.
Vec3 brute_branch(const Cell& c, const Vec3& ri, const Vec3& rj) {
    Vec3 best = rj - ri;
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z) {
                const Vec3 d = rj + Vec3(x, y, z).cwiseProduct(c.L) - ri;
                if (d.squaredNorm() < best.squaredNorm()) best = d;
            }
    return best;
}

/// Brute force: every pair i < j whose shortest image is closer than rc, sorted.
std::vector<std::pair<int, int>> brute_pairs(const Cell& c, const std::vector<Vec3>& r, double rc) {
    std::vector<std::pair<int, int>> out;
    for (int i = 0; i < static_cast<int>(r.size()); ++i)
        for (int j = i + 1; j < static_cast<int>(r.size()); ++j)
            if (brute_branch(c, c.wrap(r[i]), c.wrap(r[j])).norm() < rc) out.emplace_back(i, j);
    return out;
}

} // namespace

TEST(Cell, VolumeScaledPhysicalAndWrap) {
    const Cell c = box(2.0, 3.0, 5.0);
    EXPECT_DOUBLE_EQ(c.volume(), 30.0);
    const Vec3 r(1.0, -0.5, 12.5); // outside: one cell below in y, two above in z
    const Vec3 s = c.to_scaled(r);
    for (int a = 0; a < 3; ++a) {
        EXPECT_GE(s[a], 0.0);
        EXPECT_LT(s[a], 1.0);
    }
    EXPECT_NEAR(s.x(), 0.5, 1e-15);
    EXPECT_NEAR(s.y(), 2.5 / 3.0, 1e-15);
    EXPECT_NEAR(s.z(), 0.5, 1e-15);
    const Vec3 w = c.wrap(r);
    EXPECT_NEAR((w - Vec3(1.0, 2.5, 2.5)).norm(), 0.0, 1e-14);
    // scaled -> physical -> scaled is the identity inside the cell.
    const Vec3 inside(0.3, 2.9, 0.1);
    EXPECT_NEAR((c.to_scaled(inside).cwiseProduct(c.L) - inside).norm(), 0.0, 1e-15);
    // Wrapping is idempotent and moves a point by whole cell vectors only.
    EXPECT_EQ(c.wrap(w), w);
    const Vec3 shift = (r - w).cwiseQuotient(c.L);
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(shift[a], std::round(shift[a]), 1e-12);
    EXPECT_NEAR(c.strain_rate().norm(), 0.0, 0.0);
}

TEST(Cell, BranchIsTheShortestOfThe27Images) {
    const Cell c = box(3.0, 4.5, 6.0);
    const auto r = random_points(c, 200, 3);
    for (std::size_t i = 0; i + 1 < r.size(); ++i) {
        const Vec3 d = c.branch(r[i], r[i + 1]);
        const Vec3 ref = brute_branch(c, r[i], r[i + 1]);
        EXPECT_NEAR((d - ref).norm(), 0.0, 1e-12) << i;
        // Antisymmetric, and each component within half a cell edge.
        EXPECT_NEAR((c.branch(r[i + 1], r[i]) + d).norm(), 0.0, 1e-12);
        for (int a = 0; a < 3; ++a)
            EXPECT_LE(std::abs(d[a]), 0.5 * c.L[a] * (1.0 + 1e-15));
        // minimum_image_scaled of the scaled difference is the same vector.
        EXPECT_NEAR((c.minimum_image_scaled(c.to_scaled(r[i + 1]) - c.to_scaled(r[i])) - d).norm(),
                    0.0, 1e-12);
    }
}

TEST(PairSearch, EqualsBruteForceSortedAndCellListed) {
    // 5.2 / 1.3 = 4 bins per side in x: the cell list, not the fallback.
    const Cell c = box(5.2, 6.1, 7.3);
    const auto r = random_points(c, 400, 11);
    const double rc = 1.3;
    const auto want = brute_pairs(c, r, rc);
    ASSERT_GT(want.size(), 100u);
    const auto got = pairs_within(c, r, rc);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t k = 0; k < got.size(); ++k) {
        EXPECT_EQ(got[k].i, want[k].first);
        EXPECT_EQ(got[k].j, want[k].second);
        const Vec3 ref = brute_branch(c, c.wrap(r[got[k].i]), c.wrap(r[got[k].j]));
        EXPECT_NEAR((got[k].d - ref).norm(), 0.0, 1e-12);
        EXPECT_EQ(got[k].r, std::sqrt(got[k].d.squaredNorm()));
    }
    // The callback form visits the same pairs once each, i < j, in an order of its own, with
    // the same bits of d.
    std::vector<Pair> seen;
    for_each_pair_within(c, r, rc, [&](int i, int j, const Vec3& d) {
        EXPECT_LT(i, j);
        seen.push_back(Pair{i, j, d, 0.0});
    });
    ASSERT_EQ(seen.size(), got.size());
    const bool already_sorted =
        std::is_sorted(seen.begin(), seen.end(), [](const Pair& a, const Pair& b) {
            return std::tie(a.i, a.j) < std::tie(b.i, b.j);
        });
    EXPECT_FALSE(already_sorted); // bins order: pairs_within must sort for sums over pairs
    std::sort(seen.begin(), seen.end(),
              [](const Pair& a, const Pair& b) { return std::tie(a.i, a.j) < std::tie(b.i, b.j); });
    for (std::size_t k = 0; k < got.size(); ++k) {
        EXPECT_EQ(seen[k].i, got[k].i);
        EXPECT_EQ(seen[k].j, got[k].j);
        EXPECT_EQ(seen[k].d, got[k].d);
    }
}

TEST(PairSearch, RowsOnAnyThreadCountGiveTheSameList) {
    // 6 x 7 x 8 bins at rc = 1.2: the cell list, rows walked by 1, 2 and 3 threads. The list
    // is the brute-force one, sorted by (i, j), and the same bits of d and r every time.
    const Cell c = box(7.3, 8.5, 9.7);
    const auto r = random_points(c, 3000, 23);
    const double rc = 1.2;
    const int before = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto one = pairs_within(c, r, rc);
    const auto want = brute_pairs(c, r, rc);
    ASSERT_EQ(one.size(), want.size());
    for (std::size_t k = 0; k < one.size(); ++k)
        ASSERT_EQ(std::make_pair(one[k].i, one[k].j), want[k]) << k;
    for (int t : {2, 3}) {
        omp_set_num_threads(t);
        const auto got = pairs_within(c, r, rc);
        ASSERT_EQ(got.size(), one.size()) << t;
        for (std::size_t k = 0; k < got.size(); ++k) {
            ASSERT_EQ(got[k].i, one[k].i);
            ASSERT_EQ(got[k].j, one[k].j);
            ASSERT_EQ(got[k].d, one[k].d);
            ASSERT_EQ(got[k].r, one[k].r);
        }
    }
    omp_set_num_threads(before);
    // A row visits each j > i within rc once, with the bits of for_each_pair_within.
    const PairRows rows(c, r, rc);
    std::size_t seen = 0;
    for_each_pair_within(c, r, rc, [&](int i, int j, const Vec3& d) {
        bool found = false;
        rows.row(i, [&](int jj, const Vec3& dd) {
            if (jj == j) {
                EXPECT_EQ(dd, d);
                found = true;
            }
        });
        EXPECT_TRUE(found) << i << " " << j;
        ++seen;
    });
    EXPECT_EQ(seen, one.size());
}

TEST(PairSearch, SmallCellFallsBackToAllPairsAtTheNearestImage) {
    // 2.5 / 1.0 = 2 bins per side: the 27 neighbouring bins would repeat. All pairs, each once,
    // in the order i ascending then j, at the nearest image.
    const Cell c = box(2.5, 2.5, 2.5);
    const auto r = random_points(c, 30, 5);
    const auto want = brute_pairs(c, r, 1.0);
    std::vector<std::pair<int, int>> got;
    for_each_pair_within(c, r, 1.0, [&](int i, int j, const Vec3& d) {
        got.emplace_back(i, j);
        EXPECT_NEAR((d - brute_branch(c, c.wrap(r[i]), c.wrap(r[j]))).norm(), 0.0, 1e-12);
    });
    EXPECT_EQ(got, want); // same pairs, and already in (i, j) order
    // A cut-off beyond half the cell: one call per pair (its nearest image), never more.
    int calls = 0;
    for_each_pair_within(c, r, 10.0, [&](int, int, const Vec3&) { ++calls; });
    EXPECT_EQ(calls, static_cast<int>(r.size() * (r.size() - 1) / 2));
    // The sorted form refuses it: a pair would be within rc at several images.
    EXPECT_THROW(pairs_within(c, r, 1.25), std::invalid_argument);
    EXPECT_THROW(pairs_within(c, r, 0.0), std::invalid_argument);
    EXPECT_NO_THROW(pairs_within(c, r, 1.2));
}

TEST(Steinhardt, GlobalOrderOfLatticesAndTheOneRoutine) {
    const Packing fcc = test::fcc_unit(4);
    EXPECT_NEAR(global_bond_order(fcc, 6, 1.2), 0.574524, 1e-6);
    EXPECT_NEAR(global_bond_order(fcc, 4, 1.2), 0.190941, 1e-6);
    // From a pair list or from positions: the same bits.
    const auto bonds = pairs_within(fcc, 1.2);
    EXPECT_EQ(bonds.size(), 6u * fcc.size());
    EXPECT_EQ(global_bond_order(bonds, 6), global_bond_order(fcc.cell, fcc.r, 6, 1.2));
    EXPECT_EQ(global_bond_order(std::vector<Pair>{}, 6), 0.0);
    EXPECT_THROW(global_bond_order(bonds, 5), std::invalid_argument);
    // One bond: Q_l of a single direction is 1 for every even l.
    const std::vector<Pair> one{{0, 1, Vec3(0.3, -0.4, 1.2), Vec3(0.3, -0.4, 1.2).norm()}};
    for (int l = 0; l <= 12; l += 2)
        EXPECT_NEAR(global_bond_order(one, l), 1.0, 1e-12) << l;
}

// Size distributions (MODEL.md section 1): the unit is the number-mean diameter, so every
// kind draws diameters of mean 1 exactly; the moments follow the kind; the seed reproduces.
TEST(SizeDistribution, MeanOneAndTheMomentsOfEachKind) {
    auto mean_sd = [](const std::vector<double>& x) {
        double m = 0.0, s = 0.0;
        for (double v : x)
            m += v;
        m /= double(x.size());
        for (double v : x)
            s += (v - m) * (v - m);
        return std::pair{m, std::sqrt(s / double(x.size()))};
    };
    SizeDistribution d;
    EXPECT_EQ(draw_diameters(d, 7, 1), std::vector<double>(7, 1.0));
    d.kind = "bidisperse";
    d.ratio = 1.4;
    d.fraction = 0.5;
    const auto b = draw_diameters(d, 1000, 1);
    EXPECT_NEAR(mean_sd(b).first, 1.0, 1e-13); // the round-off of summing 1000 values
    EXPECT_EQ(std::count(b.begin(), b.end(), b.front()), 500);
    EXPECT_NEAR(b.front(), 1.0 / 1.2, 1e-13);
    EXPECT_NEAR(b.back() / b.front(), 1.4, 1e-14);
    for (const char* kind : {"uniform", "gaussian", "lognormal"}) {
        d.kind = kind;
        d.width = 0.2;
        const auto x = draw_diameters(d, 40000, 5);
        const auto [m, s] = mean_sd(x);
        EXPECT_NEAR(m, 1.0, 1e-14) << kind;
        // Standard error of s/m at n = 4e4 is ~ 0.2/sqrt(2 n) = 7e-4; Gaussian truncation at
        // 3 sigma lowers s by 1.4 %.
        EXPECT_NEAR(s, kind == std::string("gaussian") ? 0.2 * 0.9866 : 0.2, 4e-3) << kind;
        EXPECT_EQ(draw_diameters(d, 100, 9), draw_diameters(d, 100, 9)) << kind;
        EXPECT_NE(draw_diameters(d, 100, 9), draw_diameters(d, 100, 10)) << kind;
    }
    d.kind = "file";
    d.diameters = {2.0, 4.0};
    EXPECT_EQ(draw_diameters(d, 2, 1), (std::vector<double>{2.0 / 3.0, 4.0 / 3.0}));
    const auto f = draw_diameters(d, 1000, 1);
    EXPECT_NEAR(mean_sd(f).first, 1.0, 1e-14);
    EXPECT_NEAR(*std::max_element(f.begin(), f.end()) / *std::min_element(f.begin(), f.end()), 2.0,
                1e-14);
}

TEST(SizeDistribution, ProblemsNameTheField) {
    SizeDistribution d;
    d.kind = "bimodal";
    EXPECT_EQ(size_distribution_problem(d).rfind("kind: 'bimodal' is not one of", 0), 0u);
    d.kind = "uniform";
    d.width = 0.6;
    EXPECT_EQ(size_distribution_problem(d), "width: 0.6 is outside [0, 0.5] for uniform");
    d.kind = "bidisperse";
    d.ratio = 0.5;
    EXPECT_EQ(size_distribution_problem(d), "ratio: 0.5 is outside [1, 10]");
    d.kind = "file";
    EXPECT_EQ(size_distribution_problem(d), "diameters: the file lists no diameter");
    EXPECT_THROW(draw_diameters(d, 3, 1), std::invalid_argument);
}

TEST(SizeDistribution, RandomGasHasNoOverlapAndThePhi) {
    SizeDistribution d;
    d.kind = "lognormal";
    d.width = 0.3;
    const auto x = draw_diameters(d, 777, 2);
    const Packing p = random_gas(x, 0.25, 1.0, 2);
    EXPECT_NEAR(p.phi(), 0.25, 1e-12);
    ASSERT_EQ(p.size(), 777u);
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_DOUBLE_EQ(2.0 * p.R[i], x[i]);
        for (std::size_t j = i + 1; j < p.size(); ++j)
            EXPECT_GE(p.cell.branch(p.r[i], p.r[j]).norm(), p.R[i] + p.R[j]) << i << " " << j;
    }
    // Random sequential addition of equal spheres stops near 0.38: 0.6 is refused.
    EXPECT_THROW(random_gas(std::vector<double>(200, 1.0), 0.6, 1.0, 1), std::invalid_argument);
}

TEST(Voronoi, LatticesAndThePoissonMeanCoordination) {
    // fcc: the Voronoi cell is the rhombic dodecahedron, 12 faces; bcc: the truncated
    // octahedron, 8 + 6 faces. Equal radii: the radical tessellation is the ordinary one.
    const Packing fcc = test::fcc_unit(4);
    const auto f = radical_voronoi_pairs(fcc.cell, fcc.r, fcc.R);
    EXPECT_EQ(f.size(), 6u * fcc.size());
    EXPECT_NEAR(global_bond_order(f, 6), 0.574524, 1e-6);
    const auto near = pairs_within(fcc, 1.2); // the same bonds as the first shell, same bits
    ASSERT_EQ(near.size(), f.size());
    for (std::size_t k = 0; k < f.size(); ++k) {
        EXPECT_EQ(f[k].i, near[k].i);
        EXPECT_EQ(f[k].j, near[k].j);
        EXPECT_EQ(f[k].d, near[k].d);
    }
    const int k = 5;
    const Cell c = box(k, k, k);
    std::vector<Vec3> bcc;
    for (int x = 0; x < k; ++x)
        for (int y = 0; y < k; ++y)
            for (int z = 0; z < k; ++z) {
                bcc.emplace_back(x + 0.01, y + 0.01, z + 0.01);
                bcc.emplace_back(x + 0.51, y + 0.51, z + 0.51);
            }
    EXPECT_EQ(radical_voronoi_pairs(c, bcc, std::vector<double>(bcc.size(), 0.4)).size(),
              7u * bcc.size());
    // Poisson points: the mean number of faces of a Voronoi cell is 2 + 48 pi^2 / 35 = 15.535
    // (Meijering 1953); 4000 points give it within ~0.05 (the cell-to-cell spread is ~3.3).
    const Cell big = box(16.0, 17.0, 15.0);
    const auto pts = random_points(big, 4000, 41);
    const auto v = radical_voronoi_pairs(big, pts, std::vector<double>(pts.size(), 0.1));
    EXPECT_NEAR(2.0 * v.size() / pts.size(), 2.0 + 48.0 * M_PI * M_PI / 35.0, 0.1);
    // Radii move the faces: a tiny sphere between two large ones loses its faces to them
    // (the power distance |x - r_i|^2 - R_i^2), so a 50:50 mixture of very unequal radii has
    // fewer neighbours per small sphere than per large one.
    std::vector<double> R(pts.size());
    for (std::size_t i = 0; i < R.size(); ++i)
        R[i] = i % 2 ? 0.6 : 0.2;
    const auto w = radical_voronoi_pairs(big, pts, R);
    std::vector<int> deg(pts.size(), 0);
    for (const auto& pr : w) {
        EXPECT_LT(pr.i, pr.j);
        ++deg[pr.i];
        ++deg[pr.j];
    }
    double small = 0.0, large = 0.0;
    for (std::size_t i = 0; i < deg.size(); ++i)
        (i % 2 ? large : small) += deg[i];
    EXPECT_LT(small, 0.8 * large);
    EXPECT_THROW(radical_voronoi_pairs(big, pts, std::vector<double>(3, 0.1)),
                 std::invalid_argument);
}

// ------------------------------------------------------------------------------ renumbering

namespace {

/// 40 spheres of distinct radii at random places, with velocities, spins and contacts (i < j)
/// carrying tangential forces and normals: every field a renumbering must carry along.
Packing labelled_packing() {
    std::mt19937_64 rng(77);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Packing p;
    p.cell.L = Vec3(6.0, 5.0, 7.0);
    for (int i = 0; i < 40; ++i) {
        p.r.push_back(Vec3(u(rng), u(rng), u(rng)).cwiseProduct(p.cell.L));
        p.v.push_back(Vec3(u(rng), u(rng), u(rng)));
        p.omega.push_back(Vec3(u(rng), u(rng), u(rng)));
        p.R.push_back(0.3 + 0.2 * u(rng));
    }
    for (int i = 0; i < 40; ++i)
        for (int j = i + 1; j < 40; j += 7) {
            ContactState c;
            c.i = i;
            c.j = j;
            c.T = Vec3(u(rng), u(rng), u(rng));
            c.n = Vec3(u(rng), u(rng), u(rng)).normalized();
            c.N = u(rng);
            c.h = 1e-3 * u(rng);
            p.contacts.push_back(c);
        }
    return p;
}

} // namespace

TEST(Renumber, SpatialOrderIsBinsOfADiameterZSlowestStableWithin) {
    // Cell 4 x 4 x 4, diameters 1: bins of side 1. Expected: bin (z, y, x) ascending, and the
    // spheres of one bin in their old order; a stored position outside [0, L) counts wrapped.
    Packing p;
    p.cell.L = Vec3(4.0, 4.0, 4.0);
    p.r = {Vec3(3.5, 0.5, 0.5), Vec3(0.5, 0.5, 3.5), Vec3(0.5, 3.5, 0.5),
           Vec3(0.5, 0.5, 0.5), Vec3(0.2, 0.2, 0.2), Vec3(-0.5, 0.5, 0.5)};
    p.R.assign(p.r.size(), 0.5);
    EXPECT_EQ(spatial_order(p), (std::vector<int>{3, 4, 0, 5, 2, 1}));
    // The first half of a larger random packing's order lies below the second half in z (to
    // a bin), which is what gives two threads two slabs.
    Packing q = labelled_packing();
    const std::vector<int> o = spatial_order(q);
    const double bin = q.cell.L.z() / std::floor(q.cell.L.z() / (2.0 * q.max_radius()));
    double top_of_first = 0.0, bottom_of_second = q.cell.L.z();
    for (std::size_t k = 0; k < o.size(); ++k) {
        if (k < o.size() / 2)
            top_of_first = std::max(top_of_first, q.r[o[k]].z());
        else
            bottom_of_second = std::min(bottom_of_second, q.r[o[k]].z());
    }
    EXPECT_LT(top_of_first, bottom_of_second + bin);
}

TEST(Renumber, EverythingFollowsItsSphereAndContactsTurnToIBelowJ) {
    const Packing p = labelled_packing();
    std::vector<int> order(p.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), std::mt19937_64(5));
    Packing q = p;
    renumber(q, order);
    std::vector<int> inv(p.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
        inv[order[k]] = static_cast<int>(k);
        EXPECT_EQ(q.r[k], p.r[order[k]]);
        EXPECT_EQ(q.v[k], p.v[order[k]]);
        EXPECT_EQ(q.omega[k], p.omega[order[k]]);
        EXPECT_EQ(q.R[k], p.R[order[k]]);
        EXPECT_EQ(q.id[k], order[k] + 1);
    }
    ASSERT_EQ(q.contacts.size(), p.contacts.size());
    for (std::size_t k = 1; k < q.contacts.size(); ++k)
        EXPECT_LT(std::make_pair(q.contacts[k - 1].i, q.contacts[k - 1].j),
                  std::make_pair(q.contacts[k].i, q.contacts[k].j));
    int turned = 0;
    for (const ContactState& c : p.contacts) {
        const int a = inv[c.i], b = inv[c.j];
        const auto it = std::find_if(q.contacts.begin(), q.contacts.end(), [&](const auto& d) {
            return d.i == std::min(a, b) && d.j == std::max(a, b);
        });
        ASSERT_NE(it, q.contacts.end());
        // The force of the new i on the new j: T and the normal reverse with the pair.
        const double s = a < b ? 1.0 : -1.0;
        turned += a > b;
        EXPECT_EQ(it->T, s * c.T);
        EXPECT_EQ(it->n, s * c.n);
        EXPECT_EQ(it->N, c.N);
        EXPECT_EQ(it->h, c.h);
    }
    EXPECT_GT(turned, 0) << "the shuffle should turn some pairs";
    // Back in id order: the original packing, bit for bit.
    std::vector<int> back(q.size());
    std::iota(back.begin(), back.end(), 0);
    std::sort(back.begin(), back.end(), [&](int x, int y) { return q.id[x] < q.id[y]; });
    renumber(q, back);
    EXPECT_EQ(q.r, p.r);
    EXPECT_EQ(q.omega, p.omega);
    ASSERT_EQ(q.contacts.size(), p.contacts.size());
    for (std::size_t k = 0; k < p.contacts.size(); ++k) {
        EXPECT_EQ(q.contacts[k].i, p.contacts[k].i);
        EXPECT_EQ(q.contacts[k].j, p.contacts[k].j);
        EXPECT_EQ(q.contacts[k].T, p.contacts[k].T);
        EXPECT_EQ(q.contacts[k].n, p.contacts[k].n);
    }
    EXPECT_EQ(sphere_ids(q), sphere_ids(p)); // 1..n again (p.id is empty)
}

TEST(Renumber, RefusesAnOrderThatIsNotAPermutation) {
    Packing p = labelled_packing();
    std::vector<int> order(p.size());
    std::iota(order.begin(), order.end(), 0);
    std::vector<int> twice = order;
    twice[3] = 4;
    std::vector<int> out_of_range = order;
    out_of_range[0] = static_cast<int>(p.size());
    std::vector<int> short_one(order.begin(), order.end() - 1);
    for (const auto& bad : {twice, out_of_range, short_one}) {
        Packing q = p;
        EXPECT_THROW(renumber(q, bad), std::invalid_argument);
    }
}
