// Tests of rigidity/moduli: the static elastic tensor. An fcc crystal of Hertz spheres against
// its lattice sums (affine is exact there); the six-strain stiffness against a finite
// difference of the contact law; the Voigt bound on disordered packings.
#include "contact/hertz_mindlin.hpp"
#include "fixtures.hpp"
#include "rigidity/moduli.hpp"
#include "rigidity/stiffness.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <random>

namespace granpack::rigidity {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

Vec6 voigt(const Eigen::Matrix3d& s) {
    Vec6 v;
    v << s(0, 0), s(1, 1), s(2, 2), 0.5 * (s(1, 2) + s(2, 1)), 0.5 * (s(0, 2) + s(2, 0)),
        0.5 * (s(0, 1) + s(1, 0));
    return v;
}

/// The cubic constants of an fcc crystal whose 12 neighbours at distance d each carry the
/// normal force N with stiffnesses K_N, K_T, from the lattice sum over the 12 directions (each
/// contact shared by two spheres; volume per sphere d^3/sqrt 2). The response to a homogeneous
/// (affine) strain E, compression positive, r = d n, dr = -E r:
///   K1: dF = K_N n (n . E r) + K_T (1 - n n) E r, dW = dF r^T;
///   K2 (prestress): N dn r^T + N n dr^T, dn = (1/r)(1 - n n) dr;
/// and the Cauchy stress adds sigma tr E (the volume shrinks by tr E).
Voigt6 fcc_lattice_sum(double d, double N, double KN, double KT, bool prestress) {
    std::vector<Vec3> dirs;
    for (int a = 0; a < 3; ++a)
        for (int sa : {-1, 1})
            for (int sb : {-1, 1}) {
                Vec3 n = Vec3::Zero();
                n[a] = sa;
                n[(a + 1) % 3] = sb;
                dirs.push_back(n / std::sqrt(2.0));
            }
    const double Vs = d * d * d / std::sqrt(2.0);
    Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
    for (const Vec3& n : dirs)
        sigma += 0.5 * N * d * n * n.transpose() / Vs;
    Voigt6 C = Voigt6::Zero();
    for (int J = 0; J < 6; ++J) {
        const Eigen::Matrix3d E = voigt_basis(J);
        Eigen::Matrix3d dW = Eigen::Matrix3d::Zero();
        for (const Vec3& n : dirs) {
            const Vec3 r = d * n;
            const Vec3 Er = E * r;
            const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
            Vec3 dF = KN * n * n.dot(Er) + KT * P * Er;
            dW += 0.5 * dF * r.transpose();
            if (prestress) {
                const Vec3 dr = -Er;
                const Vec3 dn = P * dr / d;
                dW += 0.5 * (N * dn * r.transpose() + N * n * dr.transpose());
            }
        }
        C.col(J) = voigt(dW) / Vs;
        if (prestress && J < 3) C.col(J) += voigt(sigma);
    }
    return C;
}

void expect_tensor_near(const Voigt6& got, const Voigt6& want, double rel, const char* what) {
    EXPECT_LT((got - want).norm(), rel * want.norm()) << what << "\ngot\n"
                                                      << got << "\nwant\n"
                                                      << want;
}

} // namespace

TEST(RigidityModuli, FccCrystalGivesTheCubicConstantsOfItsLatticeSum) {
    for (double mu : {0.0, 0.3}) {
        const double h = 2e-3;
        Packing p = test::compressed_fcc(2, h); // 32 spheres, 12 contacts each, T = 0
        p.material.mu = mu;
        const Moduli m = elastic_moduli(p);
        ASSERT_TRUE(m.solved) << m.failure;
        ASSERT_TRUE(m.has_K2);
        EXPECT_EQ(m.n_backbone, 32);
        EXPECT_EQ(m.contacts, 6 * 32);
        const contact::Law law = contact::Law::from(p.material);
        const double KN = law.normal_stiffness(h, 0.25);
        const double KT = mu > 0.0 ? law.kt_ratio * KN : 0.0;
        const double N = law.normal_force(h, 0.25);
        const double d = 1.0 - h;
        EXPECT_NEAR(m.mean_KN, KN, 1e-9 * KN);
        // Closed forms of the K1 lattice sum (docs/ANALYSIS.md): C11 = sqrt2 (K_N + K_T) / d,
        // C12 = (K_N - K_T) / (sqrt2 d), C44 = (K_N + K_T) / (sqrt2 d).
        const double C11 = std::sqrt(2.0) * (KN + KT) / d;
        const double C12 = (KN - KT) / (std::sqrt(2.0) * d);
        const double C44 = (KN + KT) / (std::sqrt(2.0) * d);
        Voigt6 cubic = Voigt6::Zero();
        for (int a = 0; a < 3; ++a) {
            for (int b = 0; b < 3; ++b)
                cubic(a, b) = a == b ? C11 : C12;
            cubic(3 + a, 3 + a) = C44;
        }
        const Voigt6 k1 = fcc_lattice_sum(d, N, KN, KT, false);
        expect_tensor_near(k1, cubic, 1e-12, "lattice sum against closed form");
        // Every sphere is a centre of inversion: the affine field is already balanced, so
        // the relaxed tensor is the affine (Voigt) one, with and without prestress.
        expect_tensor_near(m.K1.C, k1, 1e-9, "relaxed K1");
        expect_tensor_near(m.K1_affine.C, k1, 1e-9, "affine K1");
        const Voigt6 k12 = fcc_lattice_sum(d, N, KN, KT, true);
        expect_tensor_near(m.K1K2.C, k12, 1e-9, "relaxed K1 + K2");
        expect_tensor_near(m.K1K2_affine.C, k12, 1e-9, "affine K1 + K2");
        // The prestress terms are of order N / d against K_N: small, but resolved.
        EXPECT_GT((k12 - k1).norm(), 1e-5 * k1.norm());
        // Cubic symmetry: the Reuss bulk modulus equals the Voigt one, (C11 + 2 C12) / 3.
        ASSERT_TRUE(m.K1.reuss_defined);
        EXPECT_NEAR(m.K1.B, (C11 + 2.0 * C12) / 3.0, 1e-9 * C11);
        EXPECT_NEAR(m.K1.B_reuss, m.K1.B, 1e-9 * m.K1.B);
        EXPECT_NEAR(m.K1.G, (C11 - C12 + 3.0 * C44) / 5.0, 1e-9 * C11);
        // Frictionless: the Cauchy relation C12 = C44 of central forces.
        if (mu == 0.0) {
            EXPECT_NEAR(C12, C44, 1e-12 * C44);
        }
    }
}

