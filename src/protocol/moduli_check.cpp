// protocol/ owns the assembling procedures of MODEL.md section 6 as recipes of stages, and the
// numerical experiments that drive a packing (treatment II, the divalent test of appendix D, the
// finite-strain check of the elastic moduli). It may call every layer below it.
#include "protocol/moduli_check.hpp"

#include "analysis/backbone.hpp"
#include "analysis/forces.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/stress.hpp"
#include "geometry/renumber.hpp"
#include "md/dynamics.hpp"
#include "md/equilibrium.hpp"
#include "md/health.hpp"
#include "md/relax.hpp"
#include "protocol/recipe.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace granpack::protocol {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Pair = std::pair<int, int>;

Vec6 voigt_stress(const Eigen::Matrix3d& s) {
    Vec6 v;
    v << s(0, 0), s(1, 1), s(2, 2), 0.5 * (s(1, 2) + s(2, 1)), 0.5 * (s(0, 2) + s(2, 0)),
        0.5 * (s(0, 1) + s(1, 0));
    return v;
}

struct Relaxed {
    Vec6 sigma = Vec6::Zero();
    bool converged = false;
    long steps = 0;
    std::set<Pair> contacts; ///< touching pairs at the end
    std::set<Pair> sliding;  ///< of them at the Coulomb limit
};

/// Strain the cell by eps (diagonal, compression positive), affinely, loading the tangential
/// springs with the affine relative displacement (the MD law loads them from velocities, and
/// an imposed jump has none), then relax at fixed cell.
/// The progress line of a relaxation: each criterion against its threshold, and the kinetic
/// energy per particle split between backbone spheres and rattlers, translation and spin, with
/// the sphere that holds the most.
std::string progress_line(const Packing& p, const md::EquilibriumReport& r,
                          const std::vector<char>& rattler, const std::string& what, double time) {
    double kb_t = 0.0, kb_r = 0.0, kr_t = 0.0, kr_r = 0.0, kmax = -1.0;
    std::size_t imax = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double t = 0.5 * p.mass(i) * p.v[i].squaredNorm();
        const double w = 0.5 * p.inertia(i) * p.omega[i].squaredNorm();
        (rattler[i] ? kr_t : kb_t) += t;
        (rattler[i] ? kr_r : kb_r) += w;
        if (t + w > kmax) {
            kmax = t + w;
            imax = i;
        }
    }
    int touching = 0;
    for (const auto& c : p.contacts)
        if (c.h > 0.0 &&
            (static_cast<std::size_t>(c.i) == imax || static_cast<std::size_t>(c.j) == imax))
            ++touching;
    const double n = static_cast<double>(std::max<std::size_t>(p.size(), 1));
    std::ostringstream m;
    m << what << " t=" << time;
    for (const auto& c : r.criteria)
        if (std::isfinite(c.threshold))
            m << " " << c.name << "=" << c.value << (c.met() ? "<" : ">=") << c.threshold;
    m << " | KE/n backbone: transl " << kb_t / n << " spin " << kb_r / n << "; rattlers: transl "
      << kr_t / n << " spin " << kr_r / n << " | largest: sphere " << imax << " ("
      << (rattler[imax] ? "rattler" : "backbone") << ", " << touching << " contacts, "
      << (0.5 * p.inertia(imax) * p.omega[imax].squaredNorm() > 0.5 * kmax ? "spin" : "transl")
      << ")";
    return m.str();
}

