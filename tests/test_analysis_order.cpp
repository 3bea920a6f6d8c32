// Tests of analysis/ bond-orientational order (MODEL.md section 7): textbook Steinhardt values of
// perfect lattices, rotational invariance, crystalline spheres and clusters.
#include "analysis/bond_order.hpp"

#include "fixtures.hpp"
#include "geometry/lattice.hpp"
#include "geometry/pair_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace granpack;
using namespace granpack::analysis;

TEST(SphericalHarmonics, AdditionTheoremAndClosedForm) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g;
    for (int trial = 0; trial < 50; ++trial) {
        const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
        for (int l : {4, 6}) {
            std::complex<double> Y[13];
            spherical_harmonics(l, n, Y);
            double s = std::norm(Y[0]);
            for (int m = 1; m <= l; ++m)
                s += 2.0 * std::norm(Y[m]);
            // sum_m |Y_lm|^2 = (2l + 1) / (4 pi) whatever the direction.
            EXPECT_NEAR(s, (2.0 * l + 1.0) / (4.0 * M_PI), 1e-12);
            if (l == 6) {
                const double z = n.z(), z2 = z * z;
                const double y60 = std::sqrt(13.0 / M_PI) / 32.0 *
                                   (231 * z2 * z2 * z2 - 315 * z2 * z2 + 105 * z2 - 5);
                EXPECT_NEAR(Y[0].real(), y60, 1e-12);
                EXPECT_NEAR(Y[0].imag(), 0.0, 1e-15);
                // Y_66 = (1/64) sqrt(3003/pi) sin^6(theta) e^{6 i phi} (Condon-Shortley: +).
                const std::complex<double> sxy(n.x(), n.y());
                const auto y66 = std::sqrt(3003.0 / M_PI) / 64.0 * std::pow(sxy, 6);
                EXPECT_NEAR(std::abs(Y[6] - y66), 0.0, 1e-12);
            }
        }
    }
}

TEST(BondOrder, PerfectFcc) {
    const Packing p = test::fcc_unit(4);
    const BondOrder b = bond_order(p, 1.2);
    EXPECT_EQ(b.n_bonds, 6 * b.n);
    for (int i = 0; i < b.n; ++i) {
        ASSERT_NEAR(b.Q4[i], 0.190941, 1e-6);
        ASSERT_NEAR(b.Q6[i], 0.574524, 1e-6);
    }
    EXPECT_NEAR(b.Q4_local_mean, 0.190941, 1e-6);
    EXPECT_NEAR(b.Q6_local_mean, 0.574524, 1e-6);
    // All environments are the same orientation: global equals local.
    EXPECT_NEAR(b.Q6_global, 0.574524, 1e-6);
    EXPECT_NEAR(global_bond_order(p, 6, 1.2), 0.574524, 1e-6);
    EXPECT_DOUBLE_EQ(b.Z, 12.0);
    EXPECT_DOUBLE_EQ(b.x_cr, 1.0);
    EXPECT_DOUBLE_EQ(b.Z_cr, 12.0);
    EXPECT_EQ(b.n_crystalline_bonds, b.n_bonds);
    ASSERT_EQ(b.cluster_sizes.size(), 1u);
    EXPECT_DOUBLE_EQ(b.cluster_mass_average, b.n);
    ASSERT_GE(b.references.size(), 2u);
    EXPECT_EQ(b.references[0].name, "fcc");
    EXPECT_DOUBLE_EQ(b.reference_fractions[0], 1.0);
    EXPECT_DOUBLE_EQ(b.reference_fractions[1], 0.0);
}

TEST(BondOrder, PerfectHcp) {
    const Packing p = test::hcp_lattice(4, 3, 3);
    const BondOrder b = bond_order(p, 1.2);
    EXPECT_EQ(b.n_bonds, 6 * b.n);
    for (int i = 0; i < b.n; ++i) {
        ASSERT_NEAR(b.Q4[i], 0.097222, 1e-6);
        ASSERT_NEAR(b.Q6[i], 0.484762, 1e-6);
    }
    EXPECT_DOUBLE_EQ(b.x_cr, 1.0);
    EXPECT_DOUBLE_EQ(b.reference_fractions[0], 0.0); // not fcc
    EXPECT_DOUBLE_EQ(b.reference_fractions[1], 1.0); // hcp
}