namespace {

/// Generalised contact forces for the displacement q in the layout of rigidity_matrix6
/// (particle columns, then eps_1..eps_6), by the contact law over one step dt = 1 with
/// "velocities" q: forces on u~, moments on dtheta, -sum F . (B_J r) on eps_J. Walton and
/// Coulomb kept out, as in test_rigidity_stiffness.cpp.
Eigen::VectorXd law_forces6(const Packing& p, const Framework& f, const Eigen::VectorXd& q) {
    contact::Law law = contact::Law::from(p.material);
    law.zeta = 0.0;
    law.mu = f.friction ? Material::infinite_mu() : 0.0;
    const int m = f.columns - 3;
    Eigen::VectorXd out = Eigen::VectorXd::Zero(m + 6);
    auto col = [&](int s, int off) { return f.first_column[s] < 0 ? -1 : f.first_column[s] + off; };
    auto get = [&](int c) { return c < 0 ? Vec3(Vec3::Zero()) : Vec3(q.segment<3>(c)); };
    Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
    for (int J = 0; J < 6; ++J)
        E += q[m + J] * voigt_basis(J);
    for (int k = 0; k < f.n_contacts(); ++k) {
        const ContactState& c = p.contacts[f.contact_ids[k]];
        const ContactGeometry g = contact_geometry(p, c);
        const Vec3 ui = get(col(c.i, 0)), uj = get(col(c.j, 0));
        const Vec3 ti = f.friction ? get(col(c.i, 3)) : Vec3::Zero();
        const Vec3 tj = f.friction ? get(col(c.j, 3)) : Vec3::Zero();
        const Vec3 d_new = (Eigen::Matrix3d::Identity() - E) * (g.branch + uj - ui);
        const contact::Force F =
            test::law_force(law, p, c, g.branch, g.n, d_new, ti, tj, f.friction);
        for (int a = 0; a < 3; ++a) {
            if (col(c.i, 0) >= 0) out[col(c.i, a)] -= F.F[a];
            if (col(c.j, 0) >= 0) out[col(c.j, a)] += F.F[a];
            if (f.friction && col(c.i, 0) >= 0) out[col(c.i, 3 + a)] += F.torque_i[a];
            if (f.friction && col(c.j, 0) >= 0) out[col(c.j, 3 + a)] += F.torque_j[a];
        }
        for (int J = 0; J < 6; ++J)
            out[m + J] -= F.F.dot(voigt_basis(J) * d_new);
    }
    return out;
}

} // namespace

