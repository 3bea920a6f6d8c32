// Tests of rigidity/: counts k and h of frameworks with known answers, FCC crystals, and
// SuiteSparseQR ranks against a dense SVD on small random packings (MODEL.md section 7).
#include "contact/hertz_mindlin.hpp"
#include "contact/overlaps.hpp"
#include "rigidity/networks.hpp"
#include "rigidity/rigidity.hpp"

#include "fixtures.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <random>
#include <thread>
#include <vector>

namespace granpack::rigidity {

namespace {

struct DenseCounts {
    long k, h;
    double gap; ///< smallest singular value counted nonzero over the largest one counted zero
};

/// k and h from a dense SVD: singular values below 1e-9 sigma_max count as zero; the gap
/// between the two groups shows that the rank is not a matter of tolerance.
DenseCounts dense_counts(const SparseMatrix& G) {
    const Eigen::MatrixXd D(G);
    Eigen::BDCSVD<Eigen::MatrixXd> svd(D);
    const auto& s = svd.singularValues();
    const double smax = s.size() ? s[0] : 0.0;
    long rank = 0;
    double small_nonzero = smax, big_zero = 0.0;
    for (Eigen::Index a = 0; a < s.size(); ++a) {
        if (s[a] > 1e-9 * smax) {
            ++rank;
            small_nonzero = std::min(small_nonzero, s[a]);
        } else {
            big_zero = std::max(big_zero, s[a]);
        }
    }
    return {G.cols() - rank, G.rows() - rank, big_zero > 0.0 ? small_nonzero / big_zero : 1e300};
}

Packing fixed_neighbours(double mu, const std::vector<Vec3>& directions) {
    Packing p;
    p.material.mu = mu;
    p.cell.L = Vec3::Constant(20.0);
    p.r.push_back(Vec3::Constant(10.0));
    p.R.push_back(0.5);
    for (const Vec3& d : directions) {
        p.r.push_back(p.r[0] + 0.99 * d.normalized());
        p.R.push_back(0.5);
    }
    p.v.assign(p.r.size(), Vec3::Zero());
    p.omega.assign(p.r.size(), Vec3::Zero());
    contact::contacts_from_overlaps(p);
    return p;
}

Framework free_sphere_zero(const Packing& p) {
    std::vector<char> free(p.size(), 0), fixed(p.size(), 1);
    free[0] = 1;
    fixed[0] = 0;
    return make_framework(p, free, fixed, {}, false);
}

} // namespace

TEST(RigidityFramework, DivalentSphereBetweenTwoFixedSpheres) {
    const Packing p = fixed_neighbours(0.3, {Vec3(1.0, 0.2, 0.0), Vec3(-0.3, 1.0, 0.4)});
    ASSERT_EQ(p.contacts.size(), 2u);
    const Framework f = free_sphere_zero(p);
    EXPECT_EQ(f.columns, 6);
    EXPECT_EQ(f.rows, 6);
    const FrameworkCounts c = count_framework(p, f);
    EXPECT_EQ(c.k, 1);
    EXPECT_EQ(c.h, 1);
    ASSERT_EQ(c.geometric.mechanisms.size(), 1u);
    const DivalentMechanism& m = c.geometric.mechanisms[0];
    EXPECT_TRUE(m.in_kernel);
    EXPECT_LT(m.residual, 1e-14);
    EXPECT_TRUE(c.identity_holds);
    // MODEL.md section 7: v = w0 D t with D = a sqrt(1 - (e.n_ij)^2) and t along n_ij x n_ik.
    const Vec3 nj = contact_geometry(p, p.contacts[0]).n, nk = contact_geometry(p, p.contacts[1]).n;
    const double en = m.e.dot(nj);
    // D = 2 l sqrt(1 - (e.n_ij)^2), l = R - h/2 the lever arm of the contact law (a = 2R = 1).
    const double l = contact::lever_arm(p.R[0], contact_geometry(p, p.contacts[0]).h);
    EXPECT_NEAR(m.velocity.norm(), 2.0 * l * std::sqrt(1.0 - en * en), 1e-14);
    EXPECT_NEAR(m.velocity.normalized().dot(nj.cross(nk).normalized()), 1.0, 1e-14);
    // A rotation about any axis other than e makes one contact slide.
    Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
    q.segment<3>(3) = nj.cross(m.e).normalized();
    EXPECT_GT((rigidity_matrix(p, f) * q).norm(), 0.1);
}

TEST(RigidityFramework, FrictionlessSphereHeldByThreeAndByFour) {
    const std::vector<Vec3> tetra = {Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1),
                                     Vec3(-1, -1, 1)};
    Packing p3 = fixed_neighbours(0.0, {tetra[0], tetra[1], tetra[2]});
    const FrameworkCounts c3 = count_framework(p3, free_sphere_zero(p3));
    EXPECT_EQ(c3.Nf, 3);
    EXPECT_EQ(c3.k, 0);
    EXPECT_EQ(c3.h, 0);
    EXPECT_TRUE(c3.identity_holds);
    Packing p4 = fixed_neighbours(0.0, tetra);
    const FrameworkCounts c4 = count_framework(p4, free_sphere_zero(p4));
    EXPECT_EQ(c4.rows, 4);
    EXPECT_EQ(c4.k, 0);
    EXPECT_EQ(c4.h, 1);
    EXPECT_TRUE(c4.identity_holds);
    // Three contacts in one plane through the centre leave the normal direction free.
    Packing flat = fixed_neighbours(0.0, {Vec3(1, 0, 0), Vec3(-0.5, 0.8, 0), Vec3(-0.5, -0.8, 0)});
    const FrameworkCounts cf = count_framework(flat, free_sphere_zero(flat));
    EXPECT_EQ(cf.k, 1);
    EXPECT_EQ(cf.h, 1);
    EXPECT_FALSE(cf.identity_holds); // the peeled block is rank-deficient: count undetermined
    // With friction, three contacts block all six degrees of freedom: h = 9 - 6.
    Packing pf = fixed_neighbours(0.3, {tetra[0], tetra[1], tetra[2]});
    const FrameworkCounts cfr = count_framework(pf, free_sphere_zero(pf));
    EXPECT_EQ(cfr.k, 0);
    EXPECT_EQ(cfr.h, 3);
    EXPECT_TRUE(cfr.identity_holds);
}

