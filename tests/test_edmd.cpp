// Tests of the edmd/ layer (MODEL.md section 5): exact collisions, conservation, LS growth and
// jamming, melting, hand-over helpers. Calls edmd/ and geometry/.
#include "edmd/event_driven.hpp"
#include "edmd/stages.hpp"
#include "geometry/lattice.hpp"
#include "geometry/size_distribution.hpp"
#include "geometry/steinhardt.hpp"

#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

using namespace granpack;
using namespace granpack::edmd;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double kinetic(const Packing& p) {
    double k = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        k += 0.5 * p.mass(i) * p.v[i].squaredNorm();
    return k;
}

Vec3 momentum(const Packing& p) {
    Vec3 m = Vec3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i)
        m += p.mass(i) * p.v[i];
    return m;
}

} // namespace

TEST(CollisionTime, ContactDistanceAtThePredictedTime) {
    // Nearly grazing approaches from gaps down to 1e-12: at the predicted time the centre
    // distance, evaluated in long double, equals the contact distance to round-off of the
    // positions (the naive (-B - sqrt(D))/A would subtract two nearly equal numbers).
    const double s = 1.0;
    for (double gap : {1e-3, 1e-6, 1e-9, 1e-12}) {
        for (double vn : {-1e-3, -1.0, -1e3}) {
            const double dr[3] = {s + gap, 0.0, 0.0};
            const double dv[3] = {vn, 0.5 * vn, -0.2 * vn}; // impact parameter ~0.47
            const double t = collision_time(dr, dv, s, 0.0);
            ASSERT_TRUE(std::isfinite(t));
            long double r2 = 0.0L;
            for (int k = 0; k < 3; ++k) {
                const long double x = (long double)dr[k] + (long double)dv[k] * t;
                r2 += x * x;
            }
            EXPECT_NEAR((double)(std::sqrt(r2) - s), 0.0, 4e-16) << gap << " " << vn;
        }
    }
    // A touching pair separating at 0.1 never meets again without growth; if the contact
    // distance grows faster (u = 0.3) it collides at once.
    const double dv_out[3] = {0.1, 0.0, 0.0};
    const double r_touch[3] = {1.0, 0.0, 0.0};
    EXPECT_EQ(collision_time(r_touch, dv_out, s, 0.0), kInf);
    EXPECT_EQ(collision_time(r_touch, dv_out, s, 0.3), 0.0);
    // Gap 1, receding at 0.5 while the contact distance grows at 0.9: caught when
    // 2 + 0.5 t = 1 + 0.9 t, t = 2.5 (the receding branch, B >= 0, A < 0).
    const double r_gap[3] = {2.0, 0.0, 0.0};
    const double dv_recede[3] = {0.5, 0.0, 0.0};
    EXPECT_NEAR(collision_time(r_gap, dv_recede, s, 0.9), 2.5, 1e-14);
    EXPECT_EQ(collision_time(r_gap, dv_recede, s, 0.4), kInf);
    // Approaching but missing: impact parameter 1.2 > s.
    const double r_miss[3] = {5.0, 1.2, 0.0};
    const double dv_in[3] = {-1.0, 0.0, 0.0};
    EXPECT_EQ(collision_time(r_miss, dv_in, s, 0.0), kInf);
}

TEST(TwoSpheres, HeadOnEqualMasses) {
    Packing p = test::two_spheres({4, 5, 5}, {1, 0, 0}, 0.5, {6, 5, 5}, {-1, 0, 0}, 0.5);
    EventDriven sim(p);
    sim.advance(1.0, 100);
    sim.write_to(p);
    EXPECT_EQ(sim.stats().collisions, 1u);
    // Contact at t = 0.5 (gap 1 closed at speed 2), velocities exchanged, back where they began.
    EXPECT_NEAR(p.r[0].x(), 4.0, 1e-14);
    EXPECT_NEAR(p.r[1].x(), 6.0, 1e-14);
    EXPECT_NEAR(p.v[0].x(), -1.0, 1e-14);
    EXPECT_NEAR(p.v[1].x(), 1.0, 1e-14);
    EXPECT_NEAR(sim.time(), 1.0, 1e-15);
}