TEST(RigidityModuli, SixStrainStiffnessMatchesFiniteDifferenceOfTheLaw) {
    for (double mu : {0.0, 0.3}) {
        const Packing p = test::relaxed_random_packing(40, 0.70, mu, 11);
        const Framework f = whole_framework(p);
        const int m = f.columns - 3;
        const SparseMatrix G = rigidity_matrix6(p, f);
        const Eigen::VectorXd K = contact_stiffness(p, f);
        const SparseMatrix K1 = SparseMatrix(G.transpose()) * (K.asDiagonal() * G);
        const SparseMatrix K2 = geometric_stiffness6(p, f);
        std::mt19937_64 rng(7);
        std::normal_distribution<double> gauss(0.0, 1.0);
        for (int trial = 0; trial < 4; ++trial) {
            Eigen::VectorXd q = Eigen::VectorXd::Zero(m + 6);
            // Trials 0, 1: every column; 2, 3: the shear strains alone (the new columns).
            for (int a = trial < 2 ? 0 : m + 3; a < m + 6; ++a)
                q[a] = gauss(rng);
            const double step = 1e-7;
            const Eigen::VectorXd fd =
                -(law_forces6(p, f, step * q) - law_forces6(p, f, -step * q)) / (2 * step);
            const Eigen::VectorXd k1q = K1 * q, k2q = K2 * q;
            EXPECT_LT((fd - k1q - k2q).norm(), 1e-4 * k2q.norm()) << "mu " << mu << " " << trial;
            EXPECT_GT((fd - k1q).norm(), 0.5 * k2q.norm());
        }
        // The diagonal strains are the framework's own three columns: same K2 there.
        const SparseMatrix K2_3 = geometric_stiffness(p, f);
        const Eigen::MatrixXd A(K2), B(K2_3);
        EXPECT_LT((A.topLeftCorner(m + 3, m + 3) - B).norm(), 1e-12 * B.norm());
    }
}

namespace {

/// A disordered, rigid packing: fcc of 108 spheres overlapping by 0.02 a, radii drawn in
/// [0.495, 0.5] a and centres jittered by up to 2e-3 a per axis, so that every one of the 12
/// contacts stays closed (z = 12, far above isostatic: no floppy mode) while the inversion
/// symmetry that makes fcc affine is gone. With friction, tangential forces of up to 0.2 N.
/// Not balanced; the theorems tested hold for any contact network.
Packing jittered_fcc(double mu, std::uint64_t seed) {
    Packing p = test::fcc_unit(3, 0.02);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.R[i] = 0.4975 + 0.0025 * u(rng);
        p.r[i] = p.cell.wrap(p.r[i] + 2e-3 * Vec3(u(rng), u(rng), u(rng)));
    }
    p.material.mu = mu;
    contact::contacts_from_overlaps(p);
    if (mu > 0.0)
        for (auto& c : p.contacts) {
            Vec3 t1, t2;
            tangent_basis(contact_geometry(p, c).n, t1, t2);
            c.T = 0.2 * c.N * (0.5 * (u(rng) + 1.0) * t1 + 0.5 * u(rng) * t2);
        }
    return p;
}

} // namespace

TEST(RigidityModuli, VoigtBoundsTheRelaxedModuliOfDisorderedPackings) {
    for (double mu : {0.0, 0.3}) {
        for (std::uint64_t seed : {21, 22}) {
            const Packing p = jittered_fcc(mu, seed);
            ASSERT_EQ(p.contacts.size(), 6 * p.size());
            const Moduli m = elastic_moduli(p);
            ASSERT_TRUE(m.solved) << m.failure << " mu " << mu << " seed " << seed;
            // K1 only: C_affine - C = (1/V) K_eu K_uu^-1 K_ue is positive semi-definite
            // (a Schur complement), so every quadratic form of C, B and G among them, lies
            // below its affine value.
            const Voigt6 D = m.K1_affine.C - m.K1.C;
            const Eigen::SelfAdjointEigenSolver<Voigt6> es(0.5 * (D + D.transpose()));
            EXPECT_GT(es.eigenvalues().minCoeff(), -1e-9 * m.K1_affine.C.norm());
            EXPECT_LT(m.K1.B, m.K1_affine.B);
            EXPECT_LT(m.K1.G, m.K1_affine.G);
            // Disorder: the particles do relax (in fcc the two are equal to round-off).
            EXPECT_GT(es.eigenvalues().maxCoeff(), 1e-6 * m.K1_affine.C.norm());
            EXPECT_GT(m.K1.G, 0.0);
            EXPECT_GT(m.K1.B, 0.0);
            EXPECT_LT(m.K1.asymmetry, 1e-12);
        }
    }
}

TEST(RigidityModuli, SlidingContactsSoftenTheTensor) {
    Packing p = jittered_fcc(0.3, 23);
    // Put a third of the contacts at the Coulomb limit.
    int k = 0;
    for (auto& c : p.contacts)
        if (c.N > 0.0 && (k++ % 3) == 0) {
            const double T = c.T.norm();
            if (T > 0.0) c.T *= p.material.mu * c.N / T;
        }
    ModuliOptions elastic, sliding;
    sliding.sliding = true;
    const Moduli me = elastic_moduli(p, elastic), ms = elastic_moduli(p, sliding);
    ASSERT_TRUE(me.solved && ms.solved);
    EXPECT_GT(me.sliding_contacts, 0);
    EXPECT_EQ(me.sliding_contacts, ms.sliding_contacts);
    // Less stiffness in the contacts, less in the packing (K1 is monotone in the springs).
    EXPECT_LT(ms.K1.G, me.K1.G);
    EXPECT_LE(ms.K1.B, me.K1.B * (1.0 + 1e-12));
    EXPECT_NEAR(ms.K1_affine.B, me.K1_affine.B, 0.2 * me.K1_affine.B);
}

} // namespace granpack::rigidity
