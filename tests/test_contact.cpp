// Analytic two-sphere tests of the contact law (MODEL.md section 2), through the kernel and the
// engine.
#include "contact/hertz_mindlin.hpp"
#include "contact/overlaps.hpp"
#include "fixtures.hpp"
#include "md/engine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace granpack;

namespace {

struct Collision {
    double peak_force = 0.0;
    double duration = 0.0;
    double restitution = 0.0;
};

/// Run a head-on collision in the engine with dt = t_Hertz / steps_per_contact.
Collision collide(double v0, double kappa, double zeta, int steps_per_contact = 4000) {
    // Two equal spheres 1e-9 a apart on the x axis of a large fixed cell, approaching at v0.
    Packing p = test::head_on_pair(1e-9, v0, kappa, 0.0, zeta);
    const double k = p.material.Et() / 3.0; // N = k h^1.5 for a = 1
    const double meff = 0.5;
    const double hmax = std::pow(1.25 * meff * v0 * v0 / k, 0.4);
    const double tc = 2.943 * hmax / v0;
    md::Options o;
    o.stress_control = false;
    o.dt = tc / steps_per_contact;
    o.skin = 0.5;
    md::Engine e(p, o);
    Collision c;
    bool in = false;
    double t_in = 0.0;
    for (int s = 0; s < 20 * steps_per_contact; ++s) {
        e.step();
        const double F = e.force()[1].x();
        const bool touching = (p.r[1] - p.r[0]).norm() < 1.0;
        if (touching && !in) {
            in = true;
            t_in = p.time;
        }
        c.peak_force = std::max(c.peak_force, F); // sphere 1 is pushed along +x
        if (in && !touching) {
            c.duration = p.time - t_in;
            break;
        }
    }
    c.restitution = (p.v[1].x() - p.v[0].x()) / v0;
    return c;
}

/// Independent reference: the 1-D equation m_eff h'' = -k h^1.5 - alpha(h) h' with
/// alpha = 2 zeta sqrt(m_eff K_N(h)), K_N = 1.5 k h^0.5, by classical RK4 with a tiny step,
/// until h returns to 0. Returns the restitution coefficient.
double restitution_reference(double zeta, double v0, double k) {
    const double meff = 0.5;
    auto acc = [&](double h, double hd) {
        const double hp = std::max(h, 0.0);
        const double kn = 1.5 * k * std::sqrt(hp);
        return (-k * hp * std::sqrt(hp) - 2.0 * zeta * std::sqrt(meff * kn) * hd) / meff;
    };
    const double hmax = std::pow(1.25 * meff * v0 * v0 / k, 0.4);
    const double dt = 2.943 * hmax / v0 / 200000.0;
    double h = 0.0, hd = v0;
    for (long s = 0; s < 100000000; ++s) {
        const double k1h = hd, k1v = acc(h, hd);
        const double k2h = hd + 0.5 * dt * k1v, k2v = acc(h + 0.5 * dt * k1h, hd + 0.5 * dt * k1v);
        const double k3h = hd + 0.5 * dt * k2v, k3v = acc(h + 0.5 * dt * k2h, hd + 0.5 * dt * k2v);
        const double k4h = hd + dt * k3v, k4v = acc(h + dt * k3h, hd + dt * k3v);
        const double hn = h + dt / 6.0 * (k1h + 2 * k2h + 2 * k3h + k4h);
        const double hdn = hd + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
        if (hn <= 0.0 && s > 10) {
            // Linear interpolation of the exit velocity to h = 0.
            const double f = h / (h - hn);
            return -(hd + f * (hdn - hd)) / v0;
        }
        h = hn;
        hd = hdn;
        if (hd <= 0.0 && h < 1e-3 * hmax && hd > -1e-9 * v0) return 0.0; // stuck
    }
    return std::numeric_limits<double>::quiet_NaN();
}

} // namespace

