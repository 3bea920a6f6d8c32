// geometry/ owns the periodic cell, the packing state record, lattices and the geometric
// kernels on them (periodic pair search, bond orientation). It may call nothing else.
#include "geometry/state_check.hpp"

#include "geometry/pair_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>

namespace granpack {

namespace {

bool finite(const Vec3& x) {
    return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
}

struct TooManyPairs {};

std::uint64_t key(int i, int j) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) |
           static_cast<std::uint32_t>(j);
}

} // namespace

std::string first_non_finite(const Packing& p) {
    const char* axis = "xyz";
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(p.cell.L[a])) return std::string("cell length L_") + axis[a];
        if (!std::isfinite(p.cell.Ldot[a])) return std::string("cell rate Ldot_") + axis[a];
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
        // The index, and the id when the spheres have been renumbered (geometry/renumber.hpp).
        const std::string s =
            std::to_string(i) +
            (p.id.size() == p.size() ? " (id " + std::to_string(p.id[i]) + ")" : "");
        if (!finite(p.r[i])) return "position of sphere " + s;
        if (i < p.v.size() && !finite(p.v[i])) return "velocity of sphere " + s;
        if (i < p.omega.size() && !finite(p.omega[i])) return "angular velocity of sphere " + s;
        if (i < p.R.size() && !std::isfinite(p.R[i])) return "radius of sphere " + s;
    }
    for (std::size_t k = 0; k < p.contacts.size(); ++k) {
        const ContactState& c = p.contacts[k];
        if (!std::isfinite(c.N) || !std::isfinite(c.h) || !finite(c.T) || !finite(c.n))
            return "force of contact " + std::to_string(k) + " (" + std::to_string(c.i) + ", " +
                   std::to_string(c.j) + ")";
    }
    return {};
}

GeometryCheck check_geometry(const Packing& p) {
    GeometryCheck g;
    const std::size_t n = p.size();
    // Geometric overlap of every touching pair, by (i, j).
    struct Touch {
        double h;
        Vec3 normal;
        bool stored;
    };
    std::unordered_map<std::uint64_t, Touch> touching;
    const bool keep = !p.contacts.empty();
    if (keep) touching.reserve(p.contacts.size() + p.contacts.size() / 4);
    const double rc = 2.0 * p.max_radius();
    const std::size_t cap = 50 * std::max<std::size_t>(n, 1);
    try {
        for_each_pair_within(p.cell, p.r, rc, [&](int i, int j, const Vec3& d) {
            const double dist = d.norm();
            const double h = p.R[i] + p.R[j] - dist;
            if (!(h > 0.0)) return;
            if (++g.overlapping_pairs > cap) throw TooManyPairs{};
            const double rel = h / std::min(p.R[i], p.R[j]);
            if (rel > g.max_overlap) {
                g.max_overlap = rel;
                g.worst_i = i;
                g.worst_j = j;
            }
            if (!keep) return; // no stored contacts to compare with (text imports)
            const Vec3 nrm = dist > 0.0 ? Vec3(d / dist) : Vec3(Vec3::Zero());
            touching.emplace(key(i, j), Touch{h, nrm, false});
        });
    } catch (const TooManyPairs&) {
        g.gave_up = true;
        return g;
    }
    if (p.contacts.empty()) return g; // nothing stored: the contacts will be built from these
    auto note = [&](const std::string& s) {
        if (g.first_inconsistency.empty()) g.first_inconsistency = s;
    };
    for (const ContactState& c : p.contacts) {
        const auto it = touching.find(key(std::min(c.i, c.j), std::max(c.i, c.j)));
        std::ostringstream s;
        s.precision(6);
        if (it == touching.end()) {
            ++g.stored_inconsistent;
            s << "stored contact (" << c.i << ", " << c.j << ") with deflection " << c.h
              << ": the spheres do not touch";
            note(s.str());
            continue;
        }
        Touch& t = it->second;
        t.stored = true;
        // The geometric normal points from the smaller index to the larger one.
        const Vec3 nrm = c.i < c.j ? t.normal : Vec3(-t.normal);
        if (std::abs(c.h - t.h) > 1e-6 + 1e-3 * t.h || (c.n - nrm).norm() > 1e-6) {
            ++g.stored_inconsistent;
            s << "stored contact (" << c.i << ", " << c.j << ") has deflection " << c.h
              << " and normal (" << c.n[0] << ", " << c.n[1] << ", " << c.n[2]
              << "); the positions give " << t.h << " and (" << nrm[0] << ", " << nrm[1] << ", "
              << nrm[2] << ")";
            note(s.str());
        }
    }
    for (const auto& [k, t] : touching)
        if (!t.stored && t.h > 1e-9) ++g.touching_not_stored;
    if (g.touching_not_stored > 0)
        note(std::to_string(g.touching_not_stored) +
             " touching pairs (overlap > 1e-9 a) have no stored contact");
    return g;
}

} // namespace granpack
