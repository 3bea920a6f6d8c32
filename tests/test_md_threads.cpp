// Determinism of the force loop with threads: the same bits for 1, 2 and 3 threads (different
// partitions of the rows, per-pair storage and gathers instead of the one-thread scatter), on a
// frictional gas compressed under stress control until it jams, with neighbour rebuilds, and
// with equal and unequal radii (the lane kernel's inputs differ: m_eff and sqrt(R*) per pair).
#include "geometry/lattice.hpp"
#include "md/engine.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace granpack;

namespace {

Packing gas(bool polydisperse) {
    Packing p = fcc_lattice(5, 0.6, 1.0, 4928459); // 500 spheres
    p.material.kappa = 39000.0;
    p.material.nu = 0.3;
    p.material.mu = 0.3;
    p.material.zeta = 0.98;
    if (polydisperse) {
        std::mt19937_64 g(7);
        std::uniform_real_distribution<double> u(0.9, 1.1);
        for (double& R : p.R)
            R *= u(g);
    }
    return p;
}

struct Result {
    Packing p;
    int builds = 0;
    double pressure = 0.0;
};

Result simulate(bool polydisperse, int threads) {
    Result out{gas(polydisperse)};
    md::Options o;
    o.threads = threads;
    md::Engine e(out.p, o);
    e.run(3000);
    e.sync_contacts();
    out.builds = e.neighbours().builds();
    out.pressure = e.last_stress().pressure();
    return out;
}

} // namespace

TEST(Threads, OneTwoAndThreeThreadsGiveTheSameBits) {
    for (bool poly : {false, true}) {
        const Result one = simulate(poly, 1);
        ASSERT_GT(one.p.contacts.size(), 200u)
            << "the test needs a contact network, got " << one.p.contacts.size();
        ASSERT_GT(one.builds, 1) << "the test needs neighbour rebuilds";
        for (int threads : {2, 3}) {
            const Result t = simulate(poly, threads);
            EXPECT_EQ(t.pressure, one.pressure) << threads << " threads, poly " << poly;
            EXPECT_EQ(t.p.cell.L, one.p.cell.L);
            ASSERT_EQ(t.p.contacts.size(), one.p.contacts.size());
            for (std::size_t i = 0; i < one.p.size(); ++i) {
                ASSERT_EQ(t.p.r[i], one.p.r[i]) << "sphere " << i << ", " << threads << " threads";
                ASSERT_EQ(t.p.v[i], one.p.v[i]) << "sphere " << i;
                ASSERT_EQ(t.p.omega[i], one.p.omega[i]) << "sphere " << i;
            }
            for (std::size_t c = 0; c < one.p.contacts.size(); ++c)
                ASSERT_EQ(t.p.contacts[c].T, one.p.contacts[c].T) << "contact " << c;
        }
    }
}
