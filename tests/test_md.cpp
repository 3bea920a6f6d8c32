// Dynamics tests: conservation laws, the one stress routine, equilibrium under stress control,
// checkpoint and resume.
#include "analysis/backbone.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/overlaps.hpp"
#include "contact/stress.hpp"
#include "fixtures.hpp"
#include "geometry/lattice.hpp"
#include "geometry/renumber.hpp"
#include "io/packing_file.hpp"
#include "md/engine.hpp"
#include "md/equilibrium.hpp"
#include "md/integrate.hpp"
#include "protocol/recipe.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numeric>
#include <random>

using namespace granpack;

namespace {

/// Total energy: kinetic (at the mean of the two half-step velocities, i.e. at integer time)
/// plus the Hertz energy of every contact.
double total_energy(const Packing& p, const std::vector<Vec3>& v_prev) {
    const contact::Law law = contact::Law::from(p.material);
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3 vm = 0.5 * (p.v[i] + v_prev[i]);
        e += 0.5 * p.mass(i) * vm.squaredNorm();
    }
    for (const auto& c : p.contacts)
        e += law.energy(c.h, 0.25, c.T.squaredNorm());
    return e;
}

} // namespace

TEST(Dynamics, EnergyAndMomentumConservedInFixedCell) {
    // A compressed FCC crystal (every nearest-neighbour pair overlaps) shaken by random
    // velocities: dense, elastic, frictionless, undamped.
    Packing p = fcc_lattice(3, 0.74, 0.0, 7);
    const double squeeze = std::cbrt(0.74 / 0.752); // nearest neighbours now overlap
    p.cell.L *= squeeze;
    for (auto& r : p.r)
        r *= squeeze;
    p.material.kappa = 1000.0;
    p.material.mu = 0.0;
    p.material.zeta = 0.0;
    maxwell_velocities(p, 1e-3, 11);
    md::Options o;
    o.stress_control = false;
    o.dt_factor = 0.02;
    md::Engine e(p, o);
    std::vector<Vec3> vprev = p.v;
    const long steps = 100000;
    double e_first = 0.0, e_last = 0.0, e_ref = 0.0;
    const int window = 10000;
    Vec3 p0 = Vec3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i)
        p0 += p.mass(i) * p.v[i];
    for (long s = 0; s < steps; ++s) {
        vprev = p.v;
        e.step();
        if (s < window || s >= steps - window) {
            e.sync_contacts();
            const double E = total_energy(p, vprev);
            (s < window ? e_first : e_last) += E / window;
            if (s == 0) e_ref = E;
        }
    }
    ASSERT_GT(p.contacts.size(), 5 * p.size()) << "the system should be dense";
    const double drift = std::abs(e_last - e_first) / e_ref;
    std::printf("energy drift over %ld steps: %.3e (relative)\n", steps, drift);
    EXPECT_LT(drift, 1e-6);
    Vec3 p1 = Vec3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i)
        p1 += p.mass(i) * p.v[i];
    EXPECT_LT((p1 - p0).norm(), 1e-12) << "total momentum must be conserved";
}

TEST(Stress, SimpleCubicLatticeWithKnownOverlap) {
    // Simple cubic lattice of spacing b < 1: every sphere has 6 contacts with N = (Et/3) h^1.5,
    // h = 1 - b, so sigma_aa = N b / b^3 = N / b^2 and sigma_ab = 0.
    const int k = 4;
    const double b = 0.999;
    Packing p = test::simple_cubic(k, b);
    const std::size_t n = p.r.size();
    p.material.kappa = 39000.0;
    p.material.mu = 0.3;
    md::Options o;
    o.stress_control = false;
    o.dt = 1e-12;
    md::Engine e(p, o);
    e.step();
    e.sync_contacts();
    const double N = p.material.Et() / 3.0 * std::pow(1.0 - b, 1.5);
    ASSERT_EQ(p.contacts.size(), 3 * n);
    const contact::Stress from_file = contact::stress(p);
    const contact::Stress from_engine = e.last_stress();
    for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) {
            const double expect = a == c ? N / (b * b) : 0.0;
            EXPECT_NEAR(from_file.total()(a, c), expect, 1e-9 * N) << a << c;
            EXPECT_NEAR(from_engine.total()(a, c), expect, 1e-9 * N) << a << c;
        }
    // Kinetic part: sum m v v / Omega.
    p.v[0] = Vec3(0.1, 0.2, 0.0);
    const contact::Stress kin = contact::stress(p);
    EXPECT_NEAR(kin.kinetic(0, 1), 0.02 / p.cell.volume(), 1e-15);
}

