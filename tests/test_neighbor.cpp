// Tests of neighbor/: the Verlet list lists exactly the pairs with gap < skin (brute force),
// rows sorted by j, contact histories kept across a rebuild and
// seeded from a packing, and needs_rebuild true once a displacement or the cell's shrinkage
// could have eaten the skin.
#include "geometry/packing.hpp"
#include "neighbor/verlet.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace granpack;

namespace {

/// n spheres of radii 0.4 .. 0.6 at random (overlaps allowed: only the list is tested).
Packing random_spheres(int n, double L, std::uint64_t seed) {
    Packing p;
    p.cell.L = Vec3(L, 1.1 * L, 0.9 * L);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < n; ++i) {
        p.r.push_back(Vec3(u(rng), u(rng), u(rng)).cwiseProduct(p.cell.L));
        p.R.push_back(0.4 + 0.2 * u(rng));
    }
    return p;
}

/// Brute force over all pairs at their shortest image (27 images).
bool within_skin(const Packing& p, int i, int j, double skin) {
    double best = 1e300;
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z)
                best =
                    std::min(best, (p.r[j] + Vec3(x, y, z).cwiseProduct(p.cell.L) - p.r[i]).norm());
    return best - p.R[i] - p.R[j] < skin;
}

bool listed(const VerletList& v, int i, int j) {
    const auto b = v.nbr.begin() + v.start[i], e = v.nbr.begin() + v.start[i + 1];
    return std::binary_search(b, e, j);
}

int index_of(const VerletList& v, int i, int j) {
    const auto b = v.nbr.begin() + v.start[i], e = v.nbr.begin() + v.start[i + 1];
    return static_cast<int>(std::lower_bound(b, e, j) - v.nbr.begin());
}

} // namespace

TEST(Verlet, ListsExactlyThePairsWithinTheSkinRowsSorted) {
    for (double L : {9.0, 2.6}) { // cell list (>= 3 bins per side) and the all-pairs fallback
        const Packing p = random_spheres(L > 5 ? 300 : 12, L, 17);
        const double skin = 0.15;
        VerletList v;
        v.build(p.cell, p.r, p.R, skin);
        const int n = static_cast<int>(p.size());
        ASSERT_EQ(static_cast<int>(v.start.size()), n + 1);
        std::size_t count = 0;
        for (int i = 0; i < n; ++i) {
            EXPECT_TRUE(std::is_sorted(v.nbr.begin() + v.start[i], v.nbr.begin() + v.start[i + 1]));
            EXPECT_TRUE(
                std::adjacent_find(v.nbr.begin() + v.start[i], v.nbr.begin() + v.start[i + 1]) ==
                v.nbr.begin() + v.start[i + 1]);
            for (int j = i + 1; j < n; ++j) {
                EXPECT_EQ(listed(v, i, j), within_skin(p, i, j, skin)) << i << ' ' << j;
                count += within_skin(p, i, j, skin);
            }
            for (int k = v.start[i]; k < v.start[i + 1]; ++k)
                EXPECT_GT(v.nbr[k], i);
        }
        EXPECT_EQ(v.pairs(), count);
        EXPECT_GT(count, 0u);
    }
}

