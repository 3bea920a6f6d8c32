// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness and stability. It may call geometry/, contact/ and analysis/backbone.
#include "rigidity/framework.hpp"

#include "contact/hertz_mindlin.hpp"

#include <cmath>
#include <stdexcept>

namespace granpack::rigidity {

Framework make_framework(const Packing& p, const std::vector<char>& free,
                         const std::vector<char>& fixed, const std::vector<char>& use_contact,
                         bool strains) {
    const int n = static_cast<int>(p.size());
    if ((!free.empty() && static_cast<int>(free.size()) != n) ||
        (!fixed.empty() && static_cast<int>(fixed.size()) != n) ||
        (!use_contact.empty() && use_contact.size() != p.contacts.size()))
        throw std::invalid_argument("rigidity::make_framework: mask sizes do not match packing");
    Framework f;
    f.friction = !p.material.frictionless();
    f.strains = strains;
    f.first_column.assign(n, -1);
    f.present.assign(n, 0);
    int col = 0;
    for (int i = 0; i < n; ++i) {
        const bool is_fixed = !fixed.empty() && fixed[i];
        const bool is_free = !is_fixed && (free.empty() || free[i]);
        if (is_free) {
            f.first_column[i] = col;
            col += f.dofs_per_sphere();
            ++f.n_free;
        }
        if (is_free || is_fixed) f.present[i] = 1;
        f.n_fixed += is_fixed;
    }
    f.columns = col + (strains ? 3 : 0);
    for (std::size_t c = 0; c < p.contacts.size(); ++c) {
        const auto& cs = p.contacts[c];
        if (cs.N <= 0.0 || (!use_contact.empty() && !use_contact[c])) continue;
        if (!f.present[cs.i] || !f.present[cs.j]) continue;
        if (f.first_column[cs.i] < 0 && f.first_column[cs.j] < 0) continue; // fixed-fixed
        f.contact_ids.push_back(static_cast<int>(c));
    }
    f.rows = f.rows_per_contact() * f.n_contacts();
    return f;
}

Framework whole_framework(const Packing& p) {
    return make_framework(p, {}, {}, {}, true);
}

Framework backbone_framework(const Packing& p, const analysis::Backbone& b) {
    std::vector<char> free(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        free[i] = !b.rattler[i];
    return make_framework(p, free, {}, b.contact_in_backbone, true);
}

ContactGeometry contact_geometry(const Packing& p, const ContactState& c) {
    ContactGeometry g;
    g.branch = p.cell.branch(p.r[c.i], p.r[c.j]);
    g.r = g.branch.norm();
    g.n = g.branch / g.r;
    g.h = p.R[c.i] + p.R[c.j] - g.r;
    return g;
}

void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2) {
    // Cross with the coordinate axis least aligned with n: never degenerate.
    int a = 0;
    for (int b = 1; b < 3; ++b)
        if (std::abs(n[b]) < std::abs(n[a])) a = b;
    t1 = n.cross(Vec3::Unit(a)).normalized();
    t2 = n.cross(t1);
}

SparseMatrix rigidity_matrix(const Packing& p, const Framework& f) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(static_cast<std::size_t>(f.rows) * (f.friction ? 15 : 9));
    for (int k = 0; k < f.n_contacts(); ++k) {
        const ContactState& c = p.contacts[f.contact_ids[k]];
        const ContactGeometry g = contact_geometry(p, c);
        Vec3 e[3];
        e[0] = g.n;
        if (f.friction) tangent_basis(g.n, e[1], e[2]);
        const int ci = f.first_column[c.i];
        const int cj = f.first_column[c.j];
        for (int a = 0; a < f.rows_per_contact(); ++a) {
            const int row = f.first_row(k) + a;
            // dtheta . (l n x e) is the component along e of dtheta x l n, l the lever arm
            // of contact::evaluate (R - h/2), so that G is the law's own kinematics.
            const Vec3 arm = g.n.cross(e[a]);
            for (int b = 0; b < 3; ++b) {
                if (ci >= 0) {
                    trip.emplace_back(row, ci + b, e[a][b]);
                    if (f.friction && a > 0)
                        trip.emplace_back(row, ci + 3 + b,
                                          contact::lever_arm(p.R[c.i], g.h) * arm[b]);
                }
                if (cj >= 0) {
                    trip.emplace_back(row, cj + b, -e[a][b]);
                    if (f.friction && a > 0)
                        trip.emplace_back(row, cj + 3 + b,
                                          contact::lever_arm(p.R[c.j], g.h) * arm[b]);
                }
                if (f.strains) trip.emplace_back(row, f.strain_column(b), e[a][b] * g.branch[b]);
            }
        }
    }
    SparseMatrix G(f.rows, f.columns);
    G.setFromTriplets(trip.begin(), trip.end());
    G.prune(0.0); // exact zeros (axis-aligned normals) would only slow the factorisations
    return G;
}

} // namespace granpack::rigidity