TEST(TwoSpheres, HeadOnUnequalMasses) {
    // R = 0.5 (m = 1) hits R = 0.75 (m = 3.375) at rest: v1' = (m1-m2)/(m1+m2) v, v2' = 2 m1
    // v/(m1+m2)
    Packing p = test::two_spheres({3, 5, 5}, {2, 0, 0}, 0.5, {6, 5, 5}, {0, 0, 0}, 0.75);
    const double m1 = 1.0, m2 = 3.375;
    EventDriven sim(p);
    sim.advance(kInf, 1);
    sim.write_to(p);
    EXPECT_NEAR(sim.time(), (3.0 - 1.25) / 2.0, 1e-14);
    EXPECT_NEAR(p.v[0].x(), (m1 - m2) / (m1 + m2) * 2.0, 1e-13);
    EXPECT_NEAR(p.v[1].x(), 2.0 * m1 / (m1 + m2) * 2.0, 1e-13);
    EXPECT_NEAR((p.r[1] - p.r[0]).norm(), 1.25, 1e-13);
}

TEST(TwoSpheres, ObliqueCollision) {
    // Impact parameter 0.6 (contact distance 1): at contact n = (0.8, 0.6, 0). Equal masses: the
    // struck sphere leaves along n with the normal part, the striker keeps the tangential part.
    const double v = 1.5;
    Packing p = test::two_spheres({2, 5, 5}, {v, 0, 0}, 0.5, {5, 5.6, 5}, {0, 0, 0}, 0.5);
    EventDriven sim(p);
    sim.advance(kInf, 1);
    const double t_contact = (3.0 - 0.8) / v;
    EXPECT_NEAR(sim.time(), t_contact, 1e-14);
    sim.write_to(p);
    const Vec3 n(0.8, 0.6, 0.0);
    const Vec3 vin(v, 0, 0);
    EXPECT_NEAR((p.v[1] - vin.dot(n) * n).norm(), 0.0, 1e-14);
    EXPECT_NEAR((p.v[0] - (vin - vin.dot(n) * n)).norm(), 0.0, 1e-14);
    EXPECT_NEAR(p.v[0].dot(p.v[1]), 0.0, 1e-14); // equal masses leave at right angles
}

TEST(TwoSpheres, AcrossThePeriodicFace) {
    // Same head-on collision through the face x = 0 / x = L.
    Packing p = test::two_spheres({9.5, 5, 5}, {1, 0, 0}, 0.5, {1.5, 5, 5}, {-1, 0, 0}, 0.5);
    EventDriven sim(p);
    sim.advance(kInf, 1);
    EXPECT_NEAR(sim.time(), 0.5, 1e-14);
    sim.write_to(p);
    EXPECT_NEAR(p.v[0].x(), -1.0, 1e-14);
    EXPECT_NEAR(p.cell.branch(p.r[0], p.r[1]).norm(), 1.0, 1e-13);
}

TEST(SmallCell, ThirtyTwoSpheresConserveEnergy) {
    // n = 32 at 0.70: the cell (2.91 a) is too small for two grid cells of the default
    // bounding diameter (1.5 a); the skin shrinks to 0.45.
    Packing p = fcc_lattice(2, 0.70, 1.0, 12);
    const double ke0 = kinetic(p);
    EventDriven sim(p);
    sim.advance(kInf, 20000);
    sim.write_to(p);
    EXPECT_NEAR(kinetic(p) / ke0, 1.0, 1e-12);
    EXPECT_LT(max_relative_overlap(p), 1e-10);
}

TEST(TwoSpheres, AtRestNothingHappens) {
    Packing p = test::two_spheres({4, 5, 5}, {0, 0, 0}, 0.5, {6, 5, 5}, {0, 0, 0}, 0.5);
    EventDriven sim(p);
    EXPECT_EQ(sim.advance(kInf, 10), 0u);
    sim.write_to(p);
    EXPECT_EQ(p.r[0], Vec3(4, 5, 5));
    EXPECT_EQ(sim.advance(2.0, 10), 0u);
    EXPECT_DOUBLE_EQ(sim.time(), 2.0);
}