namespace {

/// A small, soft, fast D: 108 frictional spheres compressed from the gas at I_max = 1e-2.
protocol::RecipeParams small_d(const protocol::Recipe& rec, std::uint64_t seed) {
    protocol::RecipeParams par = rec.params();
    par.n = 108;
    par.seed = seed;
    par.kappa = 5000.0;
    par.I_max = 1e-2;
    return par;
}

} // namespace

TEST(Equilibrium, CompressedGasReachesEveryCriterionWithinTheCap) {
    const protocol::Recipe rec = protocol::load_recipe("D");
    protocol::RecipeParams par = small_d(rec, 3);
    par.max_time = 4000.0;
    Packing p;
    const protocol::RecipeResult r = protocol::run_recipe(rec, par, p, {});
    for (const auto& c : r.report.criteria)
        EXPECT_LT(c.value, c.threshold) << c.name;
    EXPECT_LE(r.max_strain_rate, par.I_max * (1.0 + 1e-12)) << "strain-rate cap exceeded";
    EXPECT_GT(r.max_strain_rate, 0.5 * par.I_max) << "the cap should have been reached";
    const md::EquilibriumReport again = md::check_equilibrium(p);
    EXPECT_TRUE(again.all_met());
    EXPECT_GT(p.phi(), 0.5);
}

