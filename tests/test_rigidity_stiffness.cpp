// Tests of rigidity/ stiffness: K1 = G^T K G and the geometric stiffness K2 against a
// finite-difference derivative of the contact law's forces; Cholesky stability verdicts.
#include "contact/hertz_mindlin.hpp"
#include "rigidity/networks.hpp"
#include "rigidity/rigidity.hpp"

#include "fixtures.hpp"
#include <Eigen/Dense>

#include <gtest/gtest.h>

#include <random>

namespace granpack::rigidity {

namespace {

/// Generalised contact forces (forces on u~, moments on dtheta, -sum F_a r_a on eps_a) after
/// the displacement q, evaluated by the contact law itself (contact::evaluate over one step
/// dt = 1 with "velocities" q): transport of T, Hertz at the new deflection, K_T du_T. The
/// Walton rescaling is kept out (previous deflection set below any new one) because it is a
/// one-sided change of the springs, not of geometry; Coulomb is kept out with mu = infinity.
Eigen::VectorXd law_forces(const Packing& p, const Framework& f, const Eigen::VectorXd& q) {
    contact::Law law = contact::Law::from(p.material);
    law.zeta = 0.0;
    law.mu = f.friction ? Material::infinite_mu() : 0.0;
    Eigen::VectorXd out = Eigen::VectorXd::Zero(f.columns);
    auto col = [&](int s, int off) { return f.first_column[s] < 0 ? -1 : f.first_column[s] + off; };
    auto get = [&](int c) { return c < 0 ? Vec3(Vec3::Zero()) : Vec3(q.segment<3>(c)); };
    Vec3 eps = f.strains ? Vec3(q.tail<3>()) : Vec3::Zero();
    for (int k = 0; k < f.n_contacts(); ++k) {
        const ContactState& c = p.contacts[f.contact_ids[k]];
        const ContactGeometry g = contact_geometry(p, c);
        const Vec3 ui = get(col(c.i, 0)), uj = get(col(c.j, 0));
        const Vec3 ti = f.friction ? get(col(c.i, 3)) : Vec3::Zero();
        const Vec3 tj = f.friction ? get(col(c.j, 3)) : Vec3::Zero();
        const Vec3 d_new = (Vec3::Ones() - eps).cwiseProduct(g.branch + uj - ui);
        const contact::Force F =
            test::law_force(law, p, c, g.branch, g.n, d_new, ti, tj, f.friction);
        for (int a = 0; a < 3; ++a) {
            if (col(c.i, 0) >= 0) out[col(c.i, a)] -= F.F[a];
            if (col(c.j, 0) >= 0) out[col(c.j, a)] += F.F[a];
            if (f.friction && col(c.i, 0) >= 0) out[col(c.i, 3 + a)] += F.torque_i[a];
            if (f.friction && col(c.j, 0) >= 0) out[col(c.j, 3 + a)] += F.torque_j[a];
            if (f.strains) out[f.strain_column(a)] -= F.F[a] * d_new[a];
        }
    }
    return out;
}

void check_against_law(const Packing& p, std::uint64_t seed) {
    const Framework f = whole_framework(p);
    const SparseMatrix G = rigidity_matrix(p, f);
    const SparseMatrix K1 = constitutive_stiffness(G, contact_stiffness(p, f));
    const SparseMatrix K2 = geometric_stiffness(p, f);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (int trial = 0; trial < 3; ++trial) {
        Eigen::VectorXd q(f.columns);
        for (int a = 0; a < f.columns; ++a)
            q[a] = gauss(rng);
        const double step = 1e-7;
        const Eigen::VectorXd fd =
            -(law_forces(p, f, step * q) - law_forces(p, f, -step * q)) / (2 * step);
        const Eigen::VectorXd k1q = K1 * q, k2q = K2 * q;
        // K2 is a small part of the stiffness (N/r against K_N: of order h), so compare what
        // is left after K1 with K2 itself: the test fails if K2 is wrong or left out.
        const double err = (fd - k1q - k2q).norm();
        EXPECT_LT(err, 1e-4 * k2q.norm()) << "K1+K2 against the law, mu " << p.material.mu;
        EXPECT_GT((fd - k1q).norm(), 0.5 * k2q.norm());
        EXPECT_GT(k2q.norm(), 1e-6 * k1q.norm());
    }
}

} // namespace

TEST(RigidityStiffness, GeometricStiffnessMatchesFiniteDifferenceFrictionless) {
    const Packing p = test::relaxed_random_packing(40, 0.70, 0.0, 5);
    check_against_law(p, 1);
    // Frictionless K2 is symmetric except where the strains meet the translations: there the
    // change of the lever r_ij in -sum F_a r_a leaves, per sphere s and axis a, the net contact
    // force on s (zero at equilibrium; this relaxed packing is not balanced for Hertz forces).
    const Framework f = whole_framework(p);
    const SparseMatrix K2 = geometric_stiffness(p, f);
    const Eigen::MatrixXd D(K2);
    const Eigen::MatrixXd asym = D - D.transpose();
    const int m = f.columns - 3;
    EXPECT_LT(asym.topLeftCorner(m, m).norm(), 1e-12 * D.norm());
    EXPECT_LT(asym.bottomRightCorner(3, 3).norm(), 1e-12 * D.norm());
    std::vector<Vec3> net(p.size(), Vec3::Zero());
    for (int k : f.contact_ids) {
        const ContactState& c = p.contacts[k];
        const Vec3 F = c.N * contact_geometry(p, c).n;
        net[c.j] += F;
        net[c.i] -= F;
    }
    double worst = 0.0, scale = 0.0;
    for (std::size_t s = 0; s < p.size(); ++s)
        for (int a = 0; a < 3; ++a) {
            const int col = f.first_column[s] + a;
            worst = std::max(worst, std::abs(asym(f.strain_column(a), col) - net[s][a]));
            scale = std::max(scale, std::abs(net[s][a]));
        }
    EXPECT_GT(scale, 0.0);
    EXPECT_LT(worst, 1e-9 * scale);
}

TEST(RigidityStiffness, GeometricStiffnessMatchesFiniteDifferenceFrictional) {
    const Packing p = test::relaxed_random_packing(40, 0.70, 0.3, 6);
    check_against_law(p, 2);
    const SparseMatrix K2 = geometric_stiffness(p, whole_framework(p));
    // n T / r and the pivoting terms make K2 non-symmetric with friction.
    EXPECT_GT(SparseMatrix(K2 - SparseMatrix(K2.transpose())).norm(), 1e-3 * K2.norm());
}

TEST(RigidityStiffness, ConstitutiveStiffnessKernelIsKerG) {
    const Packing p = fcc_network(2, 1e-2, 3e-3, 0.45, 0.3, 39000.0, 4);
    const Framework f = whole_framework(p);
    const SparseMatrix G = rigidity_matrix(p, f);
    const SparseMatrix K1 = constitutive_stiffness(G, contact_stiffness(p, f));
    EXPECT_EQ(sparse_rank(K1).rank, sparse_rank(G).rank);
    EXPECT_LT(SparseMatrix(K1 - SparseMatrix(K1.transpose())).norm(), 1e-12 * K1.norm());
    // Contact law check of K_N and K_T on one contact.
    const Eigen::VectorXd K = contact_stiffness(p, f);
    const ContactState& c = p.contacts[f.contact_ids[0]];
    EXPECT_NEAR(K[0], std::pow(39000.0, 1.5) * std::sqrt(0.25 * c.h), 1e-9 * K[0]);
    EXPECT_NEAR(K[1], (2.0 - 0.6) / (2.0 - 0.3) * K[0], 1e-9 * K[0]);
}

TEST(RigidityStiffness, DivalentMechanismsMustBeBlocked) {
    // Diluted frictional network: its backbone keeps divalent spheres.
    const Packing p = fcc_network(3, 1e-2, 3e-3, 0.4, 0.3, 39000.0, 9);
    const analysis::Backbone b = analysis::find_backbone(p);
    const Framework f = backbone_framework(p, b);
    const SparseMatrix G = rigidity_matrix(p, f);
    const MechanismCount m = count_mechanisms(p, f, G);
    ASSERT_GT(m.divalent, 0);
    const SparseMatrix K1 = constitutive_stiffness(G, contact_stiffness(p, f));
    const StabilityResult blocked = stability(f, K1, m);
    const StabilityResult unblocked = stability(f, K1, MechanismCount{});
    EXPECT_EQ(blocked.blocked_mechanisms, m.divalent);
    EXPECT_FALSE(unblocked.positive_definite);
    const FrameworkCounts c = count_framework(p, f);
    // Blocking one vector per divalent sphere is enough exactly when they are all of ker G.
    EXPECT_EQ(blocked.positive_definite, c.identity_holds);
}

TEST(RigidityStiffness, FrictionlessBackboneIsStable) {
    // Jittered FCC keeping 75 % of its contacts at random: z ~ 9, a rigid disordered network.
    const Packing p = fcc_network(3, 1e-2, 3e-3, 0.75, 0.0, 39000.0, 12);
    const Report r = analyze(p);
    EXPECT_TRUE(r.K1.positive_definite);
    EXPECT_GT(r.K1.min_pivot, 0.0);
    EXPECT_EQ(r.K1.blocked_mechanisms, 0);
    EXPECT_EQ(r.K1.size, 3 * r.n_backbone); // 3 n_b + 3 strains - 3 held translations
}

} // namespace granpack::rigidity
