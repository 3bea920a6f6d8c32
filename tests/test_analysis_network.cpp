// Tests of analysis/ on contact networks (MODEL.md section 7): rattlers found over several sweeps,
// coordination fractions, force statistics, motifs of known lattices and graphs, divalent
// spheres.
#include "analysis/backbone.hpp"
#include "analysis/coordination.hpp"
#include "analysis/forces.hpp"
#include "analysis/motifs.hpp"
#include "fixtures.hpp"
#include "geometry/lattice.hpp"
#include "geometry/pair_search.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace granpack;
using namespace granpack::analysis;

namespace {

void touch(Packing& p, int i, int j, double N = 1.0, Vec3 T = Vec3::Zero()) {
    ContactState c;
    c.i = std::min(i, j);
    c.j = std::max(i, j);
    c.N = N;
    c.T = T;
    p.contacts.push_back(c);
}

/// n spheres far apart in a large cell: the tests below only look at the contact graph.
Packing graph(int n, double mu) {
    Packing p;
    p.cell.L = Vec3::Constant(100.0);
    for (int i = 0; i < n; ++i)
        p.r.push_back(Vec3(3.0 * i + 1.0, 50.0, 50.0));
    p.R.assign(n, 0.5);
    p.v.assign(n, Vec3::Zero());
    p.material.mu = mu;
    return p;
}

/// Every nearest-neighbour pair of a lattice (spacing 1) in contact with N = 1.
void contact_all_neighbours(Packing& p) {
    for (const auto& pr : pairs_within(p, 1.2))
        touch(p, pr.i, pr.j);
}

} // namespace