TEST(RigidityFramework, FccCrystalExactCounts) {
    for (double mu : {0.0, 0.3}) {
        const Packing p = fcc_network(3, 1e-3, 0.0, 1.0, mu, 39000.0, 7);
        const int n = static_cast<int>(p.size());
        ASSERT_EQ(static_cast<int>(p.contacts.size()), 6 * n); // 12 neighbours each
        const Report r = analyze(p);
        EXPECT_EQ(r.n_backbone, n);
        EXPECT_EQ(r.backbone.k, 3) << "mu " << mu;
        // Frictionless: h = N_c - (3 n + 3 - 3) = 3 n; frictional: 3 N_c - 6 n = 12 n.
        EXPECT_EQ(r.backbone.h, mu == 0.0 ? 3 * n : 12 * n) << "mu " << mu;
        EXPECT_TRUE(r.backbone.identity_holds);
        EXPECT_TRUE(r.h_formula_exact);
        EXPECT_EQ(r.whole.k, r.backbone.k);
        EXPECT_TRUE(r.K1.positive_definite);
        EXPECT_TRUE(r.K1K2.positive_definite);
        EXPECT_EQ(r.backbone.geometric.divalent, 0);
        // Equal forces: Z(5/3) = 1 and Delta Phi from z = 12.
        EXPECT_NEAR(r.Z53, 1.0, 1e-12);
        EXPECT_NEAR(r.delta_phi,
                    std::pow(3.0, 5.0 / 3.0) * std::cbrt(p.phi()) *
                        std::pow(M_PI / 12.0, 2.0 / 3.0) / 39000.0,
                    1e-15);
    }
    // The same crystal, small enough for a dense SVD.
    for (double mu : {0.0, 0.3}) {
        const Packing p = fcc_network(2, 1e-3, 0.0, 1.0, mu, 39000.0, 7);
        const SparseMatrix G = rigidity_matrix(p, whole_framework(p));
        const DenseCounts d = dense_counts(G);
        const FrameworkCounts c = count_framework(p, whole_framework(p));
        EXPECT_EQ(c.k, d.k);
        EXPECT_EQ(c.h, d.h);
        EXPECT_EQ(d.k, 3);
        EXPECT_GT(d.gap, 1e6);
    }
}

TEST(RigidityFramework, SparseRanksMatchDenseSvdOnRandomPackings) {
    int checked = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed)
        for (double mu : {0.0, 0.3}) {
            std::vector<Packing> ps;
            ps.push_back(test::relaxed_random_packing(64, 0.70, mu, seed));
            // Diluted, jittered FCC (n = 108): rattlers, divalent spheres, floppy clusters.
            ps.push_back(fcc_network(3, 1e-2, 3e-3, mu == 0.0 ? 0.55 : 0.4, mu, 39000.0, seed));
            for (const Packing& p : ps) {
                const analysis::Backbone b = analysis::find_backbone(p);
                for (const Framework& f : {whole_framework(p), backbone_framework(p, b)}) {
                    if (f.n_free == 0) continue;
                    const SparseMatrix G = rigidity_matrix(p, f);
                    const DenseCounts d = dense_counts(G);
                    const FrameworkCounts c = count_framework(p, f);
                    EXPECT_GT(d.gap, 1e3) << "ambiguous dense rank, seed " << seed;
                    EXPECT_EQ(c.k, d.k) << "seed " << seed << " mu " << mu << " n " << f.n_free;
                    EXPECT_EQ(c.h, d.h) << "seed " << seed << " mu " << mu << " n " << f.n_free;
                    EXPECT_EQ(c.Nf + c.h, c.rows + c.k);
                    // The geometric count never exceeds the true one: its vectors are independent.
                    if (c.geometric.determined) {
                        EXPECT_LE(c.geometric.total(), c.k);
                    }
                    ++checked;
                }
            }
        }
    EXPECT_GE(checked, 20);
}

