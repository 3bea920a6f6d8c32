// Tests of analysis/ pair structure (MODEL.md section 7): g(r) of an ideal gas, z(h) of a lattice
// with a known gap, and the power-law fit of z(h).
#include "analysis/bond_order.hpp"
#include "analysis/structure.hpp"

#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace granpack;
using namespace granpack::analysis;

TEST(PairCorrelation, IdealGasIsOneWithinStatisticalError) {
    const int n = 3000;
    const Packing p = test::ideal_gas(Vec3(13.0, 14.0, 15.0), n, 5);
    const PairCorrelation g = pair_correlation(p, 5.0, 0.05);
    ASSERT_EQ(g.g.size(), 100u);
    // Each bin count is binomial with mean E_k: chi^2 over the bins must look like chi^2_100.
    double chi2 = 0.0;
    long total = 0;
    double expected_total = 0.0;
    for (std::size_t k = 0; k < g.g.size(); ++k) {
        const double r0 = k * g.dr, r1 = r0 + g.dr;
        const double expected = 0.5 * n * (n - 1.0) * 4.0 / 3.0 * M_PI *
                                (r1 * r1 * r1 - r0 * r0 * r0) / p.cell.volume();
        if (k > 0) {
            EXPECT_NEAR(g.g[k], g.pairs[k] / expected, 1e-12);
        }
        chi2 += std::pow(g.pairs[k] - expected, 2) / expected;
        total += g.pairs[k];
        expected_total += expected;
    }
    EXPECT_LT(chi2, 100.0 + 5.0 * std::sqrt(200.0));
    EXPECT_GT(chi2, 100.0 - 5.0 * std::sqrt(200.0));
    EXPECT_NEAR(total / expected_total, 1.0, 5.0 / std::sqrt(expected_total));
    // The outer bins hold ~10^4 pairs each: g within 5 standard errors of 1.
    EXPECT_NEAR(g.g.back(), 1.0, 5.0 / std::sqrt(static_cast<double>(g.pairs.back())));
}

TEST(GapCoordination, SimpleCubicWithKnownGap) {
    // Simple cubic, spacing 1 + g0, diameter 1: six neighbours at gap g0, the next twelve at
    // sqrt(2)(1 + g0) - 1 > 0.4.
    const double g0 = 3e-3;
    const Packing p = test::simple_cubic(5, 1 + g0, 0.0);
    const GapCoordination zh = gap_coordination(p, 1e-5, 0.5, 10);
    ASSERT_EQ(zh.h.size(), 48u); // 4.7 decades, 10 per decade, both ends
    EXPECT_NEAR(zh.h.front(), 1e-5, 1e-18);
    EXPECT_NEAR(zh.h.back(), 0.5, 1e-14);
    for (std::size_t i = 0; i < zh.h.size(); ++i) {
        const double expect = zh.h[i] <= g0 * (1 + 1e-9) ? 0.0 : (zh.h[i] > 0.4143 ? 18.0 : 6.0);
        if (std::abs(zh.h[i] - g0) < 1e-9 || std::abs(zh.h[i] - 0.4142) < 2e-3) continue;
        EXPECT_DOUBLE_EQ(zh.z[i], expect) << "h = " << zh.h[i];
    }
    // Treatment III with half the spheres removed: only pairs among the others count.
    std::vector<char> keep(p.size(), 0);
    keep[0] = keep[1] = 1; // neighbours along z
    const GapCoordination z3 = gap_coordination(p, 1e-5, 0.5, 10, keep);
    EXPECT_EQ(z3.n, 2);
    EXPECT_DOUBLE_EQ(z3.z[30], 1.0); // h = 1e-2: the one pair, 2 * 1 / 2
}

TEST(PowerLawFit, RecoversExactLawAndReportsRange) {
    GapCoordination zh;
    for (int k = 0; k <= 47; ++k) {
        const double h = 1e-5 * std::pow(10.0, k / 10.0);
        zh.h.push_back(h);
        zh.z.push_back(4.3 + 7.5 * std::pow(h, 0.47));
    }
    const PowerLawFit f = fit_power_law(zh, 1e-4, 0.05);
    EXPECT_TRUE(f.converged);
    EXPECT_NEAR(f.B, 4.3, 1e-7);
    EXPECT_NEAR(f.A, 7.5, 1e-6);
    EXPECT_NEAR(f.beta, 0.47, 1e-7);
    EXPECT_NEAR(f.h_lo, 1e-4, 1e-12);
    EXPECT_LE(f.h_hi, 0.05);
    EXPECT_GT(f.h_hi, 0.039);
    EXPECT_EQ(f.points, 27); // h = 1e-4 ... 10^-1.4, ten per decade
    EXPECT_LT(f.rms_residual, 1e-8);
    EXPECT_GT(f.r_squared, 1.0 - 1e-12);
    // Noise of known size shows up in the quality figures.
    std::mt19937_64 rng(2);
    std::normal_distribution<double> noise(0.0, 0.01);
    for (double& z : zh.z)
        z += noise(rng);
    const PowerLawFit g = fit_power_law(zh, 1e-4, 0.05);
    EXPECT_NEAR(g.rms_residual, 0.01, 0.005);
    EXPECT_NEAR(g.beta, 0.47, 0.05);
}