TEST(HertzCollision, PeakForceAndDurationMatchHertzSolution) {
    // Hertz: h_max = (5 m_eff v0^2 / (4 k))^(2/5), N_max = k h_max^1.5,
    // t_c = 2.9432 h_max / v0 (Landau & Lifshitz).
    for (double v0 : {0.01, 1.0}) {
        const double kappa = 39000.0;
        const double k = std::pow(kappa, 1.5) / 3.0;
        const double hmax = std::pow(1.25 * 0.5 * v0 * v0 / k, 0.4);
        const Collision c = collide(v0, kappa, 0.0);
        EXPECT_NEAR(c.peak_force / (k * std::pow(hmax, 1.5)), 1.0, 1e-4) << "v0 = " << v0;
        EXPECT_NEAR(c.duration / (2.9432 * hmax / v0), 1.0, 2e-3) << "v0 = " << v0;
        EXPECT_NEAR(c.restitution, 1.0, 1e-6) << "elastic collision loses energy";
    }
}

TEST(HertzCollision, RestitutionAgainstIndependentIntegration) {
    const double kappa = 39000.0;
    const double k = std::pow(kappa, 1.5) / 3.0;
    double previous = 1.0;
    for (double zeta : {0.05, 0.2, 0.5, 0.98}) {
        const double ref = restitution_reference(zeta, 1.0, k);
        const Collision c = collide(1.0, kappa, zeta);
        std::printf("zeta = %.3f  e(engine) = %.6f  e(RK4) = %.6f\n", zeta, c.restitution, ref);
        EXPECT_NEAR(c.restitution, ref, 2e-3) << "zeta = " << zeta;
        EXPECT_LT(c.restitution, previous) << "restitution must fall as zeta grows";
        previous = c.restitution;
    }
}

TEST(HertzCollision, RestitutionIndependentOfImpactVelocity) {
    // alpha ~ h^(1/4) makes the damped Hertz equation scale-free: e depends on zeta only.
    for (double zeta : {0.1, 0.5}) {
        const double e_ref = collide(1.0, 39000.0, zeta).restitution;
        for (double v0 : {0.01, 0.1, 10.0}) {
            const double e = collide(v0, 39000.0, zeta).restitution;
            EXPECT_NEAR(e, e_ref, 2e-3) << "zeta = " << zeta << " v0 = " << v0;
        }
    }
}

namespace {

contact::PairState static_pair(double h, const Vec3& n, const Vec3& vt) {
    contact::PairState s;
    s.d = (1.0 - h) * n;
    s.vrel = vt;
    s.omega_i = s.omega_j = Vec3::Zero();
    s.Ri = s.Rj = 0.5;
    s.meff = 0.5;
    s.sqrt_Rstar = 0.5;
    return s;
}

} // namespace

TEST(TangentialSpring, RampThenCoulombSliding) {
    Material m;
    m.kappa = 39000.0;
    m.mu = 0.3;
    m.zeta = 0.0;
    const contact::Law law = contact::Law::from(m);
    const double h = 1e-4;
    const Vec3 n(0, 0, 1);
    const double dt = 1e-4, vt = 0.01; // j slides along +x relative to i
    const contact::PairState s = static_pair(h, n, Vec3(vt, 0, 0));
    contact::History hist;
    const double N = law.normal_force(h, 0.25);
    const double KT = law.kt_ratio * law.normal_stiffness(h, 0.25);
    bool slid = false;
    for (int step = 1; step <= 4000; ++step) {
        const contact::Force f = contact::evaluate(law, s, dt, hist);
        const double u = vt * dt * step;
        const double elastic = KT * u;
        // T is the force by i on j: it opposes j's motion relative to i.
        if (elastic < m.mu * N) {
            EXPECT_NEAR(-f.F.x(), elastic, 1e-9 * elastic) << "step " << step;
        } else {
            slid = true;
            EXPECT_NEAR(hist.T.norm(), m.mu * N, 1e-12 * N);
        }
        EXPECT_NEAR(f.F.z(), N, 1e-9 * N);
    }
    EXPECT_TRUE(slid) << "the ramp should reach the Coulomb limit";

    m.mu = Material::infinite_mu();
    const contact::Law stick = contact::Law::from(m);
    contact::History h2;
    contact::Force f;
    for (int step = 1; step <= 4000; ++step)
        f = contact::evaluate(stick, s, dt, h2);
    EXPECT_NEAR(-f.F.x(), KT * vt * dt * 4000, 1e-9 * KT * vt * dt * 4000)
        << "mu = infinity never slides";
    EXPECT_GT(-f.F.x(), 3.0 * 0.3 * N);

    m.mu = 0.0;
    const contact::Law smooth = contact::Law::from(m);
    contact::History h3;
    f = contact::evaluate(smooth, s, dt, h3);
    EXPECT_EQ(f.F.x(), 0.0) << "mu = 0 carries no tangential force";
}