namespace {

/// Runs small D with `par` uninterrupted and from a checkpoint taken mid-equilibrate; expects
/// the same bits; returns the final packing.
Packing resume_matches(const protocol::RecipeParams& par, const std::string& tag) {
    const protocol::Recipe rec = protocol::load_recipe("D");
    const auto dir = std::filesystem::temp_directory_path() / ("granpack_test_ckpt_" + tag);
    std::filesystem::create_directories(dir);
    const std::string ckpt = (dir / "mid.h5").string();
    const std::string a = (dir / "a.h5").string(), b = (dir / "b.h5").string();

    // Uninterrupted run; keep the checkpoint written in the middle of equilibrate.
    protocol::Hooks hooks;
    int calls = 0;
    hooks.checkpoint_interval_s = 0.0; // at every check
    hooks.checkpoint = [&](const Packing& q) {
        if (q.progress.stage == 3 && q.progress.stage_steps >= 10000 && calls++ == 0)
            io::write_packing(ckpt, q);
    };
    Packing p;
    protocol::run_recipe(rec, par, p, hooks);
    io::write_packing(a, p);
    EXPECT_TRUE(std::filesystem::exists(ckpt)) << "no checkpoint was taken mid-run";
    if (!std::filesystem::exists(ckpt)) return p;

    Packing q = io::read_packing(ckpt);
    EXPECT_EQ(q.progress.stage, 3);
    EXPECT_EQ(q.material.walton, p.material.walton);
    EXPECT_EQ(q.material.rotate_T, p.material.rotate_T);
    EXPECT_EQ(q.material.coulomb_total, p.material.coulomb_total);
    protocol::run_recipe(rec, par, q, {});
    io::write_packing(b, q);

    EXPECT_EQ(p.size(), q.size());
    EXPECT_EQ(p.steps, q.steps);
    for (std::size_t i = 0; i < std::min(p.size(), q.size()); ++i) {
        EXPECT_EQ(p.r[i], q.r[i]) << "sphere " << i;
        EXPECT_EQ(p.v[i], q.v[i]) << "sphere " << i;
        if (p.r[i] != q.r[i]) break;
    }
    std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
    const std::string ca((std::istreambuf_iterator<char>(fa)), {});
    const std::string cb((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_TRUE(ca == cb) << "the two final files differ";
    std::filesystem::remove_all(dir);
    return p;
}

} // namespace

TEST(Checkpoint, ResumedRunEndsBitForBitWhereUninterruptedEnds) {
    const protocol::Recipe rec = protocol::load_recipe("D");
    resume_matches(small_d(rec, 5), "paper");
}

TEST(Checkpoint, ResumedAcrossRenumberingsEndsBitForBit) {
    // Renumbering every 2300 steps (not a multiple of the 100-step check interval: at the
    // first check past each multiple); the checkpoint at 10000 steps falls between two (the
    // default's, 5000, puts it on a renumbering: the test above).
    const protocol::Recipe rec = protocol::load_recipe("D");
    protocol::RecipeParams par = small_d(rec, 5);
    par.renumber_interval = 2300;
    const Packing p = resume_matches(par, "renumber");
    EXPECT_TRUE(p.id.empty()) << "equilibrate should leave the spheres in id order";
    // The checkpoints inside equilibrate hold the engine's order and the ids; with
    // renumber_interval = 0 the spheres keep their order throughout.
    for (int every : {2300, 0}) {
        par.renumber_interval = every;
        protocol::Hooks hooks;
        hooks.checkpoint_interval_s = 0.0;
        int renumbered = 0, checkpoints = 0;
        hooks.checkpoint = [&](const Packing& q) {
            if (q.progress.stage != 3 || q.progress.stage_steps == 0) return;
            ++checkpoints;
            renumbered += !q.id.empty() && !std::is_sorted(q.id.begin(), q.id.end());
        };
        Packing r;
        protocol::run_recipe(rec, par, r, hooks);
        EXPECT_GT(checkpoints, 0);
        if (every > 0)
            EXPECT_EQ(renumbered, checkpoints) << "every = " << every;
        else
            EXPECT_EQ(renumbered, 0);
    }
}

TEST(Renumber, AFailedEquilibrateLeavesTheSpheresInIdOrder) {
    // Renumbering at every check, and too little time to reach equilibrium: equilibrate throws
    // after many renumberings, and the packing it leaves has its spheres back in id order.
    const protocol::Recipe rec = protocol::load_recipe("D");
    protocol::RecipeParams par = small_d(rec, 5);
    par.renumber_interval = 100;
    par.max_time = 10.0;
    Packing p;
    bool renumbered = false;
    protocol::Hooks hooks;
    hooks.checkpoint_interval_s = 0.0;
    hooks.checkpoint = [&](const Packing& q) {
        renumbered = renumbered || (!q.id.empty() && !std::is_sorted(q.id.begin(), q.id.end()));
    };
    EXPECT_THROW(protocol::run_recipe(rec, par, p, hooks), std::runtime_error);
    EXPECT_TRUE(renumbered) << "the run should have renumbered before it failed";
    EXPECT_TRUE(p.id.empty()) << "the spheres should be back in id order";
    EXPECT_EQ(p.progress.stage, 3) << "the failure should be equilibrate's";
}

TEST(Renumber, ARenumberedPackingFeelsAndMovesAsTheOriginal) {
    // A frictional packing with tangential histories, in motion, and its copy with the spheres
    // shuffled: the forces on each sphere (by id) agree to round-off (sums in another order),
    // and so do the positions after 200 steps of the dynamics.
    std::mt19937_64 rng(9);
    Packing p = test::moving_frictional_fcc(rng);
    md::Options o;
    o.stress_control = false;
    {
        md::Engine warm(p, o);
        warm.run(100); // tangential histories build up
        warm.sync_contacts();
    }
    ASSERT_FALSE(p.contacts.empty());
    double Tmax = 0.0;
    for (const auto& c : p.contacts)
        Tmax = std::max(Tmax, c.T.norm());
    ASSERT_GT(Tmax, 0.0);
    Packing q = p;
    std::vector<int> order(p.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    renumber(q, order);
    md::Engine ep(p, o), eq(q, o);
    ep.step();
    eq.step();
    double Fscale = 0.0;
    for (const Vec3& f : ep.force())
        Fscale = std::max(Fscale, f.norm());
    for (std::size_t k = 0; k < q.size(); ++k)
        EXPECT_LT((eq.force()[k] - ep.force()[order[k]]).norm(), 1e-12 * Fscale) << "sphere " << k;
    ep.run(200);
    eq.run(200);
    for (std::size_t k = 0; k < q.size(); ++k) {
        EXPECT_LT(q.cell.branch(p.r[order[k]], q.r[k]).norm(), 1e-9) << "sphere " << k;
        EXPECT_LT((q.omega[k] - p.omega[order[k]]).norm(), 1e-7) << "sphere " << k;
    }
}

TEST(FrictionlessHistories, WrittenWhenReadAreTheLastStepsGeometry) {
    // The frictionless pass writes no contact history; the engine makes it when it is read.
    // On a frictional packing (tangential forces in its contacts) run without friction, with
    // frozen spheres, a sphere frozen mid-run and neighbour rebuilds on the way, the synced
    // contacts must be what the overlaps of the final positions give (contacts_from_overlaps,
    // an independent computation), with T = 0, except the contacts of two spheres frozen from
    // the start: never evaluated, they keep their history as it was.
    const protocol::Recipe rec = protocol::load_recipe("D");
    Packing p;
    protocol::run_recipe(rec, small_d(rec, 7), p, {});
    ASSERT_GT(p.contacts.size(), 100u);
    const std::vector<ContactState> seeded = p.contacts;
    p.material.mu = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) // stir: contacts open, close, the list rebuilds
        p.v[i] = Vec3(std::sin(1.0 * i), std::cos(2.0 * i), std::sin(3.0 * i + 1.0)) * 2e-3;
    md::Modes modes;
    modes.frozen.assign(p.size(), 0);
    for (std::size_t i = 0; i < p.size(); i += 3)
        modes.frozen[i] = 1;
    const std::vector<char> frozen0 = modes.frozen;
    md::Options o;
    o.stress_control = false;
    o.skin = 0.02;
    md::Engine e(p, o, modes);
    const int builds0 = e.neighbours().builds();
    e.run(3000);
    e.freeze(1);
    e.run(3000);
    EXPECT_GT(e.neighbours().builds(), builds0) << "the list should have been rebuilt";
    e.sync_contacts();

    Packing q = p;
    contact::contacts_from_overlaps(q);
    std::size_t kept = 0, fresh = 0;
    for (const ContactState& c : p.contacts) {
        if (frozen0[c.i] && frozen0[c.j]) { // never evaluated: the seeded history
            const auto it = std::find_if(seeded.begin(), seeded.end(), [&](const ContactState& s) {
                return std::min(s.i, s.j) == c.i && std::max(s.i, s.j) == c.j;
            });
            ASSERT_NE(it, seeded.end());
            EXPECT_EQ(c.h, it->h);
            EXPECT_EQ(c.T.norm(), it->T.norm());
            kept += c.T.norm() > 0.0;
            continue;
        }
        const auto it =
            std::find_if(q.contacts.begin(), q.contacts.end(),
                         [&](const ContactState& s) { return s.i == c.i && s.j == c.j; });
        ASSERT_NE(it, q.contacts.end()) << "contact " << c.i << "-" << c.j << " does not overlap";
        EXPECT_EQ(c.T, Vec3::Zero());
        EXPECT_NEAR(c.h, it->h, 1e-15);
        EXPECT_LT((c.n - it->n).norm(), 1e-15);
        ++fresh;
    }
    std::size_t overlapping_evaluated = 0;
    for (const ContactState& s : q.contacts)
        overlapping_evaluated += !(frozen0[s.i] && frozen0[s.j]);
    EXPECT_EQ(fresh, overlapping_evaluated) << "every overlapping evaluated pair is a contact";
    EXPECT_GT(kept, 0u) << "some frozen pairs should carry a tangential force";
    EXPECT_GT(fresh, 100u);
}

TEST(Freeze, TheFirstSphereFrozenDuringARunStopsOnEveryKernel) {
    // An Engine made without frozen spheres runs the vector drift and kick where the CPU has
    // them; freeze() must switch to the loops that skip frozen spheres: in a fixed cell the
    // sphere stays where it was frozen, bit for bit, its velocities zeroed at the first kick,
    // with one thread and with two.
    for (const int threads : {1, 2}) {
        std::mt19937_64 rng(5);
        Packing p = test::moving_frictional_fcc(rng);
        md::Options o;
        o.stress_control = false;
        o.threads = threads;
        md::Engine e(p, o);
        e.run(50);
        ASSERT_NE(p.v[7], Vec3::Zero());
        e.freeze(7);
        const Vec3 r7 = p.r[7];
        e.run(200);
        EXPECT_EQ(p.r[7], r7) << threads << " threads";
        EXPECT_EQ(p.v[7], Vec3::Zero()) << threads << " threads";
        EXPECT_EQ(p.omega[7], Vec3::Zero()) << threads << " threads";
        EXPECT_NE(p.r[8], test::compressed_fcc(3, 1e-4).r[8]) << "the others should move";
    }
}

TEST(Rebuilds, TheDisplacementBoundSkipsOnlyTestsThatWouldSayNo) {
    // run(N) tests the list exactly only when the engine's bound on the displacements since
    // the build does not rule a rebuild out; run(1) starts each step from an unknown bound,
    // i.e. tests exactly every step. Rebuilding at other steps, or missing one, shows in the
    // number of builds; a missed one also in the forces (a touching pair not listed). Spheres
    // of mixed speeds (three of them fast), some frozen, the cell expanding then shrinking
    // under stress control, one and two threads.
    const protocol::Recipe rec = protocol::load_recipe("D");
    Packing base;
    protocol::run_recipe(rec, small_d(rec, 11), base, {});
    md::Modes modes;
    modes.frozen.assign(base.size(), 0);
    for (std::size_t i = 0; i < base.size(); i += 5)
        modes.frozen[i] = 1;
    md::Options o;
    o.skin = 0.05;
    o.cell_mass_factor = 0.05; // a light cell: it moves a lot
    auto run = [&](int threads, bool step_by_step) {
        Packing p = base;
        o.threads = threads;
        md::Engine e(p, o, modes);
        for (int block = 0; block < 40; ++block) {
            // Stirred again every 200 steps (the contacts' damping stops it), the cell pulled
            // out and pushed in by turns.
            for (std::size_t i = 0; i < p.size(); ++i)
                p.v[i] = Vec3(std::sin(1.7 * i + block), std::cos(0.3 * i * block),
                              std::sin(2.1 * i + 0.5)) *
                         (i % 37 == static_cast<std::size_t>(block) ? 0.5 : 2e-2);
            p.pressure_target = block % 4 < 2 ? 0.2 : 5.0;
            if (step_by_step)
                for (int s = 0; s < 200; ++s)
                    e.run(1);
            else
                e.run(200);
        }
        return std::make_pair(p, e.neighbours().builds());
    };
    const auto [exact, exact_builds] = run(1, true);
    EXPECT_GT(exact_builds, 20) << "the test should make the list rebuild often";
    EXPECT_NE(exact.cell.L, base.cell.L);
    for (const int threads : {1, 2}) {
        const auto [bounded, builds] = run(threads, false);
        EXPECT_EQ(builds, exact_builds) << threads << " thread(s)";
        for (std::size_t i = 0; i < base.size(); ++i) {
            ASSERT_EQ(bounded.r[i], exact.r[i]) << "sphere " << i << ", " << threads;
            ASSERT_EQ(bounded.v[i], exact.v[i]) << "sphere " << i << ", " << threads;
            ASSERT_EQ(bounded.omega[i], exact.omega[i]) << "sphere " << i << ", " << threads;
        }
    }
}

TEST(Integrate, VectorDriftAndKickAreTheScalarLoopsBitForBit) {
    // The AVX-512 drift and kick (md/integrate.hpp) against the Engine's scalar loops written
    // here the same way (Eigen's expressions): positions that wrap up and down, a cell that
    // stretches by different ratios per axis, unequal masses, a NaN speed (ignored by the
    // largest |v|^2, as std::max ignores it), sphere counts that are and are not multiples of 8.
    if (!contact::cpu_has(contact::Isa::avx512)) GTEST_SKIP() << "no AVX-512 on this CPU";
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Vec3 L(4.5, 5.25, 6.0), ratio(1.0 + 3e-4, 1.0 - 2e-4, 1.0 + 1e-9);
    const double dt = 0.05;
    for (const int n : {0, 1, 7, 8, 9, 16, 23, 1003}) {
        std::vector<Vec3> r(n), v(n), w(n), F(n), Q(n);
        std::vector<double> dtm(n), dtI(n), m(n);
        for (int i = 0; i < n; ++i) {
            for (int a = 0; a < 3; ++a) // near 0 and near L: the drift wraps both ways
                r[i][a] = i % 3 == 0 ? 0.01 * std::abs(u(rng))
                                     : (i % 3 == 1 ? L[a] * (1.0 - 0.01 * std::abs(u(rng)))
                                                   : L[a] * 0.5 * (1.0 + u(rng)));
            v[i] = Vec3(u(rng), u(rng), u(rng));
            w[i] = Vec3(u(rng), u(rng), u(rng));
            F[i] = Vec3(u(rng), u(rng), u(rng)) * 30.0;
            Q[i] = Vec3(u(rng), u(rng), u(rng));
            const double R = 0.5 + 0.25 * std::abs(u(rng));
            m[i] = 8.0 * R * R * R;
            dtm[i] = dt / m[i];
            dtI[i] = dt / (0.4 * m[i] * R * R);
        }
        if (n > 8) v[5][1] = std::numeric_limits<double>::quiet_NaN();
        // Scalar drift, as Engine::Kernels::drift_scalar.
        std::vector<Vec3> r1 = r, v1 = v;
        double vmax1 = 0.0;
        for (int i = 0; i < n; ++i) {
            const Vec3 vi = v1[i];
            vmax1 = std::max(vmax1, vi.squaredNorm());
            Vec3 ri = ratio.cwiseProduct(r1[i] + dt * vi);
            for (int a = 0; a < 3; ++a) {
                if (ri[a] >= L[a])
                    ri[a] -= L[a];
                else if (ri[a] < 0.0)
                    ri[a] += L[a];
            }
            r1[i] = ri;
            v1[i] = ratio.cwiseProduct(vi);
        }
        std::vector<Vec3> r2 = r, v2 = v;
        const double vmax2 = md::integrate_detail::drift_avx512(
            n ? r2[0].data() : nullptr, n ? v2[0].data() : nullptr, n, ratio.data(), L.data(), dt);
        EXPECT_EQ(vmax2, vmax1) << "n " << n;
        int wrapped = 0;
        for (int i = 0; i < n; ++i) {
            for (int a = 0; a < 3; ++a) {
                const bool same_r =
                    r2[i][a] == r1[i][a] || (std::isnan(r1[i][a]) && std::isnan(r2[i][a]));
                const bool same_v =
                    v2[i][a] == v1[i][a] || (std::isnan(v1[i][a]) && std::isnan(v2[i][a]));
                ASSERT_TRUE(same_r && same_v) << "n " << n << " sphere " << i << " axis " << a;
                wrapped += std::abs(r1[i][a] - (r[i][a] + dt * v[i][a])) > 1.0;
            }
        }
        if (n > 100) {
            EXPECT_GT(wrapped, 50) << "the case should wrap positions";
        }
        // Scalar kick, as Engine::Kernels::kick_scalar, from a sum that is not zero (and a finite
        // speed where the drift had the NaN, which would make every sum NaN).
        if (n > 8) v1[5][1] = 0.25;
        Eigen::Matrix3d acc1;
        acc1 << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9;
        std::vector<Vec3> vk1 = v1, wk1 = w, vk2 = v1, wk2 = w;
        for (int i = 0; i < n; ++i) {
            const Vec3 vold = vk1[i];
            const Vec3 vnew = vold + dtm[i] * F[i];
            vk1[i] = vnew;
            wk1[i] += dtI[i] * Q[i];
            const Vec3 vmid = 0.5 * (vold + vnew);
            acc1.noalias() += m[i] * vmid * vmid.transpose();
        }
        double m9[9] = {0.1, 0.4, 0.7, 0.2, 0.5, 0.8, 0.3, 0.6, 0.9}; // acc1's start, by columns
        md::integrate_detail::kick_avx512(n ? vk2[0].data() : nullptr, n ? wk2[0].data() : nullptr,
                                          n ? F[0].data() : nullptr, n ? Q[0].data() : nullptr,
                                          dtm.data(), dtI.data(), m.data(), n, m9);
        for (int i = 0; i < n; ++i) {
            ASSERT_EQ(vk2[i], vk1[i]) << "n " << n << " sphere " << i;
            ASSERT_EQ(wk2[i], wk1[i]) << "n " << n << " sphere " << i;
        }
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                EXPECT_EQ(m9[a + 3 * b], acc1(a, b)) << "n " << n << " m v v^T " << a << b;
        // The threads' split of it (Engine::run_threads): the velocity updates with each
        // sphere's vmid stored, in two runs, then the sum from the stored vmid in two ranges,
        // the second continuing the first's sum: the same velocities and the same sum.
        std::vector<Vec3> vk3 = v1, wk3 = w, vmid3(n, Vec3::Constant(-7.0));
        // 3 doubles a sphere (Vec3's storage), by pointer arithmetic: n may be 0.
        auto flat = [](std::vector<Vec3>& x) { return reinterpret_cast<double*>(x.data()); };
        const int c = n / 3; // not a multiple of 8 for most n
        for (const auto& [i0, i1] : {std::pair{0, c}, std::pair{c, n}})
            md::integrate_detail::kick_store_avx512(
                flat(vk3) + 3 * i0, flat(wk3) + 3 * i0, flat(F) + 3 * i0, flat(Q) + 3 * i0,
                dtm.data() + i0, dtI.data() + i0, i1 - i0, flat(vmid3) + 3 * i0);
        for (int i = 0; i < n; ++i) {
            ASSERT_EQ(vk3[i], vk1[i]) << "n " << n << " sphere " << i;
            ASSERT_EQ(wk3[i], wk1[i]) << "n " << n << " sphere " << i;
            ASSERT_EQ(vmid3[i], (0.5 * (v1[i] + vk1[i])).eval()) << "n " << n << " sphere " << i;
        }
        double s9[9] = {0.1, 0.4, 0.7, 0.2, 0.5, 0.8, 0.3, 0.6, 0.9};
        for (const auto& [i0, i1] :
             {std::pair{0, std::min(c + 1, n)}, std::pair{std::min(c + 1, n), n}})
            if (i0 < i1)
                md::integrate_detail::kinetic_sum_avx512(flat(vmid3) + 3 * i0, m.data() + i0,
                                                         i1 - i0, s9);
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                EXPECT_EQ(s9[a + 3 * b], acc1(a, b)) << "n " << n << " stored m v v^T " << a << b;
    }
}

TEST(Checkpoint, AVariantTangentialLawIsStoredAndResumesAsItself) {
    // The variants of the tangential law travel with the packing (file and checkpoint), and
    // they change the dynamics: the final state is not the paper law's.
    const protocol::Recipe rec = protocol::load_recipe("D");
    protocol::RecipeParams par = small_d(rec, 5);
    Packing paper;
    protocol::run_recipe(rec, par, paper, {});
    par.walton = "off";
    par.transport = "project";
    par.coulomb_normal = "total";
    const Packing variant = resume_matches(par, "variant");
    EXPECT_FALSE(variant.material.walton);
    EXPECT_FALSE(variant.material.rotate_T);
    EXPECT_TRUE(variant.material.coulomb_total);
    EXPECT_TRUE(paper.material.paper_tangential_law());
    EXPECT_NE(paper.r, variant.r) << "the variant law left the dynamics unchanged";
}

TEST(PackingFile, BadInputNamesFileAndField) {
    const auto dir = std::filesystem::temp_directory_path() / "granpack_test_io";
    std::filesystem::create_directories(dir);
    const std::string missing = (dir / "none.h5").string();
    try {
        io::read_packing(missing);
        FAIL() << "reading a missing file must throw";
    } catch (const io::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("none.h5"), std::string::npos);
    }
    const std::string text = (dir / "text.h5").string();
    std::ofstream(text) << "not hdf5\n";
    try {
        io::read_packing(text);
        FAIL();
    } catch (const io::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos);
    }
    // A good file survives a failed overwrite attempt into a missing directory.
    Packing p = fcc_lattice(2, 0.45, 1.0, 1);
    const std::string good = (dir / "good.h5").string();
    io::write_packing(good, p);
    EXPECT_THROW(io::write_packing((dir / "nodir" / "x.h5").string(), p), io::FileError);
    const Packing back = io::read_packing(good);
    ASSERT_EQ(back.size(), p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        EXPECT_EQ(back.r[i], p.r[i]);
    EXPECT_FALSE(std::filesystem::exists(good + ".tmp"));
    std::filesystem::remove_all(dir);
}
