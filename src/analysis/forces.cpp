#include "analysis/forces.hpp"

#include <algorithm>

#include <cmath>

namespace granpack::analysis {

namespace {
/// Accumulate one class of contacts: `select(k)` says whether contact k belongs to it.
template <class Select>
ContactClassForces class_forces(const Packing& p, const Backbone& b, double meanN_all,
                                Select select) {
    ContactClassForces c;
    double s1 = 0.0, s53 = 0.0, s2 = 0.0, m1 = 0.0, m2 = 0.0;
    int above = 0, below = 0, sliding = 0;
    for (std::size_t k = 0; k < p.contacts.size(); ++k) {
        if (!b.contact_in_backbone[k] || !select(k)) continue;
        const auto& cs = p.contacts[k];
        ++c.n_contacts;
        s1 += cs.N;
        s53 += std::pow(cs.N, 5.0 / 3.0);
        s2 += cs.N * cs.N;
        const double T = cs.T.norm();
        const double mob = T / cs.N; // mobilisation of friction
        sliding += at_coulomb_limit(cs, p.material.mu);
        if (cs.N > meanN_all) {
            ++above;
            m1 += mob;
        } else {
            ++below;
            m2 += mob;
        }
    }
    if (c.n_contacts == 0) return c;
    const double nc = c.n_contacts;
    c.mean_N = s1 / nc;
    c.Z_5_3 = (s53 / nc) / std::pow(c.mean_N, 5.0 / 3.0);
    c.Z_2 = (s2 / nc) / (c.mean_N * c.mean_N);
    c.X1 = above / nc;
    c.M1 = above > 0 ? m1 / above : 0.0;
    c.M2 = below > 0 ? m2 / below : 0.0;
    c.sliding_fraction = sliding / nc;
    return c;
}
} // namespace

ForceStatistics force_statistics(const Packing& p, const Backbone& b, const ForceOptions& opt) {
    ForceStatistics s;
    const auto& cs = p.contacts;
    s.all = class_forces(p, b, 0.0, [](std::size_t) { return true; });
    // M1, M2, X1 split at the all-contact mean, so recompute with the threshold known.
    s.all = class_forces(p, b, s.all.mean_N, [](std::size_t) { return true; });
    const double meanN = s.all.mean_N;
    auto of_coordination = [&](int k_contacts) {
        return [&, k_contacts](std::size_t k) {
            return b.backbone_contacts[cs[k].i] == k_contacts ||
                   b.backbone_contacts[cs[k].j] == k_contacts;
        };
    };
    s.two = class_forces(p, b, meanN, of_coordination(2));
    s.three = class_forces(p, b, meanN, of_coordination(3));

    s.bin_width = opt.f_max / opt.bins;
    s.f.resize(opt.bins);
    s.P_f.assign(opt.bins, 0.0);
    for (int k = 0; k < opt.bins; ++k)
        s.f[k] = (k + 0.5) * s.bin_width;
    if (s.all.n_contacts > 0) {
        int beyond = 0;
        for (std::size_t k = 0; k < cs.size(); ++k) {
            if (!b.contact_in_backbone[k]) continue;
            const double f = cs[k].N / meanN;
            const int bin = static_cast<int>(f / s.bin_width);
            if (bin < opt.bins)
                s.P_f[bin] += 1.0;
            else
                ++beyond;
        }
        for (double& v : s.P_f)
            v /= s.all.n_contacts * s.bin_width;
        s.beyond_f_max = static_cast<double>(beyond) / s.all.n_contacts;
    }
    // The pressure check uses every force-carrying contact, as the virial does.
    double sumN = 0.0;
    int nN = 0;
    for (const auto& c : cs)
        if (c.N > 0.0) {
            sumN += c.N;
            ++nN;
        }
    if (nN > 0 && p.size() > 0) {
        const double z_all = 2.0 * nN / static_cast<double>(p.size());
        const bool equal = std::all_of(p.R.begin(), p.R.end(), [&](double x) { return x == 0.5; });
        if (equal) {
            s.pressure_z_phi_N = z_all * p.phi() * (sumN / nN) / M_PI;
        } else {
            // Unequal spheres: P = n z <N l> / (6 V) with l = R_i + R_j, i.e.
            // z Phi <N l> / (pi <d^3>), the same check with the contact's lever R_i + R_j.
            double sumNl = 0.0, d3 = 0.0;
            for (const auto& c : cs)
                if (c.N > 0.0) sumNl += c.N * (p.R[c.i] + p.R[c.j]);
            for (double R : p.R)
                d3 += 8.0 * R * R * R;
            d3 /= static_cast<double>(p.size());
            s.pressure_z_phi_N = z_all * p.phi() * (sumNl / nN) / (M_PI * d3);
        }
    }
    return s;
}

} // namespace granpack::analysis