TEST(BondOrder, PerfectSimpleCubic) {
    const Packing p = test::simple_cubic(5);
    const BondOrder b = bond_order(p, 1.2);
    EXPECT_EQ(b.n_bonds, 3 * b.n);
    for (int i = 0; i < b.n; ++i) {
        ASSERT_NEAR(b.Q4[i], 0.763763, 1e-6);
        ASSERT_NEAR(b.Q6[i], 0.353553, 1e-6);
    }
    EXPECT_NEAR(b.Q6_global, 0.353553, 1e-6);
    // 6 bonds per sphere: fewer than 7 crystalline bonds, so no crystalline sphere.
    EXPECT_EQ(b.n_crystalline, 0);
    EXPECT_DOUBLE_EQ(b.cluster_mass_average, 0.0);
}

TEST(BondOrder, RotatedCuboctahedronKeepsFccValues) {
    // One sphere with its 12 fcc neighbours turned by an arbitrary rotation, in a large cell.
    Packing p;
    p.cell.L = Vec3(20, 20, 20);
    const Eigen::Matrix3d rot =
        (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(1.9, Vec3::UnitZ()))
            .toRotationMatrix();
    const Vec3 c(10, 10, 10);
    p.r.push_back(c);
    for (int a = 0; a < 3; ++a)
        for (int sa : {-1, 1})
            for (int sb : {-1, 1}) {
                Vec3 d = Vec3::Zero();
                d[a] = sa;
                d[(a + 1) % 3] = sb;
                p.r.push_back(c + rot * (d / std::sqrt(2.0)));
            }
    p.R.assign(p.r.size(), 0.5);
    const BondOrder b = bond_order(p, 1.2);
    EXPECT_EQ(b.bonds[0], 12);
    EXPECT_NEAR(b.Q4[0], 0.190941, 1e-6);
    EXPECT_NEAR(b.Q6[0], 0.574524, 1e-6);
}

TEST(BondOrder, IdealGasIsDisordered) {
    const int n = 4000;
    const Packing p = test::ideal_gas(Vec3::Constant(std::cbrt(n * M_PI / 6.0 / 0.6)), n, 3);
    const BondOrder b = bond_order(p, 1.4);
    // Uncorrelated bonds: |q_6m| ~ 1/sqrt(4 pi N_b), so Q6 ~ sqrt(13/(13 N_b))... far below 0.05.
    EXPECT_LT(b.Q6_global, 0.05);
    EXPECT_LT(b.x_cr, 0.01);
    EXPECT_NEAR(global_bond_order(p, 6, 1.4), b.Q6_global, 1e-12);
    // Ideal gas: Z = rho (4/3) pi dc^3 within a few standard errors.
    const double Zexp = (n - 1) / p.cell.volume() * 4.0 / 3.0 * M_PI * std::pow(1.4, 3);
    EXPECT_NEAR(b.Z, Zexp, 5.0 * std::sqrt(2.0 * Zexp / n));
}

TEST(Pairs, CellListMatchesAllPairs) {
    const int n = 700;
    const Packing p = test::ideal_gas(Vec3(7.1, 8.3, 9.2), n, 11);
    const auto fast = pairs_within(p.cell, p.r, 1.5);
    std::size_t count = 0;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            count += p.cell.branch(p.r[i], p.r[j]).norm() < 1.5;
    EXPECT_EQ(fast.size(), count);
    for (const auto& pr : fast) {
        ASSERT_LT(pr.i, pr.j);
        ASSERT_NEAR((pr.d - p.cell.branch(p.r[pr.i], p.r[pr.j])).norm(), 0.0, 1e-12);
    }
    EXPECT_THROW(pairs_within(p.cell, p.r, 4.0), std::invalid_argument);
}