TEST(BondOrder, PerfectFcc) {
    const Packing p = fcc_lattice(4, 0.45, 1.0, 1);
    EXPECT_NEAR(global_bond_order(p, 6, 1.4), 0.574524, 1e-6);
    EXPECT_NEAR(global_bond_order(p, 4, 1.4), 0.190941, 1e-6);
}

TEST(Conservation, MillionCollisionsAtPhi045) {
    Packing p = fcc_lattice(10, 0.45, 1.0, 11); // n = 4000
    const double ke0 = kinetic(p);
    const Vec3 P0 = momentum(p);
    EventDriven sim(p);
    double worst = -1.0;
    for (int chunk = 0; chunk < 5; ++chunk) {
        sim.advance(kInf, 200000);
        sim.write_to(p);
        worst = std::max(worst, max_relative_overlap(p));
    }
    const EventStats& st = sim.stats();
    EXPECT_EQ(st.collisions, 1000000u);
    EXPECT_LT(worst, 1e-10) << "overlap";
    EXPECT_NEAR(kinetic(p) / ke0, 1.0, 1e-11);
    const double p_scale = std::sqrt(2.0 * ke0 * static_cast<double>(p.size())); // sum m|v|
    EXPECT_LT((momentum(p) - P0).norm(), 1e-12 * p_scale);
    // Equation of state of the (melted) fluid: Z against Carnahan-Starling (9.38 at 0.45).
    const double Z = 1.0 + st.virial / (2.0 * st.ke_time);
    std::printf("[ edmd ] 1e6 collisions at Phi 0.45: Z = %.4f (CS %.4f), worst overlap %.2e, "
                "neighbour updates/collision %.3f, stale/collision %.3f\n",
                Z, carnahan_starling(0.45), worst, static_cast<double>(st.neighbour_updates) / 1e6,
                static_cast<double>(st.stale_events) / 1e6);
    EXPECT_NEAR(Z, carnahan_starling(0.45), 0.03 * carnahan_starling(0.45));
    EXPECT_GT(st.clock_resets, 0u);
}

TEST(Growth, GrowingSpheresAlwaysSeparatePolydisperse) {
    // Bidisperse radii 0.5 / 0.6 on a dilute lattice, LS at a fast rate to Phi = 0.55.
    Packing p = fcc_lattice(5, 0.35, 1.0, 5);
    std::mt19937_64 rng(3);
    for (auto& R : p.R)
        R = (rng() % 2) ? 0.6 * 0.9 : 0.5 * 0.9;
    ASSERT_FALSE(has_overlap(p));
    GrowOptions o;
    o.gamma = 0.05;
    o.target_phi = 0.55;
    const std::vector<double> R0 = p.R;
    const GrowResult g = grow(p, o);
    EXPECT_TRUE(g.reached_target);
    EXPECT_NEAR(g.phi, 0.55, 1e-9);
    EXPECT_NEAR(p.phi(), 0.55, 1e-9);
    EXPECT_GE(g.min_separation_speed, -1e-12) << "a growing pair left approaching";
    EXPECT_LT(max_relative_overlap(p), 1e-10);
    for (std::size_t i = 0; i < p.size(); ++i)
        EXPECT_DOUBLE_EQ(p.R[i], R0[i]);
}

TEST(Growth, GridWidensWhenGrowthOutrunsIt) {
    // Cells sized for the starting diameter; growing from 0.30 to 0.50 (diameter x 1.19) must
    // widen the grid of bounding spheres on the way, without losing a collision.
    Packing p = fcc_lattice(5, 0.30, 1.0, 9);
    EventDriven sim(p);
    sim.set_growth_rate(0.05 * std::sqrt(3.0));
    const std::uint64_t rebuilds = sim.stats().full_rebuilds;
    sim.advance(sim.time_to_solid_fraction(0.50), std::numeric_limits<std::uint64_t>::max());
    EXPECT_NEAR(sim.solid_fraction(), 0.50, 1e-12);
    sim.write_to(p);
    EXPECT_NEAR(p.phi(), 0.50, 1e-12);
    EXPECT_GT(sim.stats().full_rebuilds, rebuilds);
    EXPECT_GT(sim.stats().collisions, 1000u);
    EXPECT_GE(sim.stats().min_separation_speed, -1e-12);
    EXPECT_LT(max_relative_overlap(p), 1e-10);
}

