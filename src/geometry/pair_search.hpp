#pragma once
// geometry/ owns the periodic cell, the packing state record, lattices and the geometric
// kernels on them (periodic pair search, bond orientation). It may call nothing else.
#include "geometry/packing.hpp"
#include "geometry/state_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace granpack {

/// A pair of spheres i < j whose centres lie closer than a cut-off (nearest image).
struct Pair {
    int i = 0;
    int j = 0;
    Vec3 d;         ///< nearest-image branch vector r_j - r_i, a
    double r = 0.0; ///< centre distance |d|, a
};

/// f(i, j, d) once for every pair i < j whose nearest-image branch vector d = r_j - r_i (a)
/// is shorter than rc (a). The one periodic cell list: bins of side >= rc, O(n) at fixed
/// density. With fewer than 3 bins along an axis the 27 neighbouring bins would repeat, so
/// such small cells fall back to all pairs (i ascending, then j), each once at its nearest
/// image: any rc > 0 is allowed. d is the nearest image of the difference of the wrapped
/// scaled positions, times L, and the same bits whichever of i, j the bins meet first
/// (nearbyint and negation are symmetric). The order of the calls is that of the bins:
/// deterministic but not sorted, for consumers that sort, take a maximum or fill per-sphere
/// rows (Verlet list, overlap checks); sums over pairs take pairs_within.
template <class F>
void for_each_pair_within(const Cell& cell, const std::vector<Vec3>& r, double rc, F&& f) {
    const int n = static_cast<int>(r.size());
    std::vector<Vec3> s(n);
    for (int i = 0; i < n; ++i)
        s[i] = cell.to_scaled(r[i]);
    const double rc2 = rc * rc;
    auto consider = [&](int i, int j) {
        const Vec3 d = cell.minimum_image_scaled(s[j] - s[i]);
        const double d2 = d.squaredNorm();
        if (d2 < rc2) {
            if (i < j)
                f(i, j, d);
            else
                f(j, i, Vec3(-d));
        }
    };
    // A cell that a diverging run blew up (or a NaN) must not overflow the bin count: beyond
    // max(1e7, 8 n) bins (no packing comes near: 10^6 spheres at Phi = 0.6 need ~1e6), the
    // bins are widened in proportion, which only changes the order of the calls.
    std::array<double, 3> bins;
    for (int a = 0; a < 3; ++a) {
        bins[a] = std::max(1.0, std::floor(cell.L[a] / rc));
        if (!(bins[a] < 1e300))
            throw BlowUp("pair search: cell length " + std::to_string(cell.L[a]) + " and cut-off " +
                         std::to_string(rc) + " give no finite bin count");
    }
    const double limit = std::max(1e7, 8.0 * static_cast<double>(n));
    const double total = bins[0] * bins[1] * bins[2];
    const double shrink = total > limit ? std::cbrt(limit / total) : 1.0;
    std::array<int, 3> m;
    for (int a = 0; a < 3; ++a)
        m[a] = static_cast<int>(std::max(1.0, std::floor(bins[a] * shrink)));
    for (int i = 0; i < n; ++i)
        if (!(s[i][0] >= 0.0 && s[i][1] >= 0.0 && s[i][2] >= 0.0))
            throw BlowUp("pair search: sphere " + std::to_string(i) + " has a non-finite position");
    if (m[0] < 3 || m[1] < 3 || m[2] < 3) {
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j)
                consider(i, j);
        return;
    }
    const int nb = m[0] * m[1] * m[2];
    std::vector<int> head(nb, -1), next(n, -1);
    for (int i = n - 1; i >= 0; --i) { // each bin's list ascending in i
        std::array<int, 3> c;
        for (int a = 0; a < 3; ++a)
            c[a] = std::min(m[a] - 1, static_cast<int>(s[i][a] * m[a]));
        const int b = (c[0] * m[1] + c[1]) * m[2] + c[2];
        next[i] = head[b];
        head[b] = i;
    }
    for (int cx = 0; cx < m[0]; ++cx)
        for (int cy = 0; cy < m[1]; ++cy)
            for (int cz = 0; cz < m[2]; ++cz) {
                const int b0 = (cx * m[1] + cy) * m[2] + cz;
                for (int dx = -1; dx <= 1; ++dx)
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dz = -1; dz <= 1; ++dz) {
                            const int bx = (cx + dx + m[0]) % m[0];
                            const int by = (cy + dy + m[1]) % m[1];
                            const int bz = (cz + dz + m[2]) % m[2];
                            const int b1 = (bx * m[1] + by) * m[2] + bz;
                            if (b1 < b0) continue; // each unordered pair of bins once
                            for (int i = head[b0]; i >= 0; i = next[i])
                                for (int j = head[b1]; j >= 0; j = next[j])
                                    if (b1 != b0 || j > i) consider(i, j);
                        }
            }
}

/// All pairs i < j with centre distance below `rcut` (a), sorted by (i, j), so that sums over
/// pairs do not depend on the binning. Requires rcut < min(L_a)/2, where the nearest image
/// is the only one within rcut (each pair is then one bond); throws std::invalid_argument
/// otherwise.
std::vector<Pair> pairs_within(const Cell& cell, const std::vector<Vec3>& r, double rcut);
inline std::vector<Pair> pairs_within(const Packing& p, double rcut) {
    return pairs_within(p.cell, p.r, rcut);
}

} // namespace granpack