Relaxed strain_and_relax(const Packing& p0, const Vec3& eps, const ModuliCheckOptions& o,
                         double force_tolerance, double kinetic_tolerance,
                         const std::vector<char>& rattler, const std::string& what) {
    Packing p = p0;
    p.cell.Ldot.setZero();
    for (auto& v : p.v)
        v.setZero();
    for (auto& w : p.omega)
        w.setZero();
    const contact::Law law = contact::Law::from(p.material);
    if (!p.material.frictionless()) {
        for (auto& c : p.contacts) {
            if (c.h <= 0.0) continue;
            const Vec3 d = p.cell.branch(p.r[c.i], p.r[c.j]);
            const Vec3 n = d.normalized();
            // Relative displacement of i with respect to j: eps . r_ij (rigidity_matrix's sign).
            const Vec3 du = eps.cwiseProduct(d);
            const double Rs = contact::Law::reduced_radius(p.R[c.i], p.R[c.j]);
            const double kt = law.kt_ratio * law.normal_stiffness(c.h, Rs);
            c.T += kt * (du - du.dot(n) * n);
        }
    }
    const Vec3 scale = Vec3::Ones() - eps;
    p.cell.L = p.cell.L.cwiseProduct(scale);
    for (auto& r : p.r)
        r = p.cell.wrap(r.cwiseProduct(scale));

    RecipeParams rp;
    rp.dt_factor = o.dt_factor;
    rp.threads = o.threads;
    const auto engine = md::make_dynamics(p, md_options(rp, false));
    const md::HealthMonitor health(p, "moduli check", knobs(p, rp));
    md::EquilibriumThresholds thr;
    thr.force = force_tolerance;
    thr.moment = force_tolerance;
    thr.stress = std::numeric_limits<double>::infinity(); // the cell is held: no stress target
    thr.kinetic = kinetic_tolerance;
    const int interval = std::max(1, o.check_interval);
    const long every = std::max<long>(interval, o.progress_every);
    Relaxed out;
    md::RelaxRule rule; // until the criteria hold at the held cell
    rule.block = interval;
    rule.max_steps = static_cast<long>(std::ceil(o.max_time / engine->dt()));
    rule.look = [&](long steps) {
        out.steps = steps;
        for (const auto& c : p.contacts)
            if (analysis::at_coulomb_limit(c, p.material.mu)) out.sliding.insert({c.i, c.j});
        const md::EquilibriumReport r = md::check_equilibrium(p, thr);
        if (o.progress && out.steps % every < interval)
            o.progress(
                progress_line(p, r, rattler, what, static_cast<double>(out.steps) * engine->dt()));
        return r.all_met() ? md::Next::stop : md::Next::go_on;
    };
    out.converged = md::relax(*engine, p, health, rule).stopped;
    if (o.progress)
        o.progress(progress_line(p, md::check_equilibrium(p, thr), rattler,
                                 what + (out.converged ? " converged" : " NOT converged"),
                                 static_cast<double>(out.steps) * engine->dt()));
    out.sigma = voigt_stress(contact::stress(p).contact);
    for (const auto& c : p.contacts)
        if (c.N > 0.0) out.contacts.insert({c.i, c.j});
    return out;
}

double relative(const Vec6& a, const Vec6& ref) {
    const double n = ref.norm();
    return n > 0.0 ? (a - ref).norm() / n : 0.0;
}

/// The packing without its rattlers and their contacts (treatment III, MODEL.md section 7).
Packing without_rattlers(const Packing& p, const std::vector<char>& rattler) {
    Packing q = p;
    q.r.clear();
    q.v.clear();
    q.omega.clear();
    q.R.clear();
    q.id.clear();
    q.contacts.clear();
    const std::vector<std::int64_t> id = sphere_ids(p);
    std::vector<int> index(p.size(), -1);
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (rattler[i]) continue;
        index[i] = static_cast<int>(q.r.size());
        q.r.push_back(p.r[i]);
        q.v.push_back(p.v[i]);
        q.omega.push_back(p.omega[i]);
        q.R.push_back(p.R[i]);
        q.id.push_back(id[i]);
    }
    for (const auto& c : p.contacts) {
        const int i = index[static_cast<std::size_t>(c.i)],
                  j = index[static_cast<std::size_t>(c.j)];
        if (i < 0 || j < 0) continue;
        ContactState k = c;
        k.i = i;
        k.j = j;
        q.contacts.push_back(k);
    }
    return q;
}

} // namespace