TEST(Growth, FastLubachevskyStillingerJamsNearRcp) {
    // n = 500 melted at 0.45, then LS with a fast rate (gamma = 0.03, three times the paper's)
    // until the reduced pressure diverges. Measured: Phi_J = 0.634 (gamma = 0.01 gives 0.641,
    // gamma = 0.1 already 0.613: too fast a compression jams early).
    Packing p = fcc_lattice(5, 0.45, 1.0, 21);
    MeltOptions mo;
    mo.q6_liquid = 0.08; // the liquid level for n = 500 (~2500 bonds) is ~0.02-0.04
    const MeltResult m = melt(p, mo);
    ASSERT_TRUE(m.melted);
    GrowOptions o;
    o.gamma = 0.03;
    o.target_phi = 0.7;
    o.max_reduced_pressure = 1e6;
    const GrowResult g = grow(p, o);
    std::printf("[ edmd ] LS gamma = 0.03, n = 500: jammed at Phi = %.5f, Z = %.3g after %.1f "
                "collisions/sphere (melt took %.1f, Q6 %.3f)\n",
                g.phi, g.reduced_pressure, g.collisions_per_sphere, m.collisions_per_sphere, m.q6);
    EXPECT_TRUE(g.jammed);
    EXPECT_GT(g.phi, 0.62);
    EXPECT_LT(g.phi, 0.66);
    EXPECT_GE(g.min_separation_speed, -1e-12);
    EXPECT_LT(max_relative_overlap(p), 1e-10);
    // Free-volume limit near jamming: Z ~ 3 / (1 - Phi/Phi_J), so Z has truly diverged.
    EXPECT_GT(g.reduced_pressure, 1e6);
}

TEST(Melt, FccAt045MeltsForN4000) {
    Packing p = fcc_lattice(10, 0.45, 1.0, 4);
    const MeltResult m = melt(p);
    std::printf("[ edmd ] melt n = 4000: Q6 %.4f -> %.4f after %.1f collisions/sphere, Z = %.3f, "
                "mean free time %.4f tau\n",
                m.q6_initial, m.q6, m.collisions_per_sphere, m.last.reduced_pressure,
                m.last.mean_free_time);
    EXPECT_NEAR(m.q6_initial, 0.574524, 1e-6);
    EXPECT_TRUE(m.melted);
    EXPECT_LT(m.q6, 0.05);
    EXPECT_LT(max_relative_overlap(p), 1e-10);
}

TEST(Stages, MixCountsCollisionsAndDrawsVelocities) {
    Packing p = fcc_lattice(5, 0.45, 1.0, 8);
    to_md(p);
    EXPECT_EQ(kinetic(p), 0.0);
    const MixResult r = mix(p, 50.0, 99);
    EXPECT_TRUE(r.drew_velocities);
    EXPECT_NEAR(r.run.collisions_per_sphere, 50.0, 0.01);
    EXPECT_GT(kinetic(p), 0.0);
}

TEST(Stages, ExpandAndHandOver) {
    Packing p = fcc_lattice(4, 0.74048, 1.0, 8); // nearest neighbours just apart
    const double phi0 = p.phi();
    // Fake an MD packing: spheres overlapping by 1e-4 a, with contacts and spin.
    for (auto& R : p.R)
        R *= 1.0 + 1e-4;
    ContactState c;
    c.i = 0;
    c.j = 1;
    c.N = 1.0;
    c.h = 1e-4;
    p.contacts.push_back(c);
    p.omega.assign(p.size(), Vec3(1, 2, 3));
    Packing q = p;
    EXPECT_THROW(from_md(p, 1.00001, 1.0, 1), std::invalid_argument);
    from_md(q, 1.005, 1.0, 1);
    EXPECT_NEAR(q.phi(), phi0 * std::pow(1.0 + 1e-4, 3) / std::pow(1.005, 3), 1e-12);
    EXPECT_TRUE(q.contacts.empty());
    EXPECT_EQ(q.omega[3], Vec3::Zero());
    EXPECT_NEAR(2.0 * kinetic(q) / (3.0 * (q.size() - 1)), 1.0, 1e-12);
    to_md(q);
    EXPECT_EQ(kinetic(q), 0.0);
    const Vec3 L = q.cell.L, r5 = q.r[5];
    expand(q, 2.0);
    EXPECT_NEAR((q.cell.L - 2.0 * L).norm(), 0.0, 1e-12);
    EXPECT_NEAR((q.r[5] - 2.0 * r5).norm(), 0.0, 1e-12);
}

