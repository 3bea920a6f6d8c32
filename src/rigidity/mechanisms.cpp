// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness and stability. It may call geometry/, contact/ and analysis/backbone.
#include "rigidity/mechanisms.hpp"

#include "contact/hertz_mindlin.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <deque>

namespace granpack::rigidity {

Eigen::VectorXd mechanism_vector(const Framework& f, const DivalentMechanism& m) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(f.columns);
    const int c = f.first_column[m.sphere];
    v.segment<3>(c) = m.velocity;
    if (f.friction) v.segment<3>(c + 3) = m.rotation;
    return v;
}

namespace {

/// Rows of one contact restricted to the columns of sphere s (rows_per_contact x dofs).
Eigen::MatrixXd own_block(const Packing& p, const Framework& f, int contact, int s) {
    const ContactState& c = p.contacts[contact];
    const ContactGeometry g = contact_geometry(p, c);
    Vec3 e[3];
    e[0] = g.n;
    if (f.friction) tangent_basis(g.n, e[1], e[2]);
    const double sign = s == c.i ? 1.0 : -1.0;
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(f.rows_per_contact(), f.dofs_per_sphere());
    for (int a = 0; a < f.rows_per_contact(); ++a) {
        B.block<1, 3>(a, 0) = sign * e[a].transpose();
        if (f.friction)
            B.block<1, 3>(a, 3) = contact::lever_arm(p.R[s], g.h) * g.n.cross(e[a]).transpose();
    }
    return B;
}

} // namespace

MechanismCount count_mechanisms(const Packing& p, const Framework& f, const SparseMatrix& G,
                                double kernel_tolerance) {
    MechanismCount out;
    const int n = static_cast<int>(p.size());
    const int c_max = f.friction ? 1 : 3;
    std::vector<std::vector<int>> touching(n); // framework contact indices per sphere
    for (int k = 0; k < f.n_contacts(); ++k) {
        const ContactState& c = p.contacts[f.contact_ids[k]];
        touching[c.i].push_back(k);
        touching[c.j].push_back(k);
    }
    out.core_contact.assign(f.n_contacts(), 1);
    std::vector<int> degree(n);
    for (int i = 0; i < n; ++i)
        degree[i] = static_cast<int>(touching[i].size());
    std::vector<char> peeled(n, 0);
    std::deque<int> queue;
    for (int i = 0; i < n; ++i)
        if (f.first_column[i] >= 0 && degree[i] <= c_max) queue.push_back(i);
    while (!queue.empty()) {
        const int s = queue.front();
        queue.pop_front();
        if (peeled[s] || degree[s] > c_max) continue;
        peeled[s] = 1;
        ++out.peeled_spheres;
        Eigen::MatrixXd block(f.rows_per_contact() * degree[s], f.dofs_per_sphere());
        int r = 0;
        for (int k : touching[s]) {
            if (!out.core_contact[k]) continue;
            block.middleRows(r, f.rows_per_contact()) = own_block(p, f, f.contact_ids[k], s);
            r += f.rows_per_contact();
            out.core_contact[k] = 0;
            const ContactState& c = p.contacts[f.contact_ids[k]];
            const int other = c.i == s ? c.j : c.i;
            --degree[other];
            if (f.first_column[other] >= 0 && !peeled[other] && degree[other] <= c_max)
                queue.push_back(other);
        }
        degree[s] = 0;
        if (r > 0) {
            Eigen::JacobiSVD<Eigen::MatrixXd> svd(block);
            svd.setThreshold(1e-10);
            if (svd.rank() < r) out.determined = false;
        }
        out.peeled_mechanisms += f.dofs_per_sphere() - r;
    }
    for (int i = 0; i < n; ++i)
        out.core_spheres += f.first_column[i] >= 0 && !peeled[i];
    if (out.core_spheres == 0)
        out.trivial = f.strains ? 3 : 0;
    else
        out.trivial = f.n_fixed == 0 ? 3 : 0;
    if (!f.friction) return out;

    // Divalent core spheres: exactly two core contacts.
    double Gmax = 0.0;
    for (int j = 0; j < G.outerSize(); ++j)
        for (SparseMatrix::InnerIterator it(G, j); it; ++it)
            Gmax = std::max(Gmax, std::abs(it.value()));
    std::vector<char> divalent(n, 0);
    for (int s = 0; s < n; ++s) {
        if (f.first_column[s] < 0 || peeled[s]) continue;
        int ks[2], m = 0;
        for (int k : touching[s])
            if (out.core_contact[k]) {
                if (m < 2) ks[m] = k;
                ++m;
            }
        if (m != 2) continue;
        divalent[s] = 1;
        ++out.divalent_spheres;
        DivalentMechanism d;
        d.sphere = s;
        d.contact_a = f.contact_ids[ks[0]];
        d.contact_b = f.contact_ids[ks[1]];
        // Outward normals from s to its two neighbours.
        auto normal_from = [&](int contact) {
            const ContactState& c = p.contacts[contact];
            const Vec3 nij = contact_geometry(p, c).n;
            return c.i == s ? nij : Vec3(-nij);
        };
        const Vec3 nj = normal_from(d.contact_a);
        const Vec3 nk = normal_from(d.contact_b);
        // Contact points at the lever arms l = R - h/2 of the contact law.
        const double lj =
            contact::lever_arm(p.R[s], contact_geometry(p, p.contacts[d.contact_a]).h);
        const double lk =
            contact::lever_arm(p.R[s], contact_geometry(p, p.contacts[d.contact_b]).h);
        d.e = (lk * nk - lj * nj).normalized();
        d.rotation = 2.0 * d.e;
        // v + Omega x l n = 0 at both contact points: v = l_j n_ij x Omega.
        d.velocity = lj * nj.cross(d.rotation);
        const double en = d.e.dot(nj);
        d.D = 2.0 * lj * std::sqrt(std::max(0.0, 1.0 - en * en));
        d.tan_alpha = std::sqrt(std::max(0.0, 1.0 - en * en)) / std::abs(en);
        if (d.tan_alpha > p.material.mu) ++out.divalent_cone_violations;
        const Eigen::VectorXd v = mechanism_vector(f, d);
        const Eigen::VectorXd Gv = G * v;
        double worst = 0.0;
        for (int k : touching[s])
            if (out.core_contact[k])
                for (int a = 0; a < 3; ++a)
                    worst = std::max(worst, std::abs(Gv[f.first_row(k) + a]));
        d.residual = worst / (v.norm() * Gmax);
        d.in_kernel = d.residual <= kernel_tolerance;
        out.divalent += d.in_kernel;
        out.mechanisms.push_back(d);
    }
    for (int k = 0; k < f.n_contacts(); ++k) {
        const ContactState& c = p.contacts[f.contact_ids[k]];
        if (out.core_contact[k] && divalent[c.i] && divalent[c.j]) ++out.divalent_pairs_touching;
    }
    return out;
}

} // namespace granpack::rigidity
