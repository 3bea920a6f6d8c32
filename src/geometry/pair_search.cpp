// geometry/ owns the periodic cell, the packing state record, lattices and the geometric
// kernels on them (periodic pair search, bond orientation). It may call nothing else.
#include "geometry/pair_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace granpack {

namespace detail {

std::array<int, 3> cell_list_bins(const Cell& cell, int n, double rc) {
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
    return m;
}

std::vector<Vec3> scaled_positions(const Cell& cell, const std::vector<Vec3>& r) {
    std::vector<Vec3> s(r.size());
    for (std::size_t i = 0; i < r.size(); ++i)
        s[i] = cell.to_scaled(r[i]);
    for (std::size_t i = 0; i < r.size(); ++i)
        if (!(s[i][0] >= 0.0 && s[i][1] >= 0.0 && s[i][2] >= 0.0))
            throw BlowUp("pair search: sphere " + std::to_string(i) + " has a non-finite position");
    return s;
}

} // namespace detail

PairRows::PairRows(const Cell& cell, const std::vector<Vec3>& r, double rc)
    : cell_(cell), rc2_(rc * rc) {
    const int n = static_cast<int>(r.size());
    m_ = detail::cell_list_bins(cell, n, rc);
    s_ = detail::scaled_positions(cell, r);
    all_pairs_ = m_[0] < 3 || m_[1] < 3 || m_[2] < 3;
    const int nb = all_pairs_ ? 1 : m_[0] * m_[1] * m_[2];
    bin_.assign(n, 0);
    if (!all_pairs_)
        for (int i = 0; i < n; ++i) {
            std::array<int, 3> c;
            for (int a = 0; a < 3; ++a)
                c[a] = std::min(m_[a] - 1, static_cast<int>(s_[i][a] * m_[a]));
            bin_[i] = (c[0] * m_[1] + c[1]) * m_[2] + c[2];
        }
    // Counting sort by bin; i ascending within a bin.
    start_.assign(nb + 1, 0);
    for (int i = 0; i < n; ++i)
        ++start_[bin_[i] + 1];
    for (int b = 0; b < nb; ++b)
        start_[b + 1] += start_[b];
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    item_.resize(n);
    sorted_.resize(n);
    for (int i = 0; i < n; ++i) {
        const int k = fill[bin_[i]]++;
        item_[k] = i;
        sorted_[k] = s_[i];
    }
}

std::vector<Pair> pairs_within(const Cell& cell, const std::vector<Vec3>& r, double rcut) {
    const double Lmin = cell.L.minCoeff();
    if (!(rcut > 0.0) || rcut >= 0.5 * Lmin)
        throw std::invalid_argument("pairs_within: cut-off " + std::to_string(rcut) +
                                    " a must lie in (0, L_min/2 = " + std::to_string(0.5 * Lmin) +
                                    ")");
    const PairRows rows(cell, r, rcut);
    // Room for the expected count (half a sphere of radius rcut per row at the mean density,
    // plus 10 %), so that a large packing's list is not copied as it grows.
    const double n = rows.size();
    const double expected = 2.0 / 3.0 * M_PI * rcut * rcut * rcut * n / cell.volume() * n;
    return sorted_rows<Pair>(
        rows,
        [](int i, int j, const Vec3& d, std::vector<Pair>& out) {
            out.push_back(Pair{i, j, d, std::sqrt(d.squaredNorm())});
        },
        std::min(1.1 * expected + 64.0, 0.5 * n * (n - 1.0) + 1.0));
}

} // namespace granpack
