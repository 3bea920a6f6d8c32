// The static elastic tensor (rigidity::elastic_moduli) against the independent finite-strain MD
// check (protocol::check_moduli_md) on small equilibrated packings of the shipped recipes, and
// the findings it must reproduce: Voigt bounds the relaxed moduli, and the frictionless state A
// is far softer in shear than its affine estimate, far more than the frictional D.
#include "protocol/moduli_check.hpp"
#include "protocol/recipe.hpp"
#include "rigidity/moduli.hpp"

#include "fixtures_prepared.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace granpack {

namespace {

/// Tensor and MD agree within 2 % on every case (B, C11, the deviatoric modulus) and on the
/// whole stress increment, with every relaxation converged.
protocol::ModuliCheck expect_md_agrees(const Packing& p, const rigidity::Moduli& m,
                                       const char* state) {
    const protocol::ModuliCheck c = protocol::check_moduli_md(p, m);
    EXPECT_TRUE(c.all_converged) << state;
    EXPECT_EQ(c.cases.size(), 3u);
    for (const auto& k : c.cases) {
        EXPECT_LT(std::abs(k.modulus_rel_diff), 0.02) << state << " " << k.name;
        EXPECT_LT(k.rel_diff_K1K2, 0.02) << state << " " << k.name;
        EXPECT_EQ(k.opened, 0) << state << " " << k.name;
    }
    EXPECT_GT(c.cases.at(0).modulus_md, 0.0);
    return c;
}

} // namespace

TEST(ModuliCheck, FrictionlessAMatchesMdAndIsFarBelowVoigtInShear) {
    const Packing p = test::equilibrated("A", 108, 2);
    const rigidity::Moduli m = rigidity::elastic_moduli(p);
    ASSERT_TRUE(m.solved) << m.failure;
    ASSERT_TRUE(m.has_K2);
    EXPECT_FALSE(m.frictional);
    EXPECT_LT(m.K1.B, m.K1_affine.B);
    EXPECT_LT(m.K1.G, m.K1_affine.G);
    // Near the isostatic point the affine estimate fails badly for G, not for B.
    EXPECT_LT(m.K1.G / m.K1_affine.G, 0.15);
    EXPECT_GT(m.K1.B / m.K1_affine.B, 0.7);
    const protocol::ModuliCheck c = expect_md_agrees(p, m, "A");
    // The MD check distinguishes K1 + K2 from K1 here (the prestress term matters for the
    // soft shear modes): the deviatoric case agrees with K1 + K2 better than with K1.
    EXPECT_LT(c.cases.at(2).rel_diff_K1K2, c.cases.at(2).rel_diff_K1);
}

TEST(ModuliCheck, FrictionalDMatchesMdAndRelaxesLessInShear) {
    const Packing a = test::equilibrated("A", 108, 2);
    const Packing d = test::equilibrated("D", 108, 2);
    const rigidity::Moduli ma = rigidity::elastic_moduli(a), md = rigidity::elastic_moduli(d);
    ASSERT_TRUE(ma.solved && md.solved) << ma.failure << md.failure;
    EXPECT_TRUE(md.frictional);
    EXPECT_LT(md.K1.B, md.K1_affine.B);
    EXPECT_LT(md.K1.G, md.K1_affine.G);
    const double ra = ma.K1.G / ma.K1_affine.G, rd = md.K1.G / md.K1_affine.G;
    EXPECT_GT(rd, 3.0 * ra) << "G/G_Voigt: A " << ra << ", D " << rd;
    expect_md_agrees(d, md, "D");
}

} // namespace granpack