TEST(TangentialSpring, WaltonRuleNeverCreatesEnergy) {
    // Cycles of loading and unloading at fixed tangential displacement, and mixed with
    // tangential motion: the work done on the contact must cover its stored energy.
    Material m;
    m.kappa = 39000.0;
    m.mu = 0.3;
    m.zeta = 0.0;
    const contact::Law law = contact::Law::from(m);
    const Vec3 n(0, 0, 1);
    const double dt = 1e-3;
    for (int mode = 0; mode < 2; ++mode) {
        contact::History hist;
        double work = 0.0;
        double h = 2e-4;
        double u = 0.0;
        auto step = [&](double dh, double du) {
            // Midpoint work: force before and after the increment.
            contact::PairState s0 = static_pair(h, n, Vec3::Zero());
            const Vec3 f0 =
                hist.h > 0 ? (law.normal_force(h, 0.25) * n + hist.T).eval() : Vec3::Zero().eval();
            h += dh;
            u += du;
            contact::PairState s1 = static_pair(h, n, Vec3(-du / dt, 0, 0));
            (void)s0;
            const contact::Force f1 = contact::evaluate(law, s1, dt, hist);
            // Displacement of j relative to i: -dh along n, -du along x.
            const Vec3 disp(-du, 0, -dh);
            work -= 0.5 * (f0 + f1.F).dot(disp); // work done on the contact by the spheres
        };
        // Tangential loading to 80 % of mu N.
        const double KT = law.kt_ratio * law.normal_stiffness(h, 0.25);
        const double target = 0.8 * 0.3 * law.normal_force(h, 0.25) / KT;
        for (int s = 0; s < 200; ++s)
            step(0.0, target / 200);
        const double w0 = law.energy(h, 0.25, hist.T.squaredNorm());
        const double work0 = work;
        for (int cycle = 0; cycle < 5; ++cycle) {
            for (int s = 0; s < 100; ++s)
                step(-1.5e-6, mode ? 2e-8 * std::sin(s) : 0.0);
            for (int s = 0; s < 100; ++s)
                step(+1.5e-6, mode ? -2e-8 * std::sin(s) : 0.0);
        }
        const double w1 = law.energy(h, 0.25, hist.T.squaredNorm());
        const double given_back = w0 - w1; // energy the contact released
        const double work_by_contact = -(work - work0);
        EXPECT_LE(work_by_contact, given_back + 1e-9 * w0)
            << "mode " << mode << ": the contact gave back more than it stored";
        EXPECT_LE(w1, w0 * (1.0 + 1e-12)) << "mode " << mode;
    }
}

TEST(TangentialSpring, WithoutWaltonUnloadingKeepsT) {
    // Load tangentially at fixed h, then reduce h: the paper's law scales T by
    // sqrt(h / h_old) (K_T ~ sqrt h), the variant without Walton keeps it.
    Material m;
    m.kappa = 39000.0;
    m.mu = Material::infinite_mu();
    m.zeta = 0.0;
    const Vec3 n(0, 0, 1);
    const double dt = 1e-4;
    for (bool walton : {true, false}) {
        m.walton = walton;
        const contact::Law law = contact::Law::from(m);
        contact::History hist;
        for (int k = 0; k < 50; ++k)
            contact::evaluate(law, static_pair(2e-4, n, Vec3(0.01, 0, 0)), dt, hist);
        const double T0 = hist.T.norm();
        contact::evaluate(law, static_pair(1e-4, n, Vec3::Zero()), dt, hist);
        const double expected = walton ? T0 * std::sqrt(0.5) : T0;
        EXPECT_NEAR(hist.T.norm(), expected, 1e-12 * T0) << "walton " << walton;
    }
}