// A known bidisperse configuration: the CsCl structure of k^3 cubic cells of edge b = 1.2,
// large spheres (d = 1.4/1.2) at the corners and small ones (d = 1/1.2) at the centres, the
// number-mean diameter 1. Phi = (pi/6)(d_L^3 + d_S^3)/b^3; g(r) (r in units of the mean
// diameter) has 8 k^3 pairs at b sqrt(3)/2 (small-large) and 6 k^3 at b (3 large-large, 3
// small-small); bonds at dc = 1.1 times the pair's mean diameter are the small-large ones and
// the large-large ones (b / d_L = 1.029), not the small-small ones (b / d_S = 1.44).
TEST(PairCorrelation, BidisperseCsClByHand) {
    const int k = 6;
    const double b = 1.2, dS = 1.0 / 1.2, dL = 1.4 / 1.2;
    Packing p;
    p.cell.L = Vec3::Constant(k * b);
    for (int x = 0; x < k; ++x)
        for (int y = 0; y < k; ++y)
            for (int z = 0; z < k; ++z) {
                p.r.push_back(Vec3(x, y, z) * b);
                p.R.push_back(0.5 * dL);
                p.r.push_back((Vec3(x, y, z) + Vec3::Constant(0.5)) * b);
                p.R.push_back(0.5 * dS);
            }
    const double n = 2.0 * k * k * k;
    EXPECT_NEAR(p.phi(), M_PI / 6.0 * (dL * dL * dL + dS * dS * dS) / (b * b * b), 1e-14);
    const PairCorrelation g = pair_correlation(p, 1.5, 0.013);
    const auto bin = [&](double r) { return static_cast<std::size_t>(r / g.dr); };
    EXPECT_EQ(g.pairs[bin(b * std::sqrt(3.0) / 2.0)], 8 * k * k * k);
    EXPECT_EQ(g.pairs[bin(b)], 6 * k * k * k);
    long total = 0;
    for (long c : g.pairs)
        total += c;
    EXPECT_EQ(total, 14 * k * k * k); // nothing else closer than 1.5 (next: b sqrt(2) = 1.70)
    const std::size_t kb = bin(b);
    const double shell = 4.0 / 3.0 * M_PI * (std::pow((kb + 1) * g.dr, 3) - std::pow(kb * g.dr, 3));
    EXPECT_NEAR(g.g[kb], 6.0 * k * k * k / (0.5 * n * (n - 1.0) * shell / p.cell.volume()), 1e-9);
    const BondOrder bo = bond_order(p, 1.1);
    EXPECT_EQ(bo.n_bonds, 11 * k * k * k);

    // Partials: species 0 small (R = dS/2), 1 large. Small-large pairs only at b sqrt(3)/2, the
    // 3 k^3 large-large and 3 k^3 small-small ones at b; each normalised by its own pair count.
    ASSERT_EQ(g.radii.size(), 2u);
    EXPECT_EQ(g.radii[0], 0.5 * dS);
    EXPECT_EQ(g.species_n, (std::vector<int>{k * k * k, k * k * k}));
    ASSERT_EQ(g.partials.size(), 3u);
    const auto& ss = g.partials[0];
    const auto& sl = g.partials[1];
    const auto& ll = g.partials[2];
    EXPECT_EQ(ss.a * 10 + ss.b, 0);
    EXPECT_EQ(sl.a * 10 + sl.b, 1);
    EXPECT_EQ(ll.a * 10 + ll.b, 11);
    const std::size_t kh = bin(b * std::sqrt(3.0) / 2.0);
    EXPECT_EQ(sl.pairs[kh], 8 * k * k * k);
    EXPECT_EQ(ss.pairs[kh] + ll.pairs[kh], 0);
    EXPECT_EQ(ss.pairs[kb], 3 * k * k * k);
    EXPECT_EQ(ll.pairs[kb], 3 * k * k * k);
    EXPECT_EQ(sl.pairs[kb], 0);
    const double m = k * k * k;
    const double norm = shell / p.cell.volume();
    EXPECT_NEAR(ll.g[kb], 3.0 * m / (0.5 * m * (m - 1.0) * norm), 1e-9);
    const double shell_h =
        4.0 / 3.0 * M_PI * (std::pow((kh + 1) * g.dr, 3) - std::pow(kh * g.dr, 3));
    EXPECT_NEAR(sl.g[kh], 8.0 * m / (m * m * shell_h / p.cell.volume()), 1e-9);
    // g(r) is the pair-count weighted mean of the partials.
    for (std::size_t q = 0; q < g.g.size(); ++q) {
        const double w = 0.5 * m * (m - 1.0) * (ss.g[q] + ll.g[q]) + m * m * sl.g[q];
        EXPECT_NEAR(g.g[q], w / (0.5 * n * (n - 1.0)), 1e-12) << q;
    }
    // One size: no partials.
    Packing mono = p;
    std::fill(mono.R.begin(), mono.R.end(), 0.4);
    EXPECT_TRUE(pair_correlation(mono, 1.5, 0.013).partials.empty());
}