ModuliCheck check_moduli_md(const Packing& given, const rigidity::Moduli& m,
                            const ModuliCheckOptions& o) {
    if (!m.solved) throw std::invalid_argument("moduli check: the static tensor was not solved");
    if (!(o.strain >= 0.0 && o.strain < 1e-2))
        throw std::invalid_argument("moduli check: strain must lie in [0, 1e-2)");
    const auto t0 = std::chrono::steady_clock::now();
    ModuliCheck out;
    int force_carrying = 0;
    for (const auto& c : given.contacts)
        if (c.N > 0.0) {
            out.mean_deflection += c.h;
            ++force_carrying;
        }
    if (force_carrying > 0) out.mean_deflection /= force_carrying;
    // The tensor is the backbone's: rattlers carry no part of the stress increments. Relaxed
    // with the backbone, a rattler that the strain jump kicks off its weak contacts flies on in
    // its cage without any contact, so without any damping (MODEL.md section 2: the only
    // dissipation is the contacts' normal viscosity and sliding), and its kinetic energy
    // stays above the check's criterion (D at n = 1372: ~3e-16 against 9e-17 P a^3 per sphere,
    // from one rattler with no contact, while forces and moments were met). The check relaxes
    // the backbone alone (treatment III), the system the tensor describes.
    std::vector<char> rattler = analysis::find_backbone(given).rattler;
    out.rattlers_removed =
        o.keep_rattlers ? 0 : static_cast<int>(std::count(rattler.begin(), rattler.end(), 1));
    const Packing p = o.keep_rattlers ? given : without_rattlers(given, rattler);
    if (!o.keep_rattlers) rattler.assign(p.size(), 0);
    std::set<Pair> start, start_sliding;
    for (const auto& c : p.contacts)
        if (c.N > 0.0) {
            start.insert({c.i, c.j});
            if (analysis::at_coulomb_limit(c, p.material.mu)) start_sliding.insert({c.i, c.j});
        }
    // Frictional: the tangential increment ~ (e/h) N takes every contact whose mobilisation
    // |T|/(mu N) lies within ~ e/h of 1 to the Coulomb limit. D at n = 1372, 1 kPa: c = 0.002
    // (e = 2.6e-8) made 114 contacts slide, deviatoric -7.2 %; e = 5e-9, 6-12, -0.79 %;
    // c = 1e-4 (e = 1.3e-9), 0-2, below 0.5 %. Frictionless: the weakest contacts open, and
    // near isostaticity each one changes G: A at n = 1372, 10 kPa, c = 0.02 (e = 8.8e-7) gave
    // the deviatoric modulus -2.9 % and -9.5 % (seeds 1, 2; 1-5 contacts opened), e = 1e-7
    // -1.8 % and -0.56 % (docs/results/mechanics1372).
    const double c_strain = p.material.frictionless() ? 0.002 : 1e-4;
    // A frictionless packing's shear modulus is tiny (A: G a/<K_N> ~ 0.005), so forces left at
    // 1e-3 <K_N> e a leave its soft shear modes unrelaxed: A s1 (n = 1372, 10 kPa) gave the
    // deviatoric modulus +5.8 % high with it, +0.25 % with 3.2e-4.
    const double c_force = p.material.frictionless() ? 3e-4 : 1e-3;
    out.strain = o.strain > 0.0 ? o.strain : std::min(1e-6, c_strain * out.mean_deflection);
    out.force_tolerance =
        o.force_tolerance > 0.0 ? o.force_tolerance : c_force * m.mean_KN * out.strain;
    out.kinetic_tolerance = o.kinetic_tolerance > 0.0
                                ? o.kinetic_tolerance
                                : out.force_tolerance * out.force_tolerance / m.mean_KN;
    if (!(out.strain > 0.0)) throw std::invalid_argument("moduli check: no deflection to scale e");
    const double e = out.strain;
    const rigidity::TensorSummary& ref = m.has_K2 ? m.K1K2 : m.K1;
    struct Spec {
        const char* name;
        Vec3 S;
        const char* modulus;
    };
    const Spec specs[] = {{"isotropic", Vec3(1, 1, 1), "B"},
                          {"axial_x", Vec3(1, 0, 0), "C11"},
                          {"deviatoric_xy", Vec3(1, -1, 0), "(C11+C22-C12-C21)/4"}};
    auto scalar = [](const std::string& name, const Vec6& ds) {
        if (name == "isotropic") return (ds[0] + ds[1] + ds[2]) / 9.0; // dp / d(tr eps)
        if (name == "axial_x") return ds[0];
        return 0.25 * (ds[0] - ds[1]);
    };
    for (const auto& s : specs) {
        ModuliCheckCase c;
        c.name = s.name;
        c.pattern = s.S;
        c.modulus = s.modulus;
        const Relaxed plus = strain_and_relax(p, e * s.S, o, out.force_tolerance,
                                              out.kinetic_tolerance, rattler, c.name + " +e");
        const Relaxed minus = strain_and_relax(p, -e * s.S, o, out.force_tolerance,
                                               out.kinetic_tolerance, rattler, c.name + " -e");
        c.dsigma_md = (plus.sigma - minus.sigma) / (2.0 * e);
        Vec6 e6 = Vec6::Zero();
        e6.head<3>() = s.S;
        c.dsigma_K1 = m.K1.C * e6;
        c.dsigma_K1K2 = ref.C * e6;
        c.rel_diff_K1 = relative(c.dsigma_md, c.dsigma_K1);
        c.rel_diff_K1K2 = relative(c.dsigma_md, c.dsigma_K1K2);
        c.modulus_md = scalar(c.name, c.dsigma_md);
        c.modulus_K1 = scalar(c.name, c.dsigma_K1);
        c.modulus_K1K2 = scalar(c.name, c.dsigma_K1K2);
        c.modulus_rel_diff = (c.modulus_md - c.modulus_K1K2) / c.modulus_K1K2;
        c.converged = plus.converged && minus.converged;
        c.steps = plus.steps + minus.steps;
        for (const Relaxed* r : {&plus, &minus}) {
            for (const auto& k : r->sliding)
                c.newly_sliding +=
                    !start_sliding.count(k) && !(r == &minus && plus.sliding.count(k));
            for (const auto& k : start)
                c.opened += !r->contacts.count(k);
            for (const auto& k : r->contacts)
                c.formed += !start.count(k);
        }
        out.max_rel_diff = std::max(out.max_rel_diff, c.rel_diff_K1K2);
        out.max_modulus_rel_diff = std::max(out.max_modulus_rel_diff, std::abs(c.modulus_rel_diff));
        out.all_converged = out.all_converged && c.converged;
        out.cases.push_back(c);
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

nlohmann::json to_json(const ModuliCheck& c, const ModuliCheckOptions& o) {
    auto vec = [](const Vec6& v) {
        nlohmann::json a = nlohmann::json::array();
        for (int i = 0; i < 6; ++i)
            a.push_back(v[i]);
        return a;
    };
    nlohmann::json cases = nlohmann::json::array();
    for (const auto& k : c.cases)
        cases.push_back({{"name", k.name},
                         {"pattern", {k.pattern.x(), k.pattern.y(), k.pattern.z()}},
                         {"modulus", k.modulus},
                         {"dsigma_md", vec(k.dsigma_md)},
                         {"dsigma_K1", vec(k.dsigma_K1)},
                         {"dsigma_K1_K2", vec(k.dsigma_K1K2)},
                         {"modulus_md", k.modulus_md},
                         {"modulus_K1", k.modulus_K1},
                         {"modulus_K1_K2", k.modulus_K1K2},
                         {"rel_diff_K1", k.rel_diff_K1},
                         {"rel_diff_K1_K2", k.rel_diff_K1K2},
                         {"modulus_rel_diff", k.modulus_rel_diff},
                         {"converged", k.converged},
                         {"md_steps", k.steps},
                         {"newly_sliding", k.newly_sliding},
                         {"opened", k.opened},
                         {"formed", k.formed}});
    return {{"check_md",
             {{"strain", c.strain},
              {"strain_requested", o.strain},
              {"mean_deflection", c.mean_deflection},
              {"rattlers_removed", c.rattlers_removed},
              {"force_tolerance", c.force_tolerance},
              {"kinetic_tolerance", c.kinetic_tolerance},
              {"max_time", o.max_time},
              {"cases", cases},
              {"max_rel_diff", c.max_rel_diff},
              {"max_modulus_rel_diff", c.max_modulus_rel_diff},
              {"all_converged", c.all_converged},
              {"seconds", c.seconds}}}};
}

} // namespace granpack::protocol
