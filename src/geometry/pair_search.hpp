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

#include <omp.h>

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
namespace detail {
/// Bins per axis of the periodic cell list for cut-off rc: side >= rc; beyond max(1e7, 8 n)
/// bins (no packing comes near: 10^6 spheres at Phi = 0.6 need ~1e6) they are widened in
/// proportion, which only changes the order of the pairs, so that a cell a diverging run blew
/// up (or a NaN) cannot overflow the bin count. Throws BlowUp for non-finite lengths.
std::array<int, 3> cell_list_bins(const Cell& cell, int n, double rc);
/// Scaled positions, each checked finite (BlowUp naming the sphere otherwise).
std::vector<Vec3> scaled_positions(const Cell& cell, const std::vector<Vec3>& r);
} // namespace detail

/// f(i, j, d) once for every pair i < j whose nearest-image branch vector d = r_j - r_i (a)
/// is shorter than rc (a). The one periodic cell list: bins of side >= rc, O(n) at fixed
/// density. With fewer than 3 bins along an axis the 27 neighbouring bins would repeat, so
/// such small cells fall back to all pairs (i ascending, then j), each once at its nearest
/// image: any rc > 0 is allowed. d is the nearest image of the difference of the wrapped
/// scaled positions, times L, and the same bits whichever of i, j the bins meet first
/// (nearbyint and negation are symmetric). The order of the calls is that of the bins:
/// deterministic but not sorted, for consumers that sort, take a maximum or fill per-sphere
/// rows (Verlet list, overlap checks); sums over pairs take pairs_within. One thread; the
/// analyses of large packings walk PairRows from several.
template <class F>
void for_each_pair_within(const Cell& cell, const std::vector<Vec3>& r, double rc, F&& f) {
    const int n = static_cast<int>(r.size());
    const std::array<int, 3> m = detail::cell_list_bins(cell, n, rc);
    const std::vector<Vec3> s = detail::scaled_positions(cell, r);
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

/// The same cell list (detail::cell_list_bins) walked by rows, for several threads at once:
/// row(i, f) calls f(j, d) for every j > i with |d| < rc, d = r_j - r_i at the nearest image
/// with the bits for_each_pair_within gives, in an order fixed by the bins (not sorted in j).
/// Rows are independent, so a parallel loop over i visits every pair once and each row the
/// same way whatever the thread count. The spheres are stored bin by bin, so a row reads
/// contiguous memory. Small cells (fewer than 3 bins on an axis) fall back to all j > i.
class PairRows {
  public:
    PairRows(const Cell& cell, const std::vector<Vec3>& r, double rc);
    int size() const { return static_cast<int>(s_.size()); }

    template <class F>
    void row(int i, F&& f) const {
        const Vec3 si = s_[i];
        auto visit = [&](int k0, int k1) {
            for (int k = k0; k < k1; ++k) {
                const int j = item_[k];
                if (j <= i) continue;
                const Vec3 d = cell_.minimum_image_scaled(sorted_[k] - si);
                if (d.squaredNorm() < rc2_) f(j, d);
            }
        };
        if (all_pairs_) {
            visit(0, size());
            return;
        }
        const int b = bin_[i];
        const int cz = b % m_[2], cy = (b / m_[2]) % m_[1], cx = b / (m_[1] * m_[2]);
        for (int dx = -1; dx <= 1; ++dx) {
            const int bx = (cx + dx + m_[0]) % m_[0];
            for (int dy = -1; dy <= 1; ++dy) {
                const int by = (cy + dy + m_[1]) % m_[1];
                for (int dz = -1; dz <= 1; ++dz) {
                    const int b1 = (bx * m_[1] + by) * m_[2] + (cz + dz + m_[2]) % m_[2];
                    visit(start_[b1], start_[b1 + 1]);
                }
            }
        }
    }

  private:
    Cell cell_;
    double rc2_ = 0.0;
    std::array<int, 3> m_{};
    bool all_pairs_ = false;
    std::vector<Vec3> s_;      ///< scaled positions, by sphere
    std::vector<int> bin_;     ///< bin of each sphere
    std::vector<int> start_;   ///< spheres of bin b: item_[start_[b] .. start_[b + 1])
    std::vector<int> item_;    ///< sphere indices bin by bin, ascending within a bin
    std::vector<Vec3> sorted_; ///< s_ in item_ order
};

/// Items made from every row of `rows` on the OpenMP threads, in (i, j) order whatever the
/// thread count: make(i, j, d, out) appends zero or more items (with a member j) for the pair;
/// each thread takes one contiguous range of rows (schedule(static) hands them out in thread
/// order) and sorts each row by j, so the ranges concatenated are sorted. `reserve` is a guess
/// of the items per thread. The one ordered parallel walk: pairs_within, contacts from overlaps.
template <class T, class F>
std::vector<T> sorted_rows(const PairRows& rows, F&& make, double reserve = 0.0) {
    const int n = rows.size();
    std::vector<std::vector<T>> part(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
    {
        std::vector<T>& mine = part[static_cast<std::size_t>(omp_get_thread_num())];
        if (reserve > 0.0) mine.reserve(static_cast<std::size_t>(reserve / omp_get_num_threads()));
#pragma omp for schedule(static)
        for (int i = 0; i < n; ++i) {
            const std::size_t first = mine.size();
            rows.row(i, [&](int j, const Vec3& d) { make(i, j, d, mine); });
            std::sort(mine.begin() + static_cast<std::ptrdiff_t>(first), mine.end(),
                      [](const T& a, const T& b) { return a.j < b.j; });
        }
    }
    std::vector<T> out = std::move(part[0]);
    for (std::size_t t = 1; t < part.size(); ++t) {
        out.insert(out.end(), part[t].begin(), part[t].end());
        std::vector<T>().swap(part[t]);
    }
    return out;
}

/// All pairs i < j with centre distance below `rcut` (a), sorted by (i, j), so that sums over
/// pairs do not depend on the binning. Requires rcut < min(L_a)/2, where the nearest image
/// is the only one within rcut (each pair is then one bond); throws std::invalid_argument
/// otherwise. Built from PairRows on the OpenMP threads (the current omp_get_max_threads()):
/// the same pairs, order and bits for any thread count.
std::vector<Pair> pairs_within(const Cell& cell, const std::vector<Vec3>& r, double rcut);
inline std::vector<Pair> pairs_within(const Packing& p, double rcut) {
    return pairs_within(p.cell, p.r, rcut);
}

} // namespace granpack
