// io/ owns files: the HDF5 packing file (docs/FORMAT.md) and the exchange formats of
// docs/IMPORT_EXPORT.md. It reads and writes Packings and never decides physics.
#include "io/validate.hpp"

#include "io/packing_file.hpp"

#include "contact/overlaps.hpp"
#include "geometry/state_check.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace granpack::io {

namespace {

constexpr double kMaxBins = 1e7;

[[noreturn]] void fail(const std::string& path, const std::string& field, const std::string& why) {
    throw FileError(path + ": field '" + field + "': " + why);
}

bool finite(const Vec3& x) {
    return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
}

std::string show(const Vec3& x) {
    return fmt::format("({}, {}, {})", x[0], x[1], x[2]);
}

/// Every component of a per-sphere vector finite; `name` is the dataset's name.
void check_finite(const std::vector<Vec3>& v, const std::string& path, const char* name) {
    for (std::size_t i = 0; i < v.size(); ++i)
        if (!finite(v[i]))
            fail(path, name, fmt::format("sphere {} has a non-finite value {}", i, show(v[i])));
}

} // namespace

void validate_packing(const Packing& p, const std::string& path) {
    const std::size_t n = p.r.size();
    if (n == 0) fail(path, "particles/position", "the packing has no spheres (n = 0)");
    if (p.R.size() != n)
        fail(path, "particles/radius", fmt::format("{} radii for {} positions", p.R.size(), n));
    if (p.v.size() != n)
        fail(path, "particles/velocity",
             fmt::format("{} velocities for {} positions", p.v.size(), n));
    if (p.omega.size() != n)
        fail(path, "particles/angular_velocity",
             fmt::format("{} angular velocities for {} positions", p.omega.size(), n));
    if (!p.id.empty()) {
        if (p.id.size() != n)
            fail(path, "particles/id", fmt::format("{} ids for {} positions", p.id.size(), n));
        for (std::size_t i = 0; i < n; ++i)
            if (p.id[i] < 1)
                fail(path, "particles/id",
                     fmt::format("sphere {}: id {} is not positive (ids are 1-based)", i, p.id[i]));
        std::vector<std::int64_t> sorted = p.id;
        std::sort(sorted.begin(), sorted.end());
        const auto twice = std::adjacent_find(sorted.begin(), sorted.end());
        if (twice != sorted.end())
            fail(path, "particles/id", fmt::format("id {} is given to two spheres", *twice));
    }
    double Rmax = 0.0;
    std::size_t imax = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double R = p.R[i];
        if (!std::isfinite(R))
            fail(path, "particles/radius", fmt::format("sphere {}: radius {} is not finite", i, R));
        if (!(R > 0.0))
            fail(path, "particles/radius",
                 fmt::format("sphere {}: radius {} is not positive", i, R));
        if (R > Rmax) {
            Rmax = R;
            imax = i;
        }
    }
    for (int a = 0; a < 3; ++a) {
        const double L = p.cell.L[a];
        const char axis = "xyz"[a];
        if (!std::isfinite(L))
            fail(path, "cell/L", fmt::format("L_{} = {} is not finite", axis, L));
        if (!(L > 0.0)) fail(path, "cell/L", fmt::format("L_{} = {} is not positive", axis, L));
        // Either may be the wrong one (a radius of 1e300, a cell of 1e-300): name both.
        if (L < 2.0 * Rmax)
            fail(path, "cell/L",
                 fmt::format("L_{} = {} is smaller than the largest diameter {} (field "
                             "'particles/radius', sphere {}): a sphere would overlap its own "
                             "periodic image",
                             axis, L, 2.0 * Rmax, imax));
        if (!std::isfinite(p.cell.Ldot[a]))
            fail(path, "cell/Ldot",
                 fmt::format("Ldot_{} = {} is not finite", axis, p.cell.Ldot[a]));
    }
    // The neighbour searches of analysis/ bin the cell in cubes of side >= min(1, 2 R_max)
    // (the bond cut-offs are ~1 a): a dilute cell of 1e30 such cubes would overflow the bin
    // count. 1e7 bins is far above any packing (10^6 spheres at Phi = 0.6 need ~1e6).
    const double bin = std::min(1.0, 2.0 * Rmax);
    const double bins = (p.cell.L[0] / bin) * (p.cell.L[1] / bin) * (p.cell.L[2] / bin);
    if (!(bins <= kMaxBins))
        fail(path, "cell/L",
             fmt::format("the cell {} x {} x {} holds {:.3g} cubes of side min(1, 2 R_max) = "
                         "{}, more than {:.0e}: far too dilute for a packing",
                         p.cell.L[0], p.cell.L[1], p.cell.L[2], bins, bin, kMaxBins));
    // Stored positions are wrapped into [0, L); one cell length of slack either side keeps any
    // file written between two wraps readable while refusing what no periodic image explains.
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& r = p.r[i];
        if (!finite(r))
            fail(path, "particles/position",
                 fmt::format("sphere {} is at {}: not finite", i, show(r)));
        for (int a = 0; a < 3; ++a)
            if (r[a] < -p.cell.L[a] || r[a] > 2.0 * p.cell.L[a])
                fail(path, "particles/position",
                     fmt::format("sphere {} is at {}: outside the cell [0, {}) along {}", i,
                                 show(r), p.cell.L[a], "xyz"[a]));
    }
    check_finite(p.v, path, "particles/velocity");
    check_finite(p.omega, path, "particles/angular_velocity");

    const Material& m = p.material;
    if (!(std::isfinite(m.kappa) && m.kappa > 0.0))
        fail(path, "material@kappa", fmt::format("kappa = {} must be finite and > 0", m.kappa));
    if (!(m.mu >= 0.0))
        fail(path, "material@mu", fmt::format("mu = {} must be >= 0 (inf: no sliding)", m.mu));
    if (!(m.nu > -1.0 && m.nu <= 0.5))
        fail(path, "material@nu", fmt::format("nu = {} must lie in (-1, 0.5]", m.nu));
    if (!(std::isfinite(m.zeta) && m.zeta >= 0.0))
        fail(path, "material@zeta", fmt::format("zeta = {} must be finite and >= 0", m.zeta));
    if (!std::isfinite(p.pressure_kPa))
        fail(path, "material@pressure_kPa", fmt::format("{} is not finite", p.pressure_kPa));
    if (!std::isfinite(p.pressure_target))
        fail(path, "material@pressure_target", fmt::format("{} is not finite", p.pressure_target));
    if (!std::isfinite(p.time)) fail(path, "@time", fmt::format("{} is not finite", p.time));

    const int ni = static_cast<int>(n);
    for (std::size_t k = 0; k < p.contacts.size(); ++k) {
        const ContactState& c = p.contacts[k];
        if (c.i < 0 || c.j < 0 || c.i >= ni || c.j >= ni || c.i == c.j)
            fail(path, "contacts/pairs",
                 fmt::format("row {} ({}, {}) names a sphere out of range 0..{} or a sphere "
                             "with itself",
                             k, c.i, c.j, n - 1));
        if (!std::isfinite(c.N))
            fail(path, "contacts/normal_force", fmt::format("row {}: {} is not finite", k, c.N));
        if (!std::isfinite(c.h))
            fail(path, "contacts/deflection", fmt::format("row {}: {} is not finite", k, c.h));
        if (!finite(c.T))
            fail(path, "contacts/tangential_force",
                 fmt::format("row {}: {} is not finite", k, show(c.T)));
        if (!finite(c.n))
            fail(path, "contacts/normal", fmt::format("row {}: {} is not finite", k, show(c.n)));
    }
}

