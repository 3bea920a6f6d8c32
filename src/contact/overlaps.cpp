#include "contact/overlaps.hpp"

#include "contact/hertz_mindlin.hpp"
#include "geometry/pair_search.hpp"

#include <algorithm>

namespace granpack::contact {

void contacts_from_overlaps(Packing& p) {
    p.contacts.clear();
    if (p.r.empty()) return;
    const Law law = Law::from(p.material);
    const double rcut = 2.0 * p.max_radius() * (1.0 + 1e-9);
    for_each_pair_within(p.cell, p.r, rcut, [&](int i, int j, const Vec3& d) {
        const double r = d.norm();
        const double h = p.R[i] + p.R[j] - r;
        if (h <= 0.0) return;
        ContactState c;
        c.i = i;
        c.j = j;
        c.h = h;
        c.N = law.normal_force(h, Law::reduced_radius(p.R[i], p.R[j]));
        c.n = d / r;
        p.contacts.push_back(c);
    });
    // The search's order is that of its bins: sorted, the list does not depend on them.
    std::sort(p.contacts.begin(), p.contacts.end(),
              [](const ContactState& a, const ContactState& b) {
                  return a.i != b.i ? a.i < b.i : a.j < b.j;
              });
}

} // namespace granpack::contact
