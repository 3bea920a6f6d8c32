// Determinism of the force loop with threads: the same bits for 1, 2 and 3 threads (different
// partitions of the rows; the pairs across two threads' spheres evaluated by both, each adding its
// own half, the second from its copy of the contact history), on a frictional gas compressed under
// stress control until it jams, with neighbour rebuilds, with equal and unequal radii (the lane
// kernel's inputs differ: m_eff and sqrt(R*) per pair), with the lattice's numbering and a shuffled
// one, with frozen spheres and external forces (treatment II's modes), without friction (spins
// and torques left out), and in a packing too small for three threads' blocks; each then goes on
// without new contacts, a sphere frozen between two runs.
#include "geometry/lattice.hpp"
#include "md/engine.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <random>

using namespace granpack;

namespace {

/// The lattice's numbering follows space, so a thread's rows touch few spheres of another
/// thread; shuffled, as after a melt, nearly every sphere has pairs in two threads' rows and
/// most pairs are evaluated twice (engine.hpp: imported pairs).
Packing shuffled(const Packing& q, std::uint64_t seed) {
    const std::size_t n = q.size();
    std::vector<std::size_t> perm(n);
    for (std::size_t i = 0; i < n; ++i)
        perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), std::mt19937_64(seed));
    Packing p = q;
    for (std::size_t i = 0; i < n; ++i) {
        p.r[i] = q.r[perm[i]];
        p.v[i] = q.v[perm[i]];
        p.omega[i] = q.omega[perm[i]];
        p.R[i] = q.R[perm[i]];
    }
    return p;
}

Packing gas(bool polydisperse, bool shuffle = false, double mu = 0.3, int cells = 5) {
    Packing p = fcc_lattice(cells, 0.6, 1.0, 4928459); // 4 cells^3 spheres
    p.material.kappa = 39000.0;
    p.material.nu = 0.3;
    p.material.mu = mu;
    p.material.zeta = 0.98;
    if (polydisperse) {
        std::mt19937_64 g(7);
        std::uniform_real_distribution<double> u(0.9, 1.1);
        for (double& R : p.R)
            R *= u(g);
    }
    return shuffle ? shuffled(p, 11) : p;
}

struct Result {
    Packing p;
    int builds = 0;
    std::size_t contacts = 0; ///< after the first engine's runs
    double pressure = 0.0;
};

Result simulate(bool polydisperse, int threads, bool shuffle = false, bool frozen = false,
                double mu = 0.3, int cells = 5) {
    Result out{gas(polydisperse, shuffle, mu, cells)};
    md::Options o;
    o.threads = threads;
    md::Modes modes;
    if (frozen) { // treatment II's modes: every 7th sphere fixed, the others pushed
        modes.frozen.assign(out.p.size(), 0);
        modes.external_force.assign(out.p.size(), Vec3(0.01, -0.02, 0.005));
        for (std::size_t i = 0; i < out.p.size(); i += 7)
            modes.frozen[i] = 1;
    }
    md::Engine e(out.p, o, modes);
    // Runs of different lengths and single steps: each run is one parallel region; the
    // contacts read between runs (without friction that writes the list's histories, not the
    // threads' copies of them).
    e.run(1000);
    e.step();
    e.sync_contacts();
    e.run(1999);
    e.sync_contacts();
    out.builds = e.neighbours().builds();
    out.contacts = out.p.contacts.size();
    // Then the jammed packing without new contacts (the divalent test's mode), a sphere frozen
    // between two runs.
    md::Modes closed;
    closed.no_new_contacts = true;
    md::Engine e2(out.p, o, closed);
    e2.run(300);
    e2.freeze(3);
    e2.run(300);
    e2.sync_contacts();
    out.pressure = e2.last_stress().pressure();
    return out;
}

} // namespace

TEST(Threads, OneTwoAndThreeThreadsGiveTheSameBits) {
    for (int c = 0; c < 6; ++c) {
        const bool poly = c == 1, shuffle = c >= 2 && c < 5, frozen = c == 3;
        const double mu = c == 4 ? 0.0 : 0.3; // frictionless: no torques are summed
        // 108 spheres: rows in blocks of 64, so three threads leave one without rows.
        const int cells = c == 5 ? 3 : 5;
        const Result one = simulate(poly, 1, shuffle, frozen, mu, cells);
        ASSERT_GT(5 * one.contacts, 2 * one.p.size())
            << "the test needs a contact network, got " << one.contacts;
        ASSERT_GT(one.builds, 1) << "the test needs neighbour rebuilds";
        for (int threads : {2, 3}) {
            const Result t = simulate(poly, threads, shuffle, frozen, mu, cells);
            EXPECT_EQ(t.pressure, one.pressure) << threads << " threads, case " << c;
            EXPECT_EQ(t.p.cell.L, one.p.cell.L);
            ASSERT_EQ(t.p.contacts.size(), one.p.contacts.size());
            for (std::size_t i = 0; i < one.p.size(); ++i) {
                ASSERT_EQ(t.p.r[i], one.p.r[i]) << "sphere " << i << ", " << threads << " threads";
                ASSERT_EQ(t.p.v[i], one.p.v[i]) << "sphere " << i;
                ASSERT_EQ(t.p.omega[i], one.p.omega[i]) << "sphere " << i;
            }
            for (std::size_t k = 0; k < one.p.contacts.size(); ++k)
                ASSERT_EQ(t.p.contacts[k].T, one.p.contacts[k].T) << "contact " << k;
        }
    }
}

TEST(Threads, AThreadedRunGivenFewerThreadsStopsWithAMessage) {
    // A run asking for 2 threads inside an active parallel region gets a team of 1 (nesting
    // off): it must say so instead of waiting at its barriers for a thread that never comes
    // (or skipping the second thread's rows), and leave the packing as it was.
    Packing p = gas(false);
    p.cell.Ldot = Vec3(-1e-3, -2e-3, -1e-3); // a cell in motion: a drift would change L
    const Packing before = p;
    md::Options o;
    o.threads = 2;
    o.stress_control = true;
    md::Engine e(p, o);
    const int levels = omp_get_max_active_levels();
    omp_set_max_active_levels(1);
    std::string message;
    int team = 0;
#pragma omp parallel num_threads(2)
    {
#pragma omp master
        {
            team = omp_get_num_threads();
            try {
                e.run(10);
            } catch (const std::runtime_error& x) {
                message = x.what();
            }
        }
    }
    omp_set_max_active_levels(levels);
    if (team < 2) GTEST_SKIP() << "OpenMP gave the outer region one thread";
    EXPECT_NE(message.find("asked for 2 threads, OpenMP gave 1"), std::string::npos) << message;
    EXPECT_EQ(p.steps, before.steps);
    EXPECT_EQ(p.r, before.r);
    EXPECT_EQ(p.cell.L, before.cell.L);
    // Outside the region the same engine runs.
    e.run(10);
    EXPECT_EQ(p.steps, before.steps + 10);
}