TEST(TwoSpheres, ObliqueUnequalRadiiAndMasses) {
    // R1 = 0.3 (m1 = 8 R^3 = 0.216) moving at v along x hits R2 = 0.7 (m2 = 2.744) at rest with
    // impact parameter b = 0.6 (contact distance s = 1): at contact n = (sqrt(s^2 - b^2), b)/s
    // = (0.8, 0.6, 0), reached after (3 - 0.8)/v. The impulse J = 2 m1 m2/(m1 + m2) v.n along n
    // conserves momentum and energy; the contact point lies at R1 from the first centre along n.
    const double v = 1.3, R1 = 0.3, R2 = 0.7;
    Packing p = test::two_spheres({2, 5, 5}, {v, 0, 0}, R1, {5, 5.6, 5}, {0, 0, 0}, R2);
    const double m1 = 8 * R1 * R1 * R1, m2 = 8 * R2 * R2 * R2;
    const Vec3 P0 = momentum(p);
    const double K0 = kinetic(p);
    EventDriven sim(p);
    sim.advance(kInf, 1);
    EXPECT_EQ(sim.stats().collisions, 1u);
    EXPECT_NEAR(sim.time(), (3.0 - 0.8) / v, 1e-14);
    sim.write_to(p);
    const Vec3 n(0.8, 0.6, 0.0);
    const Vec3 d = p.cell.branch(p.r[0], p.r[1]);
    EXPECT_NEAR((d - (R1 + R2) * n).norm(), 0.0, 1e-13) << "centres at contact along n";
    const Vec3 contact = p.r[0] + R1 * d.normalized();
    EXPECT_NEAR((contact - (p.r[1] - R2 * n)).norm(), 0.0, 1e-13) << "one contact point";
    const double J = 2.0 * m1 * m2 / (m1 + m2) * v * n.x();
    EXPECT_NEAR((p.v[1] - J / m2 * n).norm(), 0.0, 1e-13);
    EXPECT_NEAR((p.v[0] - (Vec3(v, 0, 0) - J / m1 * n)).norm(), 0.0, 1e-13);
    EXPECT_NEAR((momentum(p) - P0).norm(), 0.0, 1e-14);
    EXPECT_NEAR(kinetic(p) / K0, 1.0, 1e-14);
}

TEST(Conservation, BidisperseGasNoOverlapEnergyConserved) {
    // 400 spheres, 50:50 diameters 1/1.2 and 1.4/1.2, placed at random at Phi = 0.2, grown to
    // 0.50 and run for 200 collisions per sphere at fixed volume: the kinetic energy and the
    // momentum stay, no pair overlaps, the diameters keep their ratio after the growth.
    SizeDistribution d;
    d.kind = "bidisperse";
    const std::vector<double> diam = draw_diameters(d, 400, 3);
    Packing p = random_gas(diam, 0.2, 1.0, 3);
    ASSERT_LT(max_relative_overlap(p), 1e-12);
    GrowOptions o;
    o.gamma = 0.05;
    o.target_phi = 0.50;
    const GrowResult g = grow(p, o);
    ASSERT_TRUE(g.reached_target);
    for (std::size_t i = 0; i < p.size(); ++i)
        EXPECT_DOUBLE_EQ(2.0 * p.R[i], diam[i]);
    const double K0 = kinetic(p);
    const Vec3 P0 = momentum(p);
    EventDriven sim(p);
    sim.advance(kInf, 200 * 400);
    sim.write_to(p);
    EXPECT_EQ(sim.stats().collisions, 200u * 400u);
    EXPECT_NEAR(kinetic(p) / K0, 1.0, 1e-11);
    EXPECT_NEAR((momentum(p) - P0).norm(), 0.0, 1e-10);
    EXPECT_LT(max_relative_overlap(p), 1e-10);
    EXPECT_NEAR(p.phi(), 0.50, 1e-9);
}