TEST(TangentialSpring, CoulombOnTheTotalNormalForceVariant) {
    // Sliding while the spheres approach at speed hdot: the bound is mu N_el in the paper's
    // law, mu (N_el + alpha hdot) in the variant, and zero when the total force is tensile.
    Material m;
    m.kappa = 39000.0;
    m.mu = 0.3;
    m.zeta = 0.5;
    const Vec3 n(0, 0, 1);
    const double h = 1e-4, dt = 1e-4;
    for (double hdot : {0.02, -0.05}) {
        for (bool total : {false, true}) {
            m.coulomb_total = total;
            const contact::Law law = contact::Law::from(m);
            contact::History hist;
            contact::PairState s = static_pair(h, n, Vec3(1.0, 0, 0)); // slides at once
            s.vrel.z() = -hdot;                                        // j moves towards i: h grows
            const contact::Force f = contact::evaluate(law, s, dt, hist);
            const double N = f.F.dot(n);
            const double bound = total ? 0.3 * std::max(N, 0.0) : 0.3 * f.N_elastic;
            EXPECT_NEAR(hist.T.norm(), bound, 1e-12 * f.N_elastic)
                << "hdot " << hdot << " total " << total;
            if (total && hdot < 0.0) {
                EXPECT_LT(N, 0.0) << "the viscous pull must exceed the elastic push here";
            }
        }
    }
}

TEST(Objectivity, ProjectedTransportLosesTUnderRotation) {
    // The variant that projects T instead of turning it: under a rigid rotation of the pair
    // |T| decays (the paper's transport keeps it: RigidRotationKeepsForcesAndTurnsT).
    Material m;
    m.kappa = 39000.0;
    m.mu = Material::infinite_mu();
    m.zeta = 0.0;
    m.rotate_T = false;
    const contact::Law law = contact::Law::from(m);
    const double h = 1e-4, dt = 1e-4;
    const Vec3 n0(1, 0, 0), Omega(0, 0, 10.0);
    contact::History hist;
    contact::PairState s = static_pair(h, n0, Vec3(0, 0, 0.05));
    for (int k = 0; k < 100; ++k)
        contact::evaluate(law, s, dt, hist);
    const double T0 = hist.T.norm();
    ASSERT_GT(T0, 0.0);
    const Vec3 T_start = hist.T;
    // A T along z (the rotation axis) stays tangent; a second contact is loaded along y.
    contact::History h2;
    s.vrel = Vec3(0, 0.05, 0);
    for (int k = 0; k < 100; ++k)
        contact::evaluate(law, s, dt, h2);
    const double Ty = h2.T.norm();
    const int steps = 10000; // 10 rad
    for (int k = 1; k <= steps; ++k) {
        const Eigen::AngleAxisd rot(Omega.norm() * dt * k, Omega.normalized());
        s.d = rot * ((1.0 - h) * n0);
        s.vrel = Omega.cross(s.d);
        s.omega_i = s.omega_j = Omega;
        contact::evaluate(law, s, dt, hist);
        contact::evaluate(law, s, dt, h2);
    }
    EXPECT_NEAR(hist.T.norm(), T0, 1e-9 * T0) << "T along the rotation axis is not touched";
    EXPECT_NEAR(hist.T.dot(T_start), T0 * T0, 1e-9 * T0 * T0);
    // Each step projects away the fraction 1 - cos(Omega dt) of T: |T| -> |T| cos^N(Omega dt),
    // and the rolling part of the relative velocity is zero for a rigid rotation.
    const double expected = Ty * std::pow(std::cos(Omega.norm() * dt), steps);
    EXPECT_NEAR(h2.T.norm(), expected, 1e-9 * Ty) << "projected T decays under rotation";
    EXPECT_LT(h2.T.norm(), Ty * (1.0 - 1e-3));
}