/// Vacancies: a fraction of the spheres lose all their contacts (rattlers with none).
Packing with_vacancies(Packing p, double fraction, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<char> gone(p.size());
    for (auto& g : gone)
        g = u(rng) < fraction;
    std::vector<ContactState> kept;
    for (const auto& c : p.contacts)
        if (!gone[c.i] && !gone[c.j]) kept.push_back(c);
    p.contacts = kept;
    return p;
}

TEST(RigidityFramework, PerturbedFccWithVacanciesIdentity) {
    // Backbone of a jittered FCC with 15 % vacancies: frictionless k = 3 and h = N_c - 3 n_b
    // exactly; frictional k = 3 + divalent spheres; the whole packing adds exactly 6 (3)
    // mechanisms per vacancy. A perturbed crystal, 108 spheres, within reach of a dense SVD.
    for (double mu : {0.0, 0.3}) {
        const Packing p = with_vacancies(fcc_network(3, 1e-2, 3e-3, 1.0, mu, 39000.0, 21), 0.15, 5);
        const Report r = analyze(p);
        EXPECT_LT(r.n_backbone, r.n);
        EXPECT_TRUE(r.backbone.identity_holds) << "mu " << mu << " k " << r.backbone.k
                                               << " geometric " << r.backbone.geometric.total();
        EXPECT_TRUE(r.h_formula_exact);
        EXPECT_EQ(r.backbone.geometric.divalent, r.backbone.geometric.divalent_spheres);
        EXPECT_TRUE(r.whole.identity_holds);
        EXPECT_EQ(r.whole.k - r.backbone.k, (mu > 0.0 ? 6 : 3) * (r.n - r.n_backbone));
        EXPECT_EQ(r.whole.h, r.backbone.h);
        EXPECT_TRUE(r.K1.positive_definite);
        EXPECT_TRUE(r.K1K2.positive_definite);
        const DenseCounts d = dense_counts(rigidity_matrix(p, whole_framework(p)));
        EXPECT_EQ(d.k, r.whole.k);
        EXPECT_EQ(d.h, r.whole.h);
    }
}

TEST(RigidityJson, KeysAndValues) {
    const Packing p = fcc_network(2, 1e-3, 0.0, 1.0, 0.0, 39000.0, 3);
    const nlohmann::json j = rigidity_json(p);
    ASSERT_TRUE(j.contains("rigidity"));
    const auto& r = j["rigidity"];
    for (const char* key : {"k", "h", "Nc", "Nf", "identity_holds", "h_over_Nf_backbone",
                            "positive_definite", "divalent_mechanisms", "x2n", "z_double_star",
                            "z0_star", "z0", "Nf_star", "delta_phi", "Z_5_3", "min_pivot"})
        EXPECT_TRUE(r.contains(key)) << key;
    const int n = static_cast<int>(p.size());
    EXPECT_EQ(r["Nf"].get<int>(), 3 * n + 3);
    EXPECT_EQ(r["Nc"].get<int>(), 6 * n);
    EXPECT_NEAR(r["h_over_Nf_backbone"].get<double>(), 3.0 * n / (3.0 * n + 3.0), 1e-14);
    EXPECT_NEAR(r["z0"].get<double>(), 4.0, 1e-14);
}

TEST(RigidityFramework, ConcurrentAnalysesGiveTheSerialCounts) {
    // `granpack paper --jobs 2` analyses two samples in two threads at once. SPQR and CHOLMOD
    // call BLAS for their dense fronts, and a single-threaded OpenBLAS is not safe to enter
    // from two threads: unguarded, the ranks came out 3 too high (the translations lost) and
    // Cholesky factorisations failed. A network large enough for dense fronts (864 spheres).
    const Packing p = fcc_network(6, 1e-2, 3e-3, 0.39, 0.3, 181000.0, 7);
    const Report serial = analyze(p);
    ASSERT_GT(serial.backbone.Nc, 1000);
    constexpr int kThreads = 4, kRounds = 2; // unguarded, one round in three still passed
    std::vector<Report> got;
    for (int round = 0; round < kRounds; ++round) {
        std::vector<Report> batch(kThreads);
        std::vector<std::thread> pool;
        for (int t = 0; t < kThreads; ++t)
            pool.emplace_back([&, t] { batch[t] = analyze(p); });
        for (auto& th : pool)
            th.join();
        got.insert(got.end(), batch.begin(), batch.end());
    }
    for (const auto& r : got) {
        EXPECT_EQ(r.backbone.k, serial.backbone.k);
        EXPECT_EQ(r.backbone.h, serial.backbone.h);
        EXPECT_EQ(r.K1.positive_definite, serial.K1.positive_definite);
        EXPECT_EQ(r.K1.min_pivot, serial.K1.min_pivot);
    }
}

} // namespace granpack::rigidity