void warn(const std::string& path, const std::string& what) {
    fmt::print(stderr, "granpack: warning: {}: {}\n", path, what);
}

bool check_geometry_on_entry(Packing& p, const std::string& path) {
    const GeometryCheck g = check_geometry(p);
    if (g.gave_up)
        fail(path, "particles/position",
             fmt::format("more than 50 overlapping pairs per sphere (n = {}): the spheres are "
                         "piled onto each other, not packed",
                         p.size()));
    if (g.max_overlap > kOverlapRefused)
        fail(path, "particles/position",
             fmt::format("spheres {} and {} overlap by {:.3g} of the smaller radius (more than "
                         "{}): not a packing of elastic spheres (positions or cell scaled "
                         "wrongly?)",
                         g.worst_i, g.worst_j, g.max_overlap, kOverlapRefused));
    if (g.max_overlap > kOverlapFlagged)
        warn(path, fmt::format("spheres {} and {} overlap by {:.3g} of the smaller radius ({} "
                               "pairs overlap): far beyond small Hertz deflections (flagged "
                               "above {}); are the positions or the cell scaled wrongly?",
                               g.worst_i, g.worst_j, g.max_overlap, g.overlapping_pairs,
                               kOverlapFlagged));
    if (p.contacts.empty() || g.contacts_consistent()) return false;
    warn(path,
         fmt::format("field 'contacts': {} of the {} stored contacts disagree with the positions "
                     "and {} touching pairs are not stored (first: {}); the contacts are rebuilt "
                     "from the overlaps, with Hertz forces and no tangential force",
                     g.stored_inconsistent, p.contacts.size(), g.touching_not_stored,
                     g.first_inconsistency));
    contact::contacts_from_overlaps(p);
    return true;
}

} // namespace granpack::io