TEST(Objectivity, RigidRotationKeepsForcesAndTurnsT) {
    Material m;
    m.kappa = 39000.0;
    m.mu = Material::infinite_mu();
    m.zeta = 0.5;
    const contact::Law law = contact::Law::from(m);
    const double h = 1e-4;
    const Vec3 Omega = Vec3(0.3, -0.7, 0.5);
    const double dt = 1e-4;
    const Vec3 n0 = Vec3(1, 2, 3).normalized();
    contact::History hist;
    // Load tangentially first (sticking), without rotation.
    Vec3 vt = Vec3(1, 0, 0) - Vec3(1, 0, 0).dot(n0) * n0;
    vt *= 0.05;
    contact::PairState s = static_pair(h, n0, vt);
    for (int k = 0; k < 100; ++k)
        contact::evaluate(law, s, dt, hist);
    s.vrel.setZero();
    const contact::Force f0 = contact::evaluate(law, s, dt, hist);
    const Vec3 T0 = hist.T;
    const double N0 = f0.N_elastic;
    ASSERT_GT(T0.norm(), 0.0);
    // Rigid rotation of the pair about its midpoint at angular velocity Omega.
    const int steps = 20000;
    for (int k = 1; k <= steps; ++k) {
        const Eigen::AngleAxisd rot(Omega.norm() * dt * k, Omega.normalized());
        s.d = rot * ((1.0 - h) * n0);
        s.vrel = Omega.cross(s.d);
        s.omega_i = s.omega_j = Omega;
        const contact::Force f = contact::evaluate(law, s, dt, hist);
        ASSERT_NEAR(f.N_elastic, N0, 1e-10 * N0);
        ASSERT_NEAR(hist.T.norm(), T0.norm(), 1e-10 * T0.norm()) << "step " << k;
    }
    const Eigen::AngleAxisd total(Omega.norm() * dt * steps, Omega.normalized());
    const Vec3 expected = total * T0;
    std::printf("rotated by %.3f rad: |T - R T0| / |T0| = %.3e\n", Omega.norm() * dt * steps,
                (hist.T - expected).norm() / T0.norm());
    EXPECT_LT((hist.T - expected).norm(), 1e-6 * T0.norm()) << "T must turn with the pair";
}

TEST(ContactsFromOverlaps, CompressedFccAndASmallCell) {
    // fcc with nearest neighbours 1 - h apart: 12 contacts per sphere, Hertz forces of h,
    // sorted by (i, j), normals from i to j's nearest image.
    const double h = 2e-3;
    const Packing p = test::compressed_fcc(3, h);
    ASSERT_EQ(p.contacts.size(), 6 * p.size());
    const contact::Law law = contact::Law::from(p.material);
    for (std::size_t k = 0; k < p.contacts.size(); ++k) {
        const auto& c = p.contacts[k];
        EXPECT_LT(c.i, c.j);
        if (k > 0) {
            const auto& b = p.contacts[k - 1];
            EXPECT_TRUE(b.i < c.i || (b.i == c.i && b.j < c.j));
        }
        EXPECT_NEAR(c.h, h, 1e-12);
        EXPECT_NEAR(c.N, law.normal_force(h, 0.25), 1e-9 * c.N);
        EXPECT_NEAR((c.n - p.cell.branch(p.r[c.i], p.r[c.j]).normalized()).norm(), 0.0, 1e-12);
        EXPECT_EQ(c.T, Vec3::Zero());
    }
    // A cell smaller than two contact distances (1.5 a): two spheres overlapping across the
    // face, one far one, found by the all-pairs fallback at the nearest image.
    Packing s;
    s.cell.L = Vec3(1.5, 1.5, 1.5);
    s.r = {Vec3(0.05, 0.7, 0.7), Vec3(1.0, 0.7, 0.7), Vec3(0.5, 0.0, 0.0)};
    s.R = {0.5, 0.5, 0.1};
    contact::contacts_from_overlaps(s);
    ASSERT_EQ(s.contacts.size(), 1u);
    EXPECT_EQ(s.contacts[0].i, 0);
    EXPECT_EQ(s.contacts[0].j, 1);
    EXPECT_NEAR(s.contacts[0].h, 0.45, 1e-12); // distance 0.55 through the face
    EXPECT_NEAR((s.contacts[0].n - Vec3(-1.0, 0.0, 0.0)).norm(), 0.0, 1e-12);
}