TEST(Rattlers, FrictionlessSecondSweepAndWeakForces) {
    // Spheres 1,2,3,5,6,7,8 form a clique (6 contacts each). Sphere 4 touches 0, 5, 6 (three:
    // a rattler at once); sphere 0 touches 1, 2, 3, 4 (four) and loses 4 on the second sweep.
    // Sphere 9 has four contacts, all with forces 1e-6 <N>: a rattler by the force rule.
    Packing p = graph(10, 0.0);
    const int clique[7] = {1, 2, 3, 5, 6, 7, 8};
    for (int a = 0; a < 7; ++a)
        for (int b = a + 1; b < 7; ++b)
            touch(p, clique[a], clique[b]);
    for (int j : {1, 2, 3, 4})
        touch(p, 0, j);
    for (int j : {5, 6})
        touch(p, 4, j);
    for (int j : {1, 2, 3, 5})
        touch(p, 9, j, 1e-6);
    const Backbone b = find_backbone(p);
    EXPECT_EQ(b.min_contacts, 4);
    const char expect[10] = {1, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    for (int i = 0; i < 10; ++i)
        EXPECT_EQ(b.rattler[i], expect[i]) << "sphere " << i;
    EXPECT_EQ(b.sweeps, 3); // remove 4 and 9, then 0, then nothing changes
    EXPECT_EQ(b.n_backbone_contacts, 21);
    const Coordination c = coordination(p, b);
    EXPECT_DOUBLE_EQ(c.z, 4.2);
    EXPECT_NEAR(c.z_star, 6.0, 1e-12); // the frictionless guard z* >= 6 holds
    EXPECT_DOUBLE_EQ(c.x0, 0.3);
    ASSERT_EQ(c.x.size(), 7u);
    EXPECT_DOUBLE_EQ(c.x[0], 0.3);
    EXPECT_DOUBLE_EQ(c.x[6], 0.7);
    EXPECT_EQ(c.contacts_with_rattlers, 4 + 2 + 4);
}

TEST(Rattlers, FrictionalChainUnravels) {
    // Frictional: fewer than 2 contacts rattles. A dangling chain 3-4-5 hangs from a
    // triangle 0-1-2; 5 goes first, then 4, then 3 (three sweeps plus one that changes nothing).
    Packing p = graph(6, 0.3);
    touch(p, 0, 1);
    touch(p, 1, 2);
    touch(p, 0, 2);
    touch(p, 2, 3);
    touch(p, 3, 4);
    touch(p, 4, 5);
    const Backbone b = find_backbone(p);
    EXPECT_EQ(b.min_contacts, 2);
    EXPECT_EQ(b.n_rattlers, 3);
    EXPECT_EQ(b.sweeps, 4);
    EXPECT_TRUE(b.rattler[3] && b.rattler[4] && b.rattler[5]);
    EXPECT_DOUBLE_EQ(b.z_star, 2.0);
}

TEST(Motifs, TwoTetrahedraSharingAFace) {
    // Triangle 0-1-2 with apexes 3 and 4 on either side (3 and 4 do not touch).
    Packing p = graph(5, 0.3);
    for (auto [i, j] :
         {std::pair{0, 1}, {0, 2}, {1, 2}, {0, 3}, {1, 3}, {2, 3}, {0, 4}, {1, 4}, {2, 4}})
        touch(p, i, j);
    const Motifs m = contact_motifs(p, find_backbone(p));
    EXPECT_EQ(m.triangles, 7);
    EXPECT_EQ(m.tetrahedra, 2);
    EXPECT_EQ(m.face_sharing_tetrahedron_pairs, 1);
    EXPECT_EQ(m.spheres_in_tetrahedron, 5);
    EXPECT_DOUBLE_EQ(m.triangles_per_sphere, 21.0 / 5.0);
}

TEST(Motifs, FccAndHcpLattices) {
    // Both close packings: 8 triangles and 2 tetrahedra per sphere. In fcc every face of a
    // tetrahedron faces an octahedron; in hcp the tetrahedra pair up across the layers.
    Packing fcc = test::fcc_unit(3);
    fcc.material.mu = 0.3;
    contact_all_neighbours(fcc);
    const Motifs mf = contact_motifs(fcc, find_backbone(fcc));
    const long n = static_cast<long>(fcc.size());
    EXPECT_EQ(mf.triangles, 8 * n);
    EXPECT_EQ(mf.tetrahedra, 2 * n);
    EXPECT_EQ(mf.face_sharing_tetrahedron_pairs, 0);
    EXPECT_DOUBLE_EQ(mf.fraction_in_tetrahedron, 1.0);
    EXPECT_DOUBLE_EQ(mf.triangles_per_sphere, 24.0);

    Packing hcp = test::hcp_lattice(4, 3, 3);
    hcp.material.mu = 0.3;
    contact_all_neighbours(hcp);
    const Motifs mh = contact_motifs(hcp, find_backbone(hcp));
    const long nh = static_cast<long>(hcp.size());
    EXPECT_EQ(mh.triangles, 8 * nh);
    EXPECT_EQ(mh.tetrahedra, 2 * nh);
    EXPECT_EQ(mh.face_sharing_tetrahedron_pairs, nh);
}

TEST(Divalent, AngleAndForceOfAKinkedSphere) {
    // Sphere 0 touches 1 and 2 with normals at theta = 150 degrees: the line of the contact
    // points makes alpha with n_01, tan(alpha) = cot(theta / 2).
    Packing p = graph(5, 0.3);
    const double theta = 150.0 * M_PI / 180.0;
    p.r[0] = Vec3(50, 50, 50);
    p.r[1] = p.r[0] + Vec3(1, 0, 0);
    p.r[2] = p.r[0] + Vec3(std::cos(theta), std::sin(theta), 0);
    // 1, 2, 3, 4 form a tetrahedron of contacts, so they stay in the backbone; 0 is divalent.
    const Vec3 T(0, 0, 0.1);
    touch(p, 0, 1, 2.0, T);
    touch(p, 0, 2, 2.0, T);
    for (auto [i, j] : {std::pair{1, 2}, {1, 3}, {1, 4}, {2, 3}, {2, 4}, {3, 4}})
        touch(p, i, j);
    const Backbone b = find_backbone(p);
    const Divalent d = divalent_spheres(p, b);
    ASSERT_EQ(d.spheres.size(), 1u);
    EXPECT_EQ(d.spheres[0].i, 0);
    EXPECT_NEAR(d.spheres[0].tan_alpha, 1.0 / std::tan(theta / 2.0), 1e-12);
    EXPECT_NEAR(d.spheres[0].force, std::sqrt(4.0 + 0.01), 1e-12);
    EXPECT_EQ(d.beyond_coulomb, 0); // 0.268 < mu = 0.3
    EXPECT_DOUBLE_EQ(d.x2, 0.2);
    EXPECT_EQ(d.touching_pairs, 0);
    EXPECT_NEAR(d.mean_force_over_N, std::sqrt(4.01) / 1.25, 1e-12);
}

TEST(Forces, SlidingFractionCountsContactsAtTheCoulombLimit) {
    // Chain 0-1-2 with a backbone threshold of one contact: two backbone contacts.
    // 0-1: |T| = mu N (1 - 1e-7), at the limit to within 1e-6 (sliding);
    // 1-2: |T| = mu N (1 - 1e-5), just inside the cone (sticking).
    Packing p = graph(3, 0.3);
    touch(p, 0, 1, 2.0, Vec3(0, 0.3 * 2.0 * (1 - 1e-7), 0));
    touch(p, 1, 2, 1.0, Vec3(0, 0, 0.3 * (1 - 1e-5)));
    const Backbone b = find_backbone(p, 1e-4, 1);
    ASSERT_EQ(b.n_backbone_contacts, 2);
    EXPECT_DOUBLE_EQ(force_statistics(p, b).all.sliding_fraction, 0.5);
    // Sphere 1 is 2-coordinated: both contacts are in its class too.
    EXPECT_DOUBLE_EQ(force_statistics(p, b).two.sliding_fraction, 0.5);
    // A smaller mu puts both beyond the limit (|T| > mu N counts as sliding).
    p.material.mu = 0.29;
    EXPECT_DOUBLE_EQ(force_statistics(p, b).all.sliding_fraction, 1.0);
    // No contact slides without friction or with infinite friction.
    p.material.mu = Material::infinite_mu();
    EXPECT_DOUBLE_EQ(force_statistics(p, b).all.sliding_fraction, 0.0);
    p.material.mu = 0.0;
    EXPECT_DOUBLE_EQ(force_statistics(p, find_backbone(p, 1e-4, 1)).all.sliding_fraction, 0.0);
}

TEST(Forces, MomentsAndMobilisationByHand) {
    // Tetrahedron 0-1-2-3 (each sphere 3-coordinated) plus sphere 4 on 0 and 1 (2-coordinated).
    Packing p = graph(5, 0.3);
    touch(p, 0, 1, 1.0, Vec3(0.1, 0, 0));
    touch(p, 0, 2, 1.0);
    touch(p, 0, 3, 1.0);
    touch(p, 1, 2, 1.0);
    touch(p, 1, 3, 1.0);
    touch(p, 2, 3, 1.0);
    touch(p, 0, 4, 4.0, Vec3(0, 0.8, 0));
    touch(p, 1, 4, 2.0);
    const Backbone b = find_backbone(p);
    ASSERT_EQ(b.n_rattlers, 0);
    const ForceStatistics f = force_statistics(p, b, ForceOptions{10, 5.0});
    // N = {1 x6, 4, 2}: <N> = 12/8 = 1.5, <N^2> = 26/8, Z(2) = (26/8)/2.25.
    EXPECT_EQ(f.all.n_contacts, 8);
    EXPECT_DOUBLE_EQ(f.all.mean_N, 1.5);
    EXPECT_NEAR(f.all.Z_2, 26.0 / 8.0 / 2.25, 1e-14);
    EXPECT_NEAR(f.all.Z_5_3,
                (6.0 + std::pow(4.0, 5.0 / 3) + std::pow(2.0, 5.0 / 3)) / 8.0 /
                    std::pow(1.5, 5.0 / 3),
                1e-14);
    EXPECT_DOUBLE_EQ(f.all.X1, 0.25);
    EXPECT_NEAR(f.all.M1, 0.5 * (0.8 / 4.0 + 0.0), 1e-14);
    EXPECT_NEAR(f.all.M2, 0.1 / 6.0, 1e-14);
    // Contacts of the 2-coordinated sphere 4: N = 4 and 2.
    EXPECT_EQ(f.two.n_contacts, 2);
    EXPECT_DOUBLE_EQ(f.two.mean_N, 3.0);
    EXPECT_DOUBLE_EQ(f.two.X1, 1.0);
    // Spheres 2 and 3 are 3-coordinated (0 and 1 have 4 and 4 contacts): 5 contacts.
    EXPECT_EQ(f.three.n_contacts, 5);
    EXPECT_DOUBLE_EQ(f.three.mean_N, 1.0);
    // P(f) integrates to one over the histogram, f = 4/1.5 = 2.67 sits in bin 5 (width 0.5).
    double integral = 0.0;
    for (double v : f.P_f)
        integral += v * f.bin_width;
    EXPECT_NEAR(integral, 1.0, 1e-14);
    EXPECT_NEAR(f.P_f[5], 1.0 / 8.0 / 0.5, 1e-14);
}

TEST(Rattlers, PolydisperseNetworkFollowsTheSameRules) {
    // The network of FrictionlessSecondSweepAndWeakForces on spheres of five sizes (diameters
    // 0.6 to 1.4, large and small on either side of each rule): the contact counts and the
    // force tolerance relative to <N> decide, not the sizes, so the same spheres are rattlers.
    // Sphere 4 (the largest, three contacts) goes first, then 0 (four, one of them with 4).
    Packing p = graph(10, 0.0);
    const double d[10] = {0.6, 1.0, 1.4, 0.8, 1.4, 0.6, 1.2, 1.0, 0.8, 1.4};
    for (int i = 0; i < 10; ++i)
        p.R[i] = 0.5 * d[i];
    const int clique[7] = {1, 2, 3, 5, 6, 7, 8};
    for (int a = 0; a < 7; ++a)
        for (int b = a + 1; b < 7; ++b)
            touch(p, clique[a], clique[b], 0.5 + 0.1 * a + 0.05 * b);
    for (int j : {1, 2, 3, 4})
        touch(p, 0, j, 2.0);
    for (int j : {5, 6})
        touch(p, 4, j, 3.0);
    for (int j : {1, 2, 3, 5})
        touch(p, 9, j, 1e-6);
    const Backbone b = find_backbone(p);
    const char expect[10] = {1, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    for (int i = 0; i < 10; ++i)
        EXPECT_EQ(b.rattler[i], expect[i]) << "sphere " << i;
    EXPECT_EQ(b.sweeps, 3);
    const Coordination c = coordination(p, b);
    EXPECT_NEAR(c.z_star, 6.0, 1e-12);
    EXPECT_DOUBLE_EQ(c.x0, 0.3);
}
