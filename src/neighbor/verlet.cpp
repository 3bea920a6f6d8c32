#include "neighbor/verlet.hpp"

#include "geometry/pair_search.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace granpack {

void VerletList::build(const Cell& cell, const std::vector<Vec3>& r, const std::vector<double>& R,
                       double skin, std::vector<unsigned char>* carried) {
    const int n = static_cast<int>(r.size());
    double rmax = 0.0;
    for (double x : R)
        rmax = std::max(rmax, x);
    max_contact_ = 2.0 * rmax;
    skin_ = skin;
    const double cutoff = max_contact_ + skin;

    // The pair search's order is that of its bins; each row is sorted below.
    std::vector<std::vector<int>> rows(n);
    for_each_pair_within(cell, r, cutoff, [&](int i, int j, const Vec3& d) {
        const double c = R[i] + R[j] + skin;
        if (d.squaredNorm() < c * c) rows[i].push_back(j);
    });

    std::vector<int> new_start(n + 1, 0);
    for (int i = 0; i < n; ++i) {
        std::sort(rows[i].begin(), rows[i].end());
        rows[i].erase(std::unique(rows[i].begin(), rows[i].end()), rows[i].end());
        new_start[i + 1] = new_start[i] + static_cast<int>(rows[i].size());
    }
    std::vector<int> new_nbr(new_start[n]);
    std::vector<contact::History> new_hist(new_start[n]);
    std::vector<unsigned char> new_carried(carried ? new_start[n] : 0);
    const bool have_old = static_cast<int>(start.size()) == n + 1;
    if (carried && have_old && carried->size() != nbr.size())
        throw std::invalid_argument("VerletList::build: carried data of another list");
    for (int i = 0; i < n; ++i) {
        int k = new_start[i];
        int o = have_old ? start[i] : 0;
        const int oend = have_old ? start[i + 1] : 0;
        for (int j : rows[i]) {
            new_nbr[k] = j;
            while (o < oend && nbr[o] < j)
                ++o; // both rows sorted by j: merge
            if (o < oend && nbr[o] == j) {
                new_hist[k] = hist[o];
                if (carried) new_carried[k] = (*carried)[o];
            }
            ++k;
        }
    }
    start.swap(new_start);
    nbr.swap(new_nbr);
    hist.swap(new_hist);
    if (carried) carried->swap(new_carried);
    s0_.resize(n);
    for (int i = 0; i < n; ++i)
        s0_[i] = r[i].cwiseQuotient(cell.L);
    L0_ = cell.L;
    ++builds_;
}

void VerletList::seed_history(const std::vector<ContactState>& contacts) {
    for (const auto& c : contacts) {
        const int i = std::min(c.i, c.j), j = std::max(c.i, c.j);
        if (i < 0 || i + 1 >= static_cast<int>(start.size())) continue;
        const auto b = nbr.begin() + start[i], e = nbr.begin() + start[i + 1];
        const auto it = std::lower_bound(b, e, j);
        if (it == e || *it != j) continue;
        auto& hh = hist[it - nbr.begin()];
        hh.T = c.i < c.j ? c.T : Vec3(-c.T);
        hh.n = c.i < c.j ? c.n : Vec3(-c.n);
        hh.h = c.h;
        hh.sqrt_h = std::sqrt(c.h);
    }
}

double VerletList::allowed_displacement(const Cell& cell, std::size_t n) const {
    if (s0_.size() != n) return 0.0;
    double lambda_min = 1.0;
    for (int a = 0; a < 3; ++a)
        lambda_min = std::min(lambda_min, cell.L[a] / L0_[a]);
    // A pair listed-out had distance >= c + skin at build; now it is at least
    // lambda_min (c + skin) - 2 max_disp. Worst case is the largest contact distance c.
    // So rebuild as soon as one displacement exceeds (lambda_min (c + skin) - c) / 2, less a
    // margin far above the round-off of the scaled displacements (~1e-15 a).
    return std::max(0.0, 0.5 * (lambda_min * (max_contact_ + skin_) - max_contact_) - 1e-12);
}

bool VerletList::needs_rebuild(const Cell& cell, const std::vector<Vec3>& r, std::size_t i0,
                               std::size_t i1, double* max_disp2) const {
    const double allowed = allowed_displacement(cell, r.size());
    if (allowed <= 0.0) return true;
    const double allowed2 = allowed * allowed;
    const Vec3 L = cell.L, invL = L.cwiseInverse();
    double largest = 0.0;
    for (std::size_t i = i0; i < i1; ++i) {
        Vec3 ds = r[i].cwiseProduct(invL) - s0_[i];
        // Nearest image of a scaled difference in (-1, 1], written as compares: nearbyint
        // is a libm call without SSE4.1.
        for (int a = 0; a < 3; ++a) {
            if (ds[a] > 0.5)
                ds[a] -= 1.0;
            else if (ds[a] < -0.5)
                ds[a] += 1.0;
        }
        largest = std::max(largest, ds.cwiseProduct(L).squaredNorm());
    }
    if (max_disp2 != nullptr) *max_disp2 = largest;
    return largest > allowed2;
}

} // namespace granpack