TEST(Verlet, HistoryKeptAcrossARebuildAndSeededFromContacts) {
    Packing p = random_spheres(200, 8.0, 3);
    const double skin = 0.2;
    VerletList v;
    v.build(p.cell, p.r, p.R, skin);
    ASSERT_GT(v.pairs(), 10u);
    // Give every listed pair a history that names it.
    const int n = static_cast<int>(p.size());
    for (int i = 0; i < n; ++i)
        for (int k = v.start[i]; k < v.start[i + 1]; ++k) {
            v.hist[k].h = 1e-3 * (i + 1);
            v.hist[k].T = Vec3(i, v.nbr[k], 1.0);
        }
    const VerletList before = v;
    // Move every sphere a little (less than skin/2) and rebuild: the same pairs mostly, and
    // each pair still listed keeps its own history; new pairs start empty.
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (auto& r : p.r)
        r = p.cell.wrap(r + 0.06 * Vec3(u(rng), u(rng), u(rng)));
    v.build(p.cell, p.r, p.R, skin);
    EXPECT_EQ(v.builds(), 2);
    int kept = 0, fresh = 0;
    for (int i = 0; i < n; ++i)
        for (int k = v.start[i]; k < v.start[i + 1]; ++k) {
            const int j = v.nbr[k];
            if (listed(before, i, j)) {
                const auto& h = before.hist[index_of(before, i, j)];
                EXPECT_EQ(v.hist[k].h, h.h);
                EXPECT_EQ(v.hist[k].T, h.T);
                ++kept;
            } else {
                EXPECT_EQ(v.hist[k].h, 0.0);
                EXPECT_EQ(v.hist[k].T, Vec3::Zero());
                ++fresh;
            }
        }
    EXPECT_GT(kept, 10);
    // seed_history loads a packing's contacts (either orientation: T and n flip with i, j).
    VerletList w;
    w.build(p.cell, p.r, p.R, skin);
    const int i = 0;
    ASSERT_GT(w.start[i + 1], w.start[i]);
    const int j = w.nbr[w.start[i]];
    ContactState c;
    c.i = j; // stored the other way round
    c.j = i;
    c.T = Vec3(1.0, 2.0, 3.0);
    c.n = Vec3(0.0, 0.0, 1.0);
    c.h = 4e-4;
    w.seed_history({c});
    const auto& h = w.hist[w.start[i]];
    EXPECT_EQ(h.T, Vec3(-1.0, -2.0, -3.0));
    EXPECT_EQ(h.n, Vec3(0.0, 0.0, -1.0));
    EXPECT_EQ(h.h, 4e-4);
    EXPECT_EQ(h.sqrt_h, std::sqrt(4e-4));
}

TEST(Verlet, NeedsRebuildAfterHalfTheSkinOrACellShrink) {
    Packing p = random_spheres(100, 7.0, 5);
    for (auto& R : p.R)
        R = 0.5; // largest contact distance 1
    const double skin = 0.1;
    VerletList v;
    v.build(p.cell, p.r, p.R, skin);
    EXPECT_FALSE(v.needs_rebuild(p.cell, p.r));
    // One sphere moves by less than skin/2: no pair can have closed the skin.
    std::vector<Vec3> r = p.r;
    r[7] = p.cell.wrap(r[7] + Vec3(0.045, 0.0, 0.0));
    EXPECT_FALSE(v.needs_rebuild(p.cell, r));
    // ... by more than skin/2 (two such spheres approaching could touch): rebuild.
    r[7] = p.cell.wrap(p.r[7] + Vec3(0.0, -0.051, 0.0));
    EXPECT_TRUE(v.needs_rebuild(p.cell, r));
    // Across the periodic boundary the displacement is the nearest image, not ~L.
    std::vector<Vec3> edge = p.r;
    edge[3] = Vec3(p.cell.L.x() - 1e-3, edge[3].y(), edge[3].z());
    v.build(p.cell, edge, p.R, skin);
    edge[3].x() = 1e-3; // moved by 2e-3 through the face
    EXPECT_FALSE(v.needs_rebuild(p.cell, edge));
    // The cell shrinks with the spheres at fixed scaled positions: by 1% the skin survives
    // (lambda (1 + skin) > 1), by 10% it does not.
    v.build(p.cell, p.r, p.R, skin);
    for (double lambda : {0.99, 0.9}) {
        Cell c = p.cell;
        c.L *= lambda;
        std::vector<Vec3> q = p.r;
        for (auto& x : q)
            x *= lambda;
        EXPECT_EQ(v.needs_rebuild(c, q), lambda < 0.95) << lambda;
    }
    // A 5% shrink leaves 0.0225 a of allowed displacement: 0.03 a is then too much, though it
    // is below skin/2 in a fixed cell.
    Cell c = p.cell;
    c.L *= 0.95;
    std::vector<Vec3> q = p.r;
    for (auto& x : q)
        x *= 0.95;
    q[2] = c.wrap(q[2] + Vec3(0.0, 0.0, 0.03));
    EXPECT_TRUE(v.needs_rebuild(c, q));
    r = p.r;
    r[2] = p.cell.wrap(r[2] + Vec3(0.0, 0.0, 0.03));
    EXPECT_FALSE(v.needs_rebuild(p.cell, r));
    // A different number of spheres always rebuilds.
    r.pop_back();
    EXPECT_TRUE(v.needs_rebuild(p.cell, r));
}
