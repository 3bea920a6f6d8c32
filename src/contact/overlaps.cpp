#include "contact/overlaps.hpp"

#include "contact/hertz_mindlin.hpp"
#include "geometry/pair_search.hpp"

#include <algorithm>
#include <vector>

namespace granpack::contact {

void contacts_from_overlaps(Packing& p) {
    p.contacts.clear();
    if (p.r.empty()) return;
    const Law law = Law::from(p.material);
    const double rcut = 2.0 * p.max_radius() * (1.0 + 1e-9);
    // In (i, j) order for any thread count (sorted_rows), as a sort of the bins' order gave.
    p.contacts =
        sorted_rows<ContactState>(PairRows(p.cell, p.r, rcut), [&](int i, int j, const Vec3& d,
                                                                   std::vector<ContactState>& out) {
            const double r = d.norm();
            const double h = p.R[i] + p.R[j] - r;
            if (h <= 0.0) return;
            ContactState c;
            c.i = i;
            c.j = j;
            c.h = h;
            c.N = law.normal_force(h, Law::reduced_radius(p.R[i], p.R[j]));
            c.n = d / r;
            out.push_back(c);
        });
}

} // namespace granpack::contact
