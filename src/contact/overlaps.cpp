#include "contact/overlaps.hpp"

#include "contact/hertz_mindlin.hpp"
#include "geometry/pair_search.hpp"

#include <omp.h>

#include <algorithm>
#include <vector>

namespace granpack::contact {

void contacts_from_overlaps(Packing& p) {
    p.contacts.clear();
    if (p.r.empty()) return;
    const Law law = Law::from(p.material);
    const double rcut = 2.0 * p.max_radius() * (1.0 + 1e-9);
    // Rows of the pair search on the OpenMP threads: each thread a contiguous range of rows in
    // order, each row sorted by j, so the concatenation is sorted by (i, j) whatever the
    // thread count (and the contacts are those a sort of the bins' order gives).
    const PairRows rows(p.cell, p.r, rcut);
    const int n = rows.size();
    std::vector<std::vector<ContactState>> part(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
    {
        std::vector<ContactState>& mine = part[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
        for (int i = 0; i < n; ++i) {
            const std::size_t first = mine.size();
            rows.row(i, [&](int j, const Vec3& d) {
                const double r = d.norm();
                const double h = p.R[i] + p.R[j] - r;
                if (h <= 0.0) return;
                ContactState c;
                c.i = i;
                c.j = j;
                c.h = h;
                c.N = law.normal_force(h, Law::reduced_radius(p.R[i], p.R[j]));
                c.n = d / r;
                mine.push_back(c);
            });
            std::sort(mine.begin() + static_cast<std::ptrdiff_t>(first), mine.end(),
                      [](const ContactState& x, const ContactState& y) { return x.j < y.j; });
        }
    }
    for (auto& v : part) {
        p.contacts.insert(p.contacts.end(), v.begin(), v.end());
        std::vector<ContactState>().swap(v);
    }
}

} // namespace granpack::contact
