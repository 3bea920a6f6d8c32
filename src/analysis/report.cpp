#include "analysis/report.hpp"

#include "analysis/backbone.hpp"
#include "analysis/coordination.hpp"
#include "analysis/motifs.hpp"
#include "analysis/structure.hpp"
#include "contact/stress.hpp"

#include <fmt/format.h>

#include <omp.h>

#include <chrono>
#include <cmath>

namespace granpack::analysis {

using nlohmann::json;

std::string dc_key(double dc) {
    return fmt::format("{}", dc);
}

namespace {

json fit_json(const PowerLawFit& f) {
    return json{{"B", f.B},
                {"A", f.A},
                {"beta", f.beta},
                {"h_lo", f.h_lo},
                {"h_hi", f.h_hi},
                {"points", f.points},
                {"rms_residual", f.rms_residual},
                {"max_residual", f.max_residual},
                {"r_squared", f.r_squared},
                {"converged", f.converged}};
}

json class_json(const ContactClassForces& c, bool tangential_known) {
    json j{{"n_contacts", c.n_contacts},
           {"mean_N", c.mean_N},
           {"Z_5_3", c.Z_5_3},
           {"Z_2", c.Z_2},
           {"X_1", c.X1}};
    j["M_1"] = tangential_known ? json(c.M1) : json(nullptr);
    j["M_2"] = tangential_known ? json(c.M2) : json(nullptr);
    j["sliding_fraction"] = tangential_known ? json(c.sliding_fraction) : json(nullptr);
    return j;
}

/// The calling thread's OpenMP team size for the lifetime of the guard (0: left as it is).
/// omp_set_num_threads sets the calling thread's own ICV, so samples analysed at once on
/// several std::threads (the study's jobs) each keep their own.
class ThreadScope {
  public:
    explicit ThreadScope(int threads) : previous_(omp_get_max_threads()), set_(threads > 0) {
        if (set_) omp_set_num_threads(threads);
    }
    ~ThreadScope() {
        if (set_) omp_set_num_threads(previous_);
    }
    ThreadScope(const ThreadScope&) = delete;
    ThreadScope& operator=(const ThreadScope&) = delete;

  private:
    int previous_;
    bool set_;
};

/// Times the steps of analyze() and reports those of a second or more to Options::progress.
class StepClock {
  public:
    explicit StepClock(const Options& opt) : opt_(opt), start_(now()), last_(start_) {}
    void done(const std::string& step) {
        const auto t = now();
        const double s = std::chrono::duration<double>(t - last_).count();
        last_ = t;
        if (opt_.progress && s >= 1.0)
            opt_.progress(step, s, std::chrono::duration<double>(t - start_).count());
    }

