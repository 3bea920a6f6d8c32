// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness and stability. It may call geometry/, contact/ and analysis/backbone.
#include "rigidity/rigidity.hpp"

#include <chrono>
#include <cmath>

namespace granpack::rigidity {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

FrameworkCounts count_framework(const Packing& p, const Framework& f, const Options& o) {
    FrameworkCounts c;
    c.spheres = f.n_free;
    c.Nc = f.n_contacts();
    c.Nf = f.columns;
    c.rows = f.rows;
    const SparseMatrix G = rigidity_matrix(p, f);
    const RankResult rr = sparse_rank(G, o.rank_tolerance);
    c.rank_seconds = rr.seconds;
    c.rank = rr.rank;
    c.rank_tolerance = rr.tolerance;
    c.k = f.columns - rr.rank;
    c.h = f.rows - rr.rank;
    c.geometric = count_mechanisms(p, f, G, o.kernel_tolerance);
    c.identity_holds = c.geometric.determined && c.geometric.total() == c.k;
    return c;
}

Report analyze(const Packing& p, const Options& o) {
    Report r;
    r.frictional = !p.material.frictionless();
    r.n = static_cast<int>(p.size());
    const analysis::Backbone b = analysis::find_backbone(p, o.rattler_tolerance);
    r.n_backbone = b.n - b.n_rattlers;
    r.x0 = b.x0;
    r.z = b.z;
    r.z_star = b.z_star;
    for (int i = 0; i < b.n; ++i)
        r.x2n += !b.rattler[i] && b.backbone_contacts[i] == 2;
    r.x2 = r.n > 0 ? static_cast<double>(r.x2n) / r.n : 0.0;
    const double one_x0 = 1.0 - r.x0;
    r.z_double_star = one_x0 > 0.0 ? r.z_star + 2.0 * r.x2 / (3.0 * one_x0) : 0.0;
    r.z0_star = one_x0 > 0.0 ? 4.0 - 2.0 * r.x2 / (3.0 * one_x0) : 0.0;
    r.z0 = 4.0 * one_x0 - 2.0 * r.x2 / 3.0;
    r.Nf_star = (r.frictional ? 6.0 : 3.0) * r.n_backbone + 3.0;

    auto t_step = std::chrono::steady_clock::now();
    auto step_done = [&](const char* step) {
        if (o.progress) o.progress(step, seconds_since(t_step));
        t_step = std::chrono::steady_clock::now();
    };
    const Framework fb = backbone_framework(p, b);
    r.backbone = count_framework(p, fb, o);
    step_done("backbone rank and mechanisms");
    if (r.frictional) {
        r.h_predicted = 1.5 * r.n_backbone * (r.z_double_star - 4.0);
        // Integer form of (3/2) n_b (z** - 4) = 3 N_c - 6 n_b + x2 n: no rounding in the test.
        r.h_formula_exact = r.backbone.h == 3L * r.backbone.Nc - 6L * r.n_backbone + r.x2n;
    } else {
        r.h_predicted = 0.5 * r.n_backbone * (r.z_star - 6.0);
        r.h_formula_exact = r.backbone.h == static_cast<long>(r.backbone.Nc) - 3L * r.n_backbone;
    }
    r.h_over_Nf_star = r.Nf_star > 0.0 ? r.backbone.h / r.Nf_star : 0.0;

    double sN = 0.0, sN53 = 0.0;
    int m = 0;
    for (const auto& c : p.contacts)
        if (c.N > 0.0) {
            sN += c.N;
            sN53 += std::pow(c.N, 5.0 / 3.0);
            ++m;
        }
    r.Z53 = m > 0 ? (sN53 / m) / std::pow(sN / m, 5.0 / 3.0) : 0.0;
    r.phi = r.n > 0 ? p.phi() : 0.0;
    r.delta_phi = r.z > 0.0 ? std::pow(3.0, 5.0 / 3.0) * std::cbrt(r.phi) * r.Z53 *
                                  std::pow(M_PI / r.z, 2.0 / 3.0) / p.material.kappa
                            : 0.0;

    if (o.whole_packing) {
        r.whole = count_framework(p, whole_framework(p), o);
        r.has_whole = true;
        step_done("whole-packing rank");
    }
    if (o.stability && fb.n_free > 0) {
        const auto t0 = std::chrono::steady_clock::now();
        const SparseMatrix G = rigidity_matrix(p, fb);
        const SparseMatrix K1 = constitutive_stiffness(G, contact_stiffness(p, fb));
        r.K1 = stability(fb, K1, r.backbone.geometric, o.pivot_tolerance);
        const SparseMatrix K2 = geometric_stiffness(p, fb);
        const SparseMatrix K2t = K2.transpose();
        // Second-order work dq.(K1 + K2) dq only sees the symmetric part of K2.
        const SparseMatrix Ks = K1 + 0.5 * (K2 + K2t);
        r.K1K2 = stability(fb, Ks, r.backbone.geometric, o.pivot_tolerance);
        r.has_stability = true;
        r.stiffness_seconds = seconds_since(t0);
        step_done("stiffness and stability (Cholesky)");
    }
    return r;
}

namespace {

nlohmann::json framework_json(const FrameworkCounts& c) {
    const auto& g = c.geometric;
    return {{"spheres", c.spheres},
            {"Nc", c.Nc},
            {"Nf", c.Nf},
            {"rows", c.rows},
            {"rank", c.rank},
            {"k", c.k},
            {"h", c.h},
            {"k_geometric", g.total()},
            {"k_trivial", g.trivial},
            {"k_divalent", g.divalent},
            {"k_peeled", g.peeled_mechanisms},
            {"peeled_spheres", g.peeled_spheres},
            {"count_determined", g.determined},
            {"identity_holds", c.identity_holds},
            {"rank_tolerance", c.rank_tolerance},
            {"rank_seconds", c.rank_seconds}};
}

nlohmann::json stability_json(const StabilityResult& s) {
    return {{"positive_definite", s.positive_definite},
            {"min_pivot", s.min_pivot},
            {"max_pivot", s.max_pivot},
            {"relative_min_pivot", s.relative_min_pivot},
            {"pivot_tolerance", s.pivot_tolerance},
            {"blocked_mechanisms", s.blocked_mechanisms},
            {"held_sphere", s.held_sphere},
            {"order", s.size},
            {"seconds", s.seconds}};
}

} // namespace

nlohmann::json to_json(const Report& r) {
    const auto& g = r.backbone.geometric;
    nlohmann::json j = {
        {"frictional", r.frictional},
        {"k", r.backbone.k},
        {"h", r.backbone.h},
        {"Nc", r.backbone.Nc},
        {"Nf", r.backbone.Nf},
        {"identity_holds", r.backbone.identity_holds},
        {"h_over_Nf_backbone", r.h_over_Nf_star},
        {"divalent_mechanisms", g.divalent},
        {"divalent_spheres", g.divalent_spheres},
        {"divalent_pairs_touching", g.divalent_pairs_touching},
        {"divalent_cone_violations", g.divalent_cone_violations},
        {"x2n", r.x2n},
        {"x0", r.x0},
        {"x2", r.x2},
        {"n", r.n},
        {"n_backbone", r.n_backbone},
        {"z", r.z},
        {"z_star", r.z_star},
        {"z_double_star", r.z_double_star},
        {"z0_star", r.z0_star},
        {"z0", r.z0},
        {"Nf_star", r.Nf_star},
        {"h_predicted", r.h_predicted},
        {"h_formula_exact", r.h_formula_exact},
        {"Z_5_3", r.Z53},
        {"phi", r.phi},
        {"delta_phi", r.delta_phi},
        {"backbone", framework_json(r.backbone)},
    };
    if (r.has_whole) j["whole"] = framework_json(r.whole);
    if (r.has_stability) {
        j["positive_definite"] = r.K1.positive_definite;
        j["min_pivot"] = r.K1.min_pivot;
        j["positive_definite_with_K2"] = r.K1K2.positive_definite;
        j["K2_changes_verdict"] = r.K1.positive_definite != r.K1K2.positive_definite;
        j["stability_K1"] = stability_json(r.K1);
        j["stability_K1_K2"] = stability_json(r.K1K2);
        j["stiffness_seconds"] = r.stiffness_seconds;
    } else {
        j["positive_definite"] = nullptr;
    }
    return {{"rigidity", j}};
}

nlohmann::json rigidity_json(const Packing& p, const Options& o) {
    return to_json(analyze(p, o));
}

} // namespace granpack::rigidity
