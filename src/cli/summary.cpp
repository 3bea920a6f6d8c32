#include "cli/summary.hpp"

#include "md/equilibrium.hpp"

#include <fmt/core.h>

namespace granpack::cli {

nlohmann::json equilibrium_json(const Packing& p) {
    const auto eq = md::check_equilibrium(p);
    nlohmann::json e;
    for (const auto& c : eq.criteria)
        e[c.name] = {{"value", c.value}, {"threshold", c.threshold}, {"met", c.met()}};
    e["all_met"] = eq.all_met();
    return e;
}

namespace {

double num(const nlohmann::json& j, const char* key) {
    return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
}

} // namespace

std::string text_summary(const nlohmann::json& r) {
    std::string out;
    out += fmt::format("  n = {}   kappa = {:.0f}   mu = {}   P = {} kPa\n", r.value("n", 0),
                       num(r, "kappa"), r["mu"].dump(), num(r, "pressure_kPa"));
    out += fmt::format("  Phi = {:.5f}   pressure = {:.6f} P\n", num(r, "phi"), num(r, "pressure"));
    out +=
        fmt::format("  contacts = {}   z = {:.4f}   z* = {:.4f}   x0 = {:.2f} %\n",
                    r.value("n_contacts", 0), num(r, "z"), num(r, "z_star"), 100.0 * num(r, "x0"));
    if (r.contains("coordination") && r["coordination"].contains("x_i")) {
        out += "  x_i (%):";
        const auto& x = r["coordination"]["x_i"];
        for (std::size_t i = 0; i < x.size() && i < 13; ++i)
            out += fmt::format(" {}:{:.2f}", i, 100.0 * x[i].get<double>());
        out += "\n";
    }
    if (r.contains("forces")) {
        const auto& f = r["forces"];
        out += fmt::format("  forces: <N> = {:.4g}  Z(5/3) = {:.4f}  Z(2) = {:.4f}  X1 = {:.4f}",
                           num(f, "mean_N"), num(f, "Z_5_3"), num(f, "Z_2"), num(f, "X_1"));
        if (f["M_1"].is_number())
            out += fmt::format("  M1 = {:.4f}  M2 = {:.4f}", num(f, "M_1"), num(f, "M_2"));
        out += "\n";
    }
    if (r.contains("order")) {
        for (const auto& [dc, o] : r["order"].items())
            out += fmt::format("  order d_c = {}: Q6 = {:.4f}  <Q6 loc> = {:.4f}  <Q4 loc> = "
                               "{:.4f}  x_cr = {:.4f}\n",
                               dc, num(o, "Q6_global"), num(o, "Q6_local_mean"),
                               num(o, "Q4_local_mean"), num(o, "x_cr"));
    }
    if (r.contains("order_omitted"))
        for (const auto& [dc, why] : r["order_omitted"].items())
            out += fmt::format("  order d_c = {}: omitted, {}\n", dc, why.get<std::string>());
    if (r.contains("rigidity")) {
        const auto& g = r["rigidity"];
        out += fmt::format("  rigidity (backbone): Nc = {}  Nf = {}  k = {}  h = {}  identity {}  "
                           "positive definite {}\n",
                           g.value("Nc", 0), g.value("Nf", 0), g.value("k", 0), g.value("h", 0),
                           g.value("identity_holds", false) ? "holds" : "FAILS",
                           g.value("positive_definite", false) ? "yes" : "no");
    }
    if (r.contains("equilibrium")) {
        out += "  equilibrium:";
        for (const char* k : {"force", "moment", "stress", "kinetic"}) {
            const auto& c = r["equilibrium"][k];
            out +=
                fmt::format(" {} {:.2e}/{:.0e}{}", k, c["value"].get<double>(),
                            c["threshold"].get<double>(), c["met"].get<bool>() ? "" : " (NOT MET)");
        }
        out += "\n";
    }
    // A pressure path's series: one line per step (the full table and reports: --json).
    if (r.contains("series"))
        for (const auto& s : r["series"]) {
            const auto& c = s["columns"];
            out += fmt::format("  series of {} (recipe {}, stage {}), {} steps:\n",
                               s.value("kind", ""), s.value("recipe", ""), s.value("stage", 0),
                               s.value("steps", 0));
            if (!c.contains("P_kPa") || !c.contains("phi") || !c.contains("z_star") ||
                !c.contains("x0"))
                continue;
            for (std::size_t k = 0; k < c["P_kPa"].size(); ++k)
                out +=
                    fmt::format("    P = {:>8g} kPa   Phi = {:.5f}   z* = {:.4f}   x0 = {:.2f} %\n",
                                c["P_kPa"][k].get<double>(), c["phi"][k].get<double>(),
                                c["z_star"][k].get<double>(), 100.0 * c["x0"][k].get<double>());
        }
    return out;
}

} // namespace granpack::cli