TEST(UnequalSpheres, HertzForceOfTheReducedRadiusAndLeverArms) {
    // Spheres of radii 0.3 and 0.7 (R* = 0.21) overlapping by h, then sheared: the normal force
    // is Hertz's with R*, the contact point sits at R - h/2 from each centre, so the torques
    // on the two spheres are the lever arms times the same -n x F, and the pair's angular
    // momentum balance torque_i + torque_j + d x F = 0 holds. Relabelling i <-> j reverses F.
    Material m;
    m.mu = Material::infinite_mu();
    m.zeta = 0.0;
    const contact::Law law = contact::Law::from(m);
    const double Ri = 0.3, Rj = 0.7, h = 2e-3;
    const Vec3 n = Vec3(1.0, 2.0, 2.0) / 3.0;
    auto state = [&](double a, double b, const Vec3& normal, const Vec3& v) {
        contact::PairState s{};
        s.d = (a + b - h) * normal;
        s.vrel = v;
        s.Ri = a;
        s.Rj = b;
        s.meff = 1.0;
        s.sqrt_Rstar = std::sqrt(contact::Law::reduced_radius(a, b));
        return s;
    };
    const Vec3 shear = Vec3(2.0, -1.0, 0.0) * 1e-5; // perpendicular to n
    contact::History hij{}, hji{};
    contact::evaluate(law, state(Ri, Rj, n, Vec3::Zero()), 1e-3, hij);
    contact::evaluate(law, state(Rj, Ri, -n, Vec3::Zero()), 1e-3, hji);
    const contact::Force f = contact::evaluate(law, state(Ri, Rj, n, shear), 1.0, hij);
    const contact::Force g = contact::evaluate(law, state(Rj, Ri, -n, -shear), 1.0, hji);
    const double Nh = 2.0 / 3.0 * m.Et() * std::sqrt(0.21) * h * std::sqrt(h);
    EXPECT_NEAR(f.N_elastic, Nh, 1e-12 * Nh);
    EXPECT_NEAR(f.F.dot(n), Nh, 1e-9 * Nh);
    const Vec3 T = f.F - f.F.dot(n) * n;
    ASSERT_GT(T.norm(), 1e-3 * Nh); // the shear loaded the tangential spring
    const double ai = contact::lever_arm(Ri, h), aj = contact::lever_arm(Rj, h);
    const Vec3 nxF = n.cross(f.F);
    EXPECT_NEAR((f.torque_i + ai * nxF).norm(), 0.0, 1e-12 * Nh);
    EXPECT_NEAR((f.torque_j + aj * nxF).norm(), 0.0, 1e-12 * Nh);
    const Vec3 d = (Ri + Rj - h) * n;
    EXPECT_NEAR((f.torque_i + f.torque_j + d.cross(f.F)).norm(), 0.0, 1e-12 * Nh);
    EXPECT_NEAR((g.F + f.F).norm(), 0.0, 1e-12 * Nh);
    EXPECT_NEAR((g.torque_i - f.torque_j).norm(), 0.0, 1e-12 * Nh);
    EXPECT_NEAR((g.torque_j - f.torque_i).norm(), 0.0, 1e-12 * Nh);
}