  private:
    static std::chrono::steady_clock::time_point now() { return std::chrono::steady_clock::now(); }
    const Options& opt_;
    std::chrono::steady_clock::time_point start_, last_;
};

json partials_json(const PairCorrelation& g) {
    json parts = json::array();
    for (const auto& q : g.partials)
        parts.push_back({{"a", q.a}, {"b", q.b}, {"g", q.g}});
    return {{"radii", g.radii}, {"n", g.species_n}, {"partials", parts}};
}

} // namespace

json analyze(const Packing& p, const Options& opt, const TreatmentII* t2) {
    const ThreadScope threads(opt.threads);
    StepClock clock(opt);
    json j;
    const int n = static_cast<int>(p.size());
    j["n"] = n;
    j["phi"] = p.phi();
    j["kappa"] = p.material.kappa;
    j["mu"] = std::isfinite(p.material.mu) ? json(p.material.mu) : json("inf");
    j["nu"] = p.material.nu;
    j["pressure_kPa"] = p.pressure_kPa;
    j["pressure_target"] = p.pressure_target;
    j["recipe"] = p.history();
    // Series a stage measured step by step (pressure_path), read back from the file as stored.
    if (!p.provenance.series.empty()) {
        json all = json::array();
        for (const auto& s : p.provenance.series) {
            json cols = json::object();
            for (const auto& c : s.columns)
                cols[c.name] = c.values;
            json reports = json::array();
            for (const auto& r : s.reports)
                reports.push_back(json::parse(r));
            all.push_back({{"recipe", s.recipe},
                           {"stage", s.index},
                           {"kind", s.kind},
                           {"steps", s.steps()},
                           {"columns", cols},
                           {"reports", reports}});
        }
        j["series"] = all;
    }

    const contact::Stress s = contact::stress(p);
    j["pressure"] = s.pressure();
    const Eigen::Matrix3d st = s.total();
    j["stress"] = {{"xx", st(0, 0)},
                   {"yy", st(1, 1)},
                   {"zz", st(2, 2)},
                   {"xy", st(0, 1)},
                   {"xz", st(0, 2)},
                   {"yz", st(1, 2)},
                   {"kinetic_pressure", s.kinetic.trace() / 3.0}};

    clock.done("stress");
    const Backbone b = find_backbone(p, opt.rattler_tolerance, opt.min_contacts);
    const Coordination c = coordination(p, b);
    clock.done("rattlers and coordination");
    j["rattler_tolerance"] = opt.rattler_tolerance;
    j["min_contacts"] = b.min_contacts;
    j["sweeps"] = b.sweeps;
    j["n_rattlers"] = b.n_rattlers;
    j["n_contacts"] = b.n_contacts;
    j["n_backbone_contacts"] = b.n_backbone_contacts;
    j["z"] = c.z;
    j["z_star"] = c.z_star;
    j["x0"] = c.x0;
    j["z_all"] = c.z_all;
    j["coordination"] = {{"x_i", c.x}, {"contacts_with_rattlers", c.contacts_with_rattlers}};
    // Guard of MODEL.md section 7: a frictionless backbone is at least isostatic.
    j["frictionless_guard_ok"] = !p.material.frictionless() || b.n_rattlers == n || c.z_star >= 6.0;

    const ForceStatistics f = force_statistics(p, b, opt.forces);
    const bool tk = opt.tangential_forces_known;
    json& jf = j["forces"];
    jf = class_json(f.all, tk);
    jf["tangential_known"] = tk;
    jf["two"] = class_json(f.two, tk);
    jf["three"] = class_json(f.three, tk);
    jf["N_2"] = f.two.mean_N;
    jf["N_3"] = f.three.mean_N;
    jf["beyond_f_max"] = f.beyond_f_max;
    jf["pressure_z_phi_N"] = f.pressure_z_phi_N;
    jf["pressure_check"] = s.pressure() != 0.0 ? f.pressure_z_phi_N / s.pressure() - 1.0 : 0.0;
    if (opt.curves) jf["P_f"] = {{"f", f.f}, {"P", f.P_f}, {"bin_width", f.bin_width}};
    // Rigid-limit density increment (MODEL.md section 7), z the global z of the backbone.
    j["delta_phi_rigid"] = c.z > 0.0 ? std::pow(3.0, 5.0 / 3.0) * std::cbrt(p.phi()) * f.all.Z_5_3 *
                                           std::pow(M_PI / c.z, 2.0 / 3.0) / p.material.kappa
                                     : 0.0;

    clock.done("forces");
    std::vector<char> backbone(n);
    for (int i = 0; i < n; ++i)
        backbone[i] = !b.rattler[i];
    if (t2) {
        j["treatment_II"] = {{"push", t2->push},
                             {"steps", t2->steps},
                             {"all_rest", t2->all_rest},
                             {"n_resting", t2->n_resting},
                             {"N_rr", t2->N_rr},
                             {"rattler_backbone_contacts", t2->rattler_backbone_contacts},
                             {"z_II0", t2->z_II0},
                             {"z_identity", t2->z_identity},
                             {"identity_error", t2->z_II0 - t2->z_identity},
                             {"z_supports", t2->z_supports},
                             {"supports_per_rattler", t2->supports_per_rattler},
                             {"rattler_degree", t2->rattler_degree},
                             {"x_i", t2->x_II},
                             {"max_backbone_displacement", t2->max_backbone_displacement}};
    }
    struct Treatment {
        const char* name;
        const Packing* packing;
        std::vector<char> include;
    };
    std::vector<Treatment> treatments{{"I", &p, {}}, {"III", &p, backbone}};
    if (t2) treatments.push_back({"II", &t2->packing, {}});
    for (const auto& [name, pk, include] : treatments) {
        const PairCorrelation g = pair_correlation(*pk, opt.gr_r_max, opt.gr_dr, include);
        const GapCoordination zh =
            gap_coordination(*pk, opt.zh_h_min, opt.zh_h_max, opt.zh_points_per_decade, include);
        const PowerLawFit fit = fit_power_law(zh, opt.fit_h_min, opt.fit_h_max);
        json jz{{"n", zh.n}, {"fit", fit_json(fit)}};
        if (opt.curves) {
            jz["h"] = zh.h;
            jz["z"] = zh.z;
            j["pair_correlation"][name] = {{"n", g.n}, {"dr", g.dr}, {"r", g.r}, {"g", g.g}};
            if (!g.partials.empty()) j["pair_correlation"][name]["species"] = partials_json(g);
        }
        j["z_h"][name] = jz;
        clock.done(fmt::format("g(r) and z(h), treatment {}", name));
    }

    auto order_json = [&](const BondOrder& o) {
        json jo{{"Z", o.Z},
                {"Z_cr", o.Z_cr},
                {"Q4_local_mean", o.Q4_local_mean},
                {"Q6_local_mean", o.Q6_local_mean},
                {"Q4_global", o.Q4_global},
                {"Q6_global", o.Q6_global},
                {"Q6_crystalline_mean", o.Q6_crystalline_mean},
                {"x_cr", o.x_cr},
                {"n_crystalline", o.n_crystalline},
                {"crystalline_bonds_per_sphere", o.n > 0 ? 2.0 * o.n_crystalline_bonds / o.n : 0.0},
                {"n_clusters", static_cast<int>(o.cluster_sizes.size())},
                {"cluster_mass_average", o.cluster_mass_average},
                {"largest_cluster", o.largest_cluster}};
        for (std::size_t k = 0; k < o.references.size(); ++k)
            jo["fractions"][o.references[k].name] = o.reference_fractions[k];
        return jo;
    };
    for (double dc : opt.dc) {
        // A bond longer than half the cell would meet a sphere's own images: such a cut-off
        // is left out (and said) in cells only a few diameters wide.
        if (!(dc < 0.5 * p.cell.L.minCoeff())) {
            j["order_omitted"][dc_key(dc)] = "the cut-off exceeds half the cell (L_min / 2)";
            continue;
        }
        BondOrderOptions bo;
        bo.dc = dc;
        bo.window = opt.order_window;
        bo.references = opt.order_references;
        j["order"][dc_key(dc)] = order_json(bond_order(p, bo));
        clock.done(fmt::format("bond order, d_c = {}", dc));
    }
    if (opt.order_voronoi) {
        BondOrderOptions bo;
        bo.voronoi = true;
        bo.window = opt.order_window;
        bo.references = opt.order_references;
        j["order"]["voronoi"] = order_json(bond_order(p, bo));
        clock.done("bond order, radical Voronoi neighbours");
    }

    const Motifs m = contact_motifs(p, b);
    j["motifs"] = {{"triangles", m.triangles},
                   {"triangles_per_sphere", m.triangles_per_sphere},
                   {"tetrahedra", m.tetrahedra},
                   {"spheres_in_tetrahedron", m.spheres_in_tetrahedron},
                   {"fraction_in_tetrahedron", m.fraction_in_tetrahedron},
                   {"face_sharing_tetrahedron_pairs", m.face_sharing_tetrahedron_pairs}};

    const Divalent d = divalent_spheres(p, b);
    json jd{{"count", static_cast<int>(d.spheres.size())}, {"x2", d.x2},
            {"mean_tan_alpha", d.mean_tan_alpha},          {"max_tan_alpha", d.max_tan_alpha},
            {"beyond_coulomb", d.beyond_coulomb},          {"mean_force", d.mean_force},
            {"mean_force_over_N", d.mean_force_over_N},    {"touching_pairs", d.touching_pairs}};
    if (opt.divalent_list) {
        jd["spheres"] = json::array();
        for (const auto& ds : d.spheres)
            jd["spheres"].push_back({{"i", ds.i},
                                     {"j", ds.j},
                                     {"k", ds.k},
                                     {"tan_alpha", ds.tan_alpha},
                                     {"force", ds.force},
                                     {"N_ij", ds.N_ij},
                                     {"N_ik", ds.N_ik}});
    }
    j["divalent"] = jd;
    clock.done("motifs and divalent spheres");
    return j;
}

namespace {

/// Mean and std of the leaves at the same place in every report; `out_mean`, `out_std`
/// receive only what is numeric everywhere.
void aggregate_into(const std::vector<const json*>& v, json& out_mean, json& out_std) {
    const json& first = *v.front();
    const double k = static_cast<double>(v.size());
    if (first.is_object()) {
        for (auto it = first.begin(); it != first.end(); ++it) {
            std::vector<const json*> sub;
            for (const json* r : v) {
                if (!r->is_object() || !r->contains(it.key())) {
                    sub.clear();
                    break;
                }
                sub.push_back(&(*r)[it.key()]);
            }
            if (sub.size() != v.size()) continue;
            json m, s;
            aggregate_into(sub, m, s);
            if (!m.is_null()) {
                out_mean[it.key()] = m;
                out_std[it.key()] = s;
            }
        }
        return;
    }
    if (first.is_number() && !first.is_boolean()) {
        double sum = 0.0, sum2 = 0.0;
        for (const json* r : v) {
            if (!r->is_number()) return;
            sum += r->get<double>();
        }
        const double mean = sum / k;
        for (const json* r : v)
            sum2 += std::pow(r->get<double>() - mean, 2);
        out_mean = mean;
        out_std = k > 1 ? std::sqrt(sum2 / (k - 1)) : 0.0;
        return;
    }
    if (first.is_array() && !first.empty()) {
        const std::size_t len = first.size();
        for (const json* r : v)
            if (!r->is_array() || r->size() != len) return;
        json m = json::array(), s = json::array();
        for (std::size_t e = 0; e < len; ++e) {
            std::vector<const json*> sub;
            for (const json* r : v)
                sub.push_back(&(*r)[e]);
            json me, se;
            aggregate_into(sub, me, se);
            if (me.is_null()) return;
            m.push_back(me);
            s.push_back(se);
        }
        out_mean = m;
        out_std = s;
    }
}

} // namespace

json aggregate(const std::vector<json>& reports) {
    json out{{"n_samples", reports.size()}};
    if (reports.empty()) return out;
    std::vector<const json*> v;
    for (const auto& r : reports)
        v.push_back(&r);
    json m = json::object(), s = json::object();
    aggregate_into(v, m, s);
    out["mean"] = m;
    out["std"] = s;
    return out;
}

json analyze(const std::vector<Packing>& packings, const Options& opt) {
    std::vector<json> reports;
    for (const auto& p : packings)
        reports.push_back(analyze(p, opt));
    json out = aggregate(reports);
    out["samples"] = reports;
    return out;
}

} // namespace granpack::analysis
